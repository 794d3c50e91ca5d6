// `pcdist upsample` through the core executable (cli/main.cpp): with LibTorch the learned subcommands run in
// pcdist-upsample, beside pcdist, with the same help, output and exit codes; without it they exit 2 in one
// line that says so, and `upsample baseline` works in both.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "support/run_cli.hpp"

namespace pcdist::testing {
namespace {

std::size_t lines(const std::string& text) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')); }

TEST(UpsampleDispatch, HelpListsWhatThisBuildCanDo) {
  const CliRun help = run_cli("upsample --help");
  EXPECT_EQ(help.exit_code, 0) << help.err;
  EXPECT_NE(help.out.find("baseline"), std::string::npos) << help.out;
  for (const char* learned : {"train", "run", "export", "eval", "bench"})
    EXPECT_EQ(help.out.find(learned) != std::string::npos, PCDIST_WITH_TORCH == 1) << learned << "\n" << help.out;
  const CliRun root = run_cli("--help");
  EXPECT_EQ(root.exit_code, 0);
  EXPECT_NE(root.out.find("upsample"), std::string::npos) << root.out;
}

TEST(UpsampleDispatch, LearnedSubcommandsRunOrSayWhyNot) {
  const CliRun bench = run_cli("upsample bench --config nope");
  EXPECT_EQ(bench.exit_code, 2) << bench.err;
  EXPECT_EQ(lines(bench.err), 1u) << bench.err;
  if (PCDIST_WITH_TORCH == 1) {
    EXPECT_NE(bench.err.find("pcdist upsample: "), std::string::npos) << bench.err;  // pcdist-upsample's own check
    EXPECT_EQ(bench.err.find("without"), std::string::npos) << bench.err;
  } else {
    EXPECT_NE(bench.err.find("built without LibTorch"), std::string::npos) << bench.err;
    EXPECT_NE(bench.err.find("upsample baseline"), std::string::npos) << bench.err;
  }
  // a parse error of the learned half is exit 2 in one line, as every command's
  const CliRun unknown = run_cli("upsample train --no-such-flag");
  EXPECT_EQ(unknown.exit_code, 2) << unknown.err;
  EXPECT_EQ(lines(unknown.err), 1u) << unknown.err;
}

TEST(UpsampleDispatch, BaselineRunsInTheCoreAndNeedsASubcommand) {
  const CliRun help = run_cli("upsample baseline --help");
  EXPECT_EQ(help.exit_code, 0) << help.err;
  EXPECT_NE(help.out.find("--method"), std::string::npos) << help.out;
  const CliRun none = run_cli("upsample");
  EXPECT_EQ(none.exit_code, 2) << none.err;
  EXPECT_EQ(lines(none.err), 1u) << none.err;
}

}  // namespace
}  // namespace pcdist::testing

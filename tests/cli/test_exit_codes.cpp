// The CLI's error contract (cli/main.cpp): exit 2 with one line naming the option or file for bad input,
// exit 1 with "internal error: ..." for anything else; out of memory says so.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>

#include "support/run_cli.hpp"

namespace {

using pcdist::testing::run_cli;
using pcdist::testing::slurp;

TEST(ExitCodes, BadOptionsAndFilesExitTwoWithOneLine) {
  auto bad = run_cli("distance --example --metric nope");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("pcdist distance: --metric: unknown metric 'nope'"), std::string::npos) << bad.err;
  bad = run_cli("distance /nonexistent/a.bin /nonexistent/b.bin");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("/nonexistent/a.bin"), std::string::npos) << bad.err;
  EXPECT_EQ(bad.err.find("internal error"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
}

TEST(ExitCodes, OutOfMemoryIsAnInternalErrorThatSaysSo) {
  // 4e8 swd directions (3 doubles each, 9.6 GB) under a 3 GB address-space limit: the allocation fails
  pcdist::testing::ScratchDir dir("pcdist_exit_codes");
  const std::string err = dir.file("stderr");
  const std::string command = "bash -c \"ulimit -v 3000000; exec '" + std::string(PCDIST_CLI_PATH) +
                              "' distance --example --metric swd --projections 400000000\" >/dev/null 2>'" + err +
                              "' </dev/null";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal: " << slurp(err);
  EXPECT_EQ(WEXITSTATUS(status), 1) << slurp(err);
  EXPECT_NE(slurp(err).find("pcdist distance: internal error: out of memory"), std::string::npos) << slurp(err);
}

}  // namespace

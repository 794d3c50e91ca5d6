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

/// Runs `pcdist ARGS` under an address-space limit of `limit_kb` (and `timeout SECONDS` if > 0);
/// returns the exit status as std::system gives it, stderr in `err`.
int run_limited(const std::string& args, long limit_kb, int timeout_s, const std::string& err) {
  const std::string command = (timeout_s > 0 ? "timeout " + std::to_string(timeout_s) + " " : std::string()) +
                              "bash -c \"ulimit -v " + std::to_string(limit_kb) + "; exec '" +
                              std::string(PCDIST_CLI_PATH) + "' " + args + "\" >/dev/null 2>'" + err + "' </dev/null";
  return std::system(command.c_str());
}

TEST(ExitCodes, OutOfMemoryIsAnInternalErrorThatSaysSo) {
  // 4e8 sweep levels (8 bytes each, 3.2 GB at once) under a 3 GB address-space limit: the allocation fails
  pcdist::testing::ScratchDir dir("pcdist_exit_codes");
  const std::string err = dir.file("stderr");
  const int status = run_limited("sensitivity --perturbation jitter --simulate --points 100 --levels 400000000 --out '" +
                                     dir.file("s.json") + "'",
                                 3000000, 0, err);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal: " << slurp(err);
  EXPECT_EQ(WEXITSTATUS(status), 1) << slurp(err);
  EXPECT_NE(slurp(err).find("pcdist sensitivity: internal error: out of memory"), std::string::npos) << slurp(err);
}

TEST(ExitCodes, HugeProjectionCountsRunInBoundedMemoryWithProgress) {
  // 1e9 swd directions would be 24 GB at once; streamed 1024 at a time they take 24 KB, so under the
  // 3 GB limit the run is still going (and reporting progress on stderr) when `timeout` stops it.
  // Before the directions were streamed this failed at once with "out of memory".
  pcdist::testing::ScratchDir dir("pcdist_exit_codes");
  const std::string err = dir.file("stderr");
  const int status = run_limited("distance --example --metric swd --projections 1000000000", 3000000, 6, err);
  ASSERT_TRUE(WIFEXITED(status)) << slurp(err);
  EXPECT_EQ(WEXITSTATUS(status), 124) << "not stopped by timeout: " << slurp(err);
  const std::string text = slurp(err);
  EXPECT_EQ(text.find("out of memory"), std::string::npos) << text;
  EXPECT_NE(text.find("pcdist distance: swd: "), std::string::npos) << text;
  EXPECT_NE(text.find(" of 1000000000 ("), std::string::npos) << text;
}

TEST(ExitCodes, ShortRunsPrintNoProgress) {
  // well under the 2 s before the first progress line
  const auto run = run_cli("distance --example --metric swd,sgw --projections 300");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
}

}  // namespace

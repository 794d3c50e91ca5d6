// `pcdist render`: PNG of the requested size from any point file, and the bad-input paths (exit 2).

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>

#include "support/run_cli.hpp"

namespace pcdist::testing {
namespace {

class RenderCommand : public ::testing::Test {
 protected:
  ScratchDir dir{"pcdist_render"};
  std::string scan = dir.file("s.ply");
  void SetUp() override { ASSERT_EQ(run_cli("simulate --seed 1 --out '" + scan + "'").exit_code, 0); }
  void expect_bad(const std::string& args, const std::string& needle) {
    const CliRun run = run_cli("render " + args);
    EXPECT_EQ(run.exit_code, 2) << args << "\nstderr: " << run.err;
    EXPECT_NE(run.err.find(needle), std::string::npos) << args << "\nstderr: " << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << "one line expected: " << run.err;
  }
};

TEST_F(RenderCommand, WritesPngWithRequestedSize) {
  const std::string png = dir.file("s.png");
  const CliRun run = run_cli("render '" + scan + "' --out '" + png + "' --view bev --color ring --width 300 --height 200");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::ifstream in(png, std::ios::binary);
  const std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(b.size(), 33u);
  EXPECT_EQ(b.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(b.substr(12, 4), "IHDR");
  const auto u = [&](std::size_t i) { return static_cast<unsigned>(static_cast<unsigned char>(b[i])); };
  EXPECT_EQ((u(16) << 24) | (u(17) << 16) | (u(18) << 8) | u(19), 300u);
  EXPECT_EQ((u(20) << 24) | (u(21) << 16) | (u(22) << 8) | u(23), 200u);
}

TEST_F(RenderCommand, BadInput) {
  expect_bad("'" + dir.file("missing.bin") + "' --out '" + dir.file("x.png") + "'", "cannot open");
  expect_bad("'" + scan + "' --out '" + dir.file("x.png") + "' --view side", "unknown view 'side'");
  expect_bad("'" + scan + "' --out '" + dir.file("x.png") + "' --color rainbow", "unknown colour 'rainbow'");
  expect_bad("'" + scan + "' --out '" + dir.file("nodir/x.png") + "'", "cannot write PNG");
  expect_bad("'" + scan + "'", "--out PNG is required");
  expect_bad("'" + scan + "' --out '" + dir.file("x.png") + "' --width 4", "outside 16..8192");
}

}  // namespace
}  // namespace pcdist::testing

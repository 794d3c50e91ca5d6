// `pcdist scanstats`: the sim-vs-KITTI statistics files (skips without the KITTI samples), and bad input.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "support/run_cli.hpp"
#include "support/kitti.hpp"

namespace pcdist::testing {
namespace {

TEST(ScanstatsCommand, WritesComparableStatistics) {
  const auto kitti = pcdist::testing::kitti_dir();
  PCDIST_REQUIRE_KITTI("000000.bin");
  ScratchDir dir{"pcdist_scanstats"};
  const CliRun run = run_cli("scanstats --kitti '" + kitti.string() + "' --seeds 2 --results '" + dir.path.string() + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(slurp(dir.path / "sim_vs_kitti.json"));
  for (const char* side : {"kitti", "sim"}) {
    EXPECT_GT(j[side]["points_mean"].get<double>(), 5000.0) << side;
    EXPECT_GT(j[side]["rings_visible"].get<int>(), 30) << side;
    EXPECT_EQ(j[side]["points_per_ring"].size(), j[side]["rings_visible"].get<std::size_t>()) << side;
    EXPECT_EQ(j[side]["range_histogram"]["fraction"].size(), 16u) << side;
  }
  EXPECT_EQ(j["kitti"]["scans"], 8);
  EXPECT_EQ(j["sim"]["scans"], 2);
  EXPECT_TRUE(std::filesystem::exists(dir.path / "sim_vs_kitti.md"));
  EXPECT_TRUE(std::filesystem::exists(dir.path / "sim_vs_kitti_rings.csv"));
}

TEST(ScanstatsCommand, MissingFolderIsExit2) {
  const CliRun run = run_cli("scanstats --kitti /nonexistent/kitti");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("/nonexistent/kitti: no such folder"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace pcdist::testing

// `pcdist patches`: K pair files + patches.json, deterministic, aligned; errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <tuple>

#include <nlohmann/json.hpp>

#include "pcdist/lidar/point_file.hpp"
#include "support/run_cli.hpp"

namespace pcdist::testing {
namespace {

void write_scan(const std::string& path, int rings) {
  std::ofstream out(path, std::ios::binary);
  const double deg = std::numbers::pi / 180;
  for (int b = 0; b < rings; ++b)
    for (int s = 0; s < 2048; ++s) {
      const double az = s * 2 * std::numbers::pi / 2048;
      if (az > 40 * deg && az < 320 * deg) continue;
      const double r = 6.0 + 0.7 * b;
      const float rec[4] = {static_cast<float>(r * std::cos(az)), static_cast<float>(r * std::sin(az)), -1.73f, 0.0f};
      out.write(reinterpret_cast<const char*>(rec), sizeof rec);
    }
}

class PatchesCommand : public ::testing::Test {
 protected:
  ScratchDir dir{"pcdist_patches"};
  std::string scan = dir.file("scan.bin");
  void SetUp() override { write_scan(scan, 20); }  // 20 x 455 points
  void expect_bad(const std::string& args, const std::string& needle) {
    const CliRun run = run_cli("patches " + args);
    EXPECT_EQ(run.exit_code, 2) << args << "\nstderr: " << run.err;
    EXPECT_NE(run.err.find(needle), std::string::npos) << args << "\nstderr: " << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  }
};

TEST_F(PatchesCommand, WritesAlignedDeterministicPairs) {
  const auto a = dir.file("a"), b = dir.file("b");
  for (const auto& out : {a, b}) {
    const CliRun run = run_cli("patches '" + scan + "' --points 512 --count 3 --seed 4 --out '" + out + "'");
    ASSERT_EQ(run.exit_code, 0) << run.err;
  }
  const auto j = nlohmann::json::parse(slurp(std::filesystem::path(a) / "patches.json"));
  auto j_b = nlohmann::json::parse(slurp(std::filesystem::path(b) / "patches.json"));
  // The runs differ only in --out, which the provenance's command line records; all else is identical.
  auto without_command = [](nlohmann::json doc) {
    EXPECT_TRUE(doc["provenance"].contains("command")) << doc.dump();
    doc["provenance"].erase("command");
    return doc;
  };
  EXPECT_NE(j["provenance"]["command"].dump().find(a), std::string::npos) << j["provenance"].dump();
  EXPECT_NE(j_b["provenance"]["command"].dump().find(b), std::string::npos) << j_b["provenance"].dump();
  EXPECT_EQ(without_command(j), without_command(j_b));
  ASSERT_EQ(j["patches"].size(), 3u);
  const auto input = lidar::read_point_file(scan);
  std::set<std::tuple<float, float, float>> scan_points;
  for (Eigen::Index i = 0; i < input.points.rows(); ++i) scan_points.insert({input.points(i, 0), input.points(i, 1), input.points(i, 2)});
  for (int k = 0; k < 3; ++k) {
    const auto& p = j["patches"][k];
    EXPECT_GT(p["scale"].get<double>(), 0.0);
    EXPECT_EQ(p["centre"].size(), 3u);
    const auto low = lidar::read_point_file(std::filesystem::path(a) / p["low"].get<std::string>());
    const auto full = lidar::read_point_file(std::filesystem::path(a) / p["full"].get<std::string>());
    ASSERT_EQ(low.points.rows(), 512);
    ASSERT_EQ(full.points.rows(), 1024);
    EXPECT_EQ(slurp(std::filesystem::path(a) / p["low"].get<std::string>()), slurp(std::filesystem::path(b) / p["low"].get<std::string>()));
    std::set<std::tuple<float, float, float>> full_points;
    for (Eigen::Index i = 0; i < full.points.rows(); ++i) {
      full_points.insert({full.points(i, 0), full.points(i, 1), full.points(i, 2)});
      EXPECT_TRUE(scan_points.count({full.points(i, 0), full.points(i, 1), full.points(i, 2)}));
    }
    for (Eigen::Index i = 0; i < low.points.rows(); ++i) {
      EXPECT_TRUE(full_points.count({low.points(i, 0), low.points(i, 1), low.points(i, 2)}));
      EXPECT_EQ(static_cast<int>(low.extras(i, 0)) % 2, 0);  // ring column: kept (even) rings only
    }
  }
}

TEST_F(PatchesCommand, BadInputExitsTwoWithOneLine) {
  const auto out = dir.file("o");
  expect_bad("'" + scan + "' --points 8000 --out '" + out + "'", "needs 8000 points on kept rings");
  expect_bad("'" + scan + "' --points 0 --out '" + out + "'", "--points");
  expect_bad("'" + scan + "' --count 0 --out '" + out + "'", "--count");
  expect_bad("'" + scan + "' --keep both --out '" + out + "'", "--keep");
  expect_bad("'" + scan + "' --ext npy --out '" + out + "'", "--ext");
  expect_bad("'" + dir.file("none.bin") + "' --out '" + out + "'", "cannot open");
  {  // a missing required argument: CLI11's message (plus its help hint), exit 2
    const CliRun run = run_cli("patches " + std::string("'" + scan + "' --points 16"));
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.err.find("--out"), std::string::npos) << run.err;
  }
}

}  // namespace
}  // namespace pcdist::testing

// `pcdist info`: JSON schema, rings of a synthetic firing-order scan or from a ring column, --beams, bad
// input (exit 2).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "support/run_cli.hpp"

namespace pcdist::testing {
namespace {

/// 12 rings in firing order (azimuth 0 -> +40 deg, then -40 deg -> 0), HDL-64E beams 0..11, .bin.
void write_ring_scan(const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  const double deg = std::numbers::pi / 180;
  for (int b = 0; b < 12; ++b) {
    const double e = (2.0 - b * 10.33 / 31) * deg;
    for (int s = 0; s < 2048; ++s) {
      double az = s * 2 * std::numbers::pi / 2048;
      if (az > 40 * deg && az < 320 * deg) continue;
      const double r = 8.0 + 30.0 * ((s * 7 + b * 3) % 11) / 11.0;
      const float rec[4] = {static_cast<float>(r * std::cos(az)), static_cast<float>(r * std::sin(az)),
                            static_cast<float>(0.2 + r * std::tan(e)), 0.5f};
      out.write(reinterpret_cast<const char*>(rec), sizeof rec);
    }
  }
}

class InfoCommand : public ::testing::Test {
 protected:
  ScratchDir dir{"pcdist_info"};
  std::string scan = dir.file("scan.bin");
  void SetUp() override { write_ring_scan(scan); }
  void expect_bad(const std::string& args, const std::string& needle) {
    const CliRun run = run_cli("info " + args);
    EXPECT_EQ(run.exit_code, 2) << args << "\nstderr: " << run.err;
    EXPECT_NE(run.err.find(needle), std::string::npos) << args << "\nstderr: " << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  }
};

TEST_F(InfoCommand, JsonHasPointsRingsBoundsAndAgreement) {
  const CliRun run = run_cli("info '" + scan + "' --format json --beams hdl64");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["points"].get<int>(), 12 * 455);
  EXPECT_EQ(j["rings"].get<int>(), 12);
  EXPECT_EQ(j["bounds"]["min"].size(), 3u);
  EXPECT_EQ(j["extras"][0], "reflectance");
  EXPECT_EQ(j["beams"]["order_beams"][0].get<int>(), 0);
  EXPECT_EQ(j["beams"]["order_beams"][11].get<int>(), 11);
  EXPECT_EQ(j["beams"]["elevation_rings"].get<int>(), 12);
  EXPECT_GE(j["beams"]["agreement"]["beam_fraction"].get<double>(), 0.999);
}

TEST_F(InfoCommand, TableAndSeveralFiles) {
  const CliRun table = run_cli("info '" + scan + "'");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("rings:   12"), std::string::npos) << table.out;
  const CliRun two = run_cli("info '" + scan + "' '" + scan + "' --format json --beams hdl64");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const auto j = nlohmann::json::parse(two.out);
  EXPECT_EQ(j["files"].size(), 2u);
  EXPECT_EQ(j["total"]["points"].get<int>(), 2 * 12 * 455);
  EXPECT_GE(j["total"]["beam_fraction"].get<double>(), 0.999);
}

// A ring column wins over the firing order (here the points are one sweep: firing order finds 1 ring);
// ids the column skips count no points and no ring.
TEST_F(InfoCommand, RingsComeFromTheRingColumn) {
  const std::string xyz = dir.file("rings.xyz");
  {
    std::ofstream out(xyz);
    out << "# x y z ring\n";
    const int ids[] = {0, 0, 4, 2, 4, 4};
    for (int i = 0; i < 6; ++i) out << 10.0 * std::cos(0.01 * i) << ' ' << 10.0 * std::sin(0.01 * i) << " -1 " << ids[i] << '\n';
  }
  const CliRun run = run_cli("info '" + xyz + "' --format json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["rings"].get<int>(), 3);
  EXPECT_EQ(j["ring_method"], "column");
  EXPECT_EQ(j["ring_points"].get<std::vector<int>>(), (std::vector<int>{2, 0, 1, 0, 3}));
  const CliRun table = run_cli("info '" + xyz + "'");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("rings:   3 (ring column)"), std::string::npos) << table.out;
  const CliRun plain = run_cli("info '" + scan + "' --format json");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(nlohmann::json::parse(plain.out)["ring_method"], "firing_order");
}

TEST_F(InfoCommand, BadInputExitsTwoWithOneLine) {
  expect_bad("'" + dir.file("missing.bin") + "'", "cannot open");
  expect_bad("'" + scan + "' --format yaml", "--format");
  expect_bad("'" + scan + "' --beams vlp16", "unknown name 'vlp16'");
  expect_bad("'" + scan + "' --fields 2", "--fields");
  {
    const std::string bad = dir.file("bad_ring.xyz");
    std::ofstream(bad) << "# x y z ring\n1 2 3 0.5\n";
    expect_bad("'" + bad + "'", "bad_ring.xyz: ring column: point 0 has ring 0.5");
  }
  {  // a missing required argument: CLI11's message (plus its help hint), exit 2
    const CliRun run = run_cli("info " + std::string(""));
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.err.find("FILE"), std::string::npos) << run.err;
  }
}

}  // namespace
}  // namespace pcdist::testing

#include "pcdist/evaluate/calibration.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "support/run_cli.hpp"

namespace pcdist::evaluate {
namespace {

/// 10 rings of 150 points on a wavy wall (beam origin at the sensor), as in test_scan_evaluation.cpp.
void wall_scan(Cloud& points, std::vector<int>& ring) {
  points.resize(10 * 150, 3);
  ring.clear();
  for (int b = 0; b < 10; ++b)
    for (int c = 0; c < 150; ++c) {
      const double e = (-2.0 - 0.4 * b) * std::numbers::pi / 180.0, a = (-15.0 + 0.2 * c) * std::numbers::pi / 180.0;
      const double r = 10.0 + 2.0 * std::sin(3.0 * a);
      points.row(b * 150 + c) << float(r * std::cos(a)), float(r * std::sin(a)), float(r * std::tan(e));
      ring.push_back(b);
    }
}

/// The wall, its even/odd split and its calibration cases (seed 3).
struct WallCases {
  Cloud truth;
  std::vector<int> ring;
  RingSplit split;
  std::vector<CalibrationCase> cases;
  WallCases() {
    wall_scan(truth, ring);
    split = split_by_parity(ring, lidar::KeepRings::even);
    cases = calibration_cases(truth, ring, lidar::KeepRings::even, 3);
  }
};

TEST(Calibration, CasesInTableOrderWithTheExpectedSizes) {
  Cloud truth;
  std::vector<int> ring;
  wall_scan(truth, ring);
  const auto cases = calibration_cases(truth, ring, lidar::KeepRings::even, 3);
  std::vector<std::string> names;
  for (const auto& c : cases) names.push_back(c.name);
  EXPECT_EQ(names, (std::vector<std::string>{"truth", "duplicate", "midpoint", "interp", "jitter_0.25", "jitter_0.5", "jitter_1",
                                             "spread", "ring_missing", "dropped_shifted"}));
  EXPECT_EQ(cases[0].points, truth);
  EXPECT_EQ(cases[1].points.rows(), truth.rows());  // 5 kept rings, each point twice
  EXPECT_EQ(cases[8].points.rows(), truth.rows() - 150);
  for (const auto& c : cases) EXPECT_TRUE(c.points.allFinite()) << c.name;
}

TEST(Calibration, ScoresGrowWithTheJitterAndVanishForTheTruth) {
  const WallCases w;
  const auto& [truth, ring, split, cases] = w;
  CalibrationOptions o;
  o.ot_points = 512;
  const auto t = calibrate_case(cases[0].points, truth, ring, split, o);
  EXPECT_EQ(t["cd"].get<double>(), 0.0);
  EXPECT_EQ(t["fscore"]["0.05"]["f"].get<double>(), 1.0);
  EXPECT_NEAR(t["sinkhorn_divergence"].get<double>(), 0.0, 1e-7);  // the solves stop at marginal error 1e-5
  EXPECT_NEAR(t["sgw"].get<double>(), 0.0, 1e-12);
  double last_cd = 0, last_swd = 0;
  for (int k = 4; k <= 6; ++k) {  // jitter 1/4, 1/2, 1 spacing
    const auto j = calibrate_case(cases[static_cast<std::size_t>(k)].points, truth, ring, split, o);
    EXPECT_GT(j["cd"].get<double>(), last_cd) << cases[static_cast<std::size_t>(k)].name;
    EXPECT_GT(j["swd"].get<double>(), last_swd) << cases[static_cast<std::size_t>(k)].name;
    last_cd = j["cd"].get<double>(), last_swd = j["swd"].get<double>();
    EXPECT_GT(j["sinkhorn_divergence"].get<double>(), 0.0);
    EXPECT_TRUE(j["sinkhorn_converged"].get<bool>());
    EXPECT_NEAR(j["sinkhorn_epsilon"].get<double>(), 0.02, 1e-12);
  }
  const auto dup = calibrate_case(cases[1].points, truth, ring, split, o);
  EXPECT_DOUBLE_EQ(dup["ring_balance"]["dropped"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(dup["kept_rings"]["recall"]["0.05"].get<double>(), 1.0);
}

TEST(Calibration, UnconvergedSinkhornIsNullNotANumber) {
  // one iteration at the target blur cannot converge on the jittered wall: no divergence is reported
  const WallCases w;
  CalibrationOptions o;
  o.ot_points = 256;
  o.sinkhorn_max_iterations = 1;
  const auto j = calibrate_case(w.cases[6].points, w.truth, w.ring, w.split, o);
  EXPECT_FALSE(j["sinkhorn_converged"].get<bool>());
  EXPECT_TRUE(j["sinkhorn_divergence"].is_null());
  EXPECT_GT(j["sinkhorn_marginal_error"].get<double>(), 1e-5);
}

TEST(CalibrateCommand, BadInputExitsTwo) {
  const auto none = testing::run_cli("calibrate --out /tmp/x.json");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("SCAN"), std::string::npos) << none.err;
  const auto missing = testing::run_cli("calibrate /nonexistent/scan.bin --out /tmp/x.json");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("/nonexistent/scan.bin"), std::string::npos) << missing.err;
  const auto no_out = testing::run_cli("calibrate a.bin");
  EXPECT_EQ(no_out.exit_code, 2);
  EXPECT_NE(no_out.err.find("--out"), std::string::npos) << no_out.err;
  for (const char* option : {"--keep both", "--patches -1", "--patch-points 0", "--emd-points -1", "--ot-points 0"}) {
    const auto bad = testing::run_cli(std::string("calibrate a.bin --out /tmp/x.json ") + option);
    EXPECT_EQ(bad.exit_code, 2) << option;
    const std::string flag = std::string(option).substr(0, std::string(option).find(' '));
    EXPECT_NE(bad.err.find(flag), std::string::npos) << option << ": " << bad.err;
  }
}

}  // namespace
}  // namespace pcdist::evaluate

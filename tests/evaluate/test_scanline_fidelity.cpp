// Scan-line fidelity: 0 on the beams, ~0.5 half-way between them; coverage: 1 for the target itself.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "pcdist/evaluate/scanline_fidelity.hpp"
#include "support/angles.hpp"

namespace pcdist::evaluate {
namespace {

using pcdist::testing::kDeg;

BeamLines lines() {
  BeamLines b;
  for (int i = 0; i < 10; ++i) b.elevation_rad.push_back(-i * 0.5 * kDeg), b.offset_m.push_back(0.1);
  return b;
}

Cloud at_elevations(const std::vector<double>& e, double r = 20) {
  Cloud c(static_cast<Eigen::Index>(e.size() * 8), 3);
  Eigen::Index k = 0;
  for (double el : e)
    for (int a = 0; a < 8; ++a) {
      const double az = a * 0.01;
      c.row(k++) << static_cast<float>(r * std::cos(az)), static_cast<float>(r * std::sin(az)),
          static_cast<float>(0.1 + r * std::tan(el));
    }
  return c;
}

TEST(ScanlineFidelity, OnTheBeams) {
  const auto b = lines();
  const auto f = scanline_fidelity(at_elevations(b.elevation_rad), b);
  EXPECT_LT(f.mean, 1e-3);
  EXPECT_EQ(f.off_line, 0.0);
}

TEST(ScanlineFidelity, HalfWayBetweenBeams) {
  const auto b = lines();
  std::vector<double> mid;
  for (int i = 1; i < 8; ++i) mid.push_back(-(i + 0.5) * 0.5 * kDeg);
  const auto f = scanline_fidelity(at_elevations(mid), b);
  EXPECT_NEAR(f.mean, 0.5, 1e-2);
  EXPECT_EQ(f.off_line, 1.0);
}

TEST(ScanlineFidelity, FitsBeamsOfAScan) {
  const auto b = lines();
  const Cloud scan = at_elevations(b.elevation_rad, 10);
  Cloud both(2 * scan.rows(), 3);
  both << scan, at_elevations(b.elevation_rad, 30);  // two ranges per ring: the offset is identifiable
  std::vector<int> ring;
  for (int pass = 0; pass < 2; ++pass)
    for (int i = 0; i < 10; ++i)
      for (int a = 0; a < 8; ++a) ring.push_back(i);
  const auto fitted = beam_lines_from_scan(both, ring, 3);
  ASSERT_EQ(fitted.elevation_rad.size(), 10u);
  EXPECT_NEAR(fitted.elevation_rad[3], b.elevation_rad[3], 1e-4);
  EXPECT_NEAR(fitted.offset_m[3], 0.1, 1e-3);
  EXPECT_THROW(beam_lines_from_scan(both, std::vector<int>(ring.size(), 0), 3), std::runtime_error);
}

TEST(Coverage, SelfAndHalf) {
  const Cloud t = at_elevations(lines().elevation_rad);
  EXPECT_DOUBLE_EQ(coverage(t, t), 1.0);
  const Cloud half = t.topRows(t.rows() / 2);
  EXPECT_NEAR(coverage(half, t), 0.5, 0.1);
  EXPECT_THROW(coverage(Cloud(0, 3), t), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::evaluate

// Ring-upsampling baselines: interp on analytic surfaces (cylinder wall, tilted plane) against the
// exact ray-surface intersection, depth jumps and gaps, hand-computed midpoints, duplicate counts,
// ring-id interleaving, the beam-table path, and recall of the dropped rings on real KITTI scans.
#include "pcdist/lidar/ring_upsampling.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "pcdist/lidar/decimation.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/rings.hpp"
#include "support/kitti.hpp"
#include "support/angles.hpp"
#include "support/ringed_scan.hpp"

namespace pcdist::lidar {
namespace {

using pcdist::testing::kDeg;

/// Horizontal range at which the beam (elevation e, origin height h) at azimuth a meets the surface.
using Surface = std::function<double(double e, double a, double h)>;

using RingedTestScan = pcdist::testing::RingedScan;

struct ScanSpec {
  std::vector<double> elevation_rad;  ///< per ring, top first
  std::vector<int> ids;               ///< per ring (default 0, 1, 2, ...)
  double offset_m = 0.0;              ///< beam-origin height of every ring
  double from_rad = -std::numbers::pi, to_rad = std::numbers::pi, step_rad = 0.2 * kDeg;
  double stagger_rad = 0.07 * kDeg;   ///< ring k starts k * stagger later: azimuths differ between rings
};

/// Rings of points where each beam meets `surface`: (r cos a, r sin a, h + r tan e).
RingedTestScan scan_of(const Surface& surface, const ScanSpec& s) {
  std::vector<std::array<double, 3>> xyz;
  RingedTestScan out;
  for (std::size_t k = 0; k < s.elevation_rad.size(); ++k) {
    for (double a = s.from_rad + static_cast<double>(k) * s.stagger_rad; a < s.to_rad; a += s.step_rad) {
      const double e = s.elevation_rad[k], r = surface(e, a, s.offset_m);
      xyz.push_back({r * std::cos(a), r * std::sin(a), s.offset_m + r * std::tan(e)});
      out.ring.push_back(s.ids.empty() ? static_cast<int>(k) : s.ids[k]);
    }
  }
  out.points.resize(static_cast<Eigen::Index>(xyz.size()), 3);
  for (std::size_t i = 0; i < xyz.size(); ++i)
    for (int c = 0; c < 3; ++c) out.points(static_cast<Eigen::Index>(i), c) = static_cast<float>(xyz[i][c]);
  return out;
}

std::vector<double> elevations_deg(double top, double step, int count) {
  std::vector<double> e;
  for (int k = 0; k < count; ++k) e.push_back((top - step * k) * kDeg);
  return e;
}

double hypot_xy(const Cloud& p, Eigen::Index i) { return std::hypot(static_cast<double>(p(i, 0)), static_cast<double>(p(i, 1))); }
double azimuth(const Cloud& p, Eigen::Index i) { return std::atan2(static_cast<double>(p(i, 1)), static_cast<double>(p(i, 0))); }

RingUpsampleOptions with_method(UpsampleMethod m) {
  RingUpsampleOptions o;
  o.method = m;
  return o;
}

// Vertical cylinder wall r = R seen by beams from the origin (h = 0, so fit_rings recovers e exactly
// although every ring has one range): the new ring lies on the wall, at the mean elevation.
TEST(RingUpsampling, InterpOnACylinderWallStaysOnTheWallAtTheMidElevation) {
  const double R = 10.0;
  ScanSpec spec;
  spec.elevation_rad = elevations_deg(-2.0, 1.0, 8);
  const RingedTestScan scan = scan_of([R](double, double, double) { return R; }, spec);
  const auto out = upsample_rings(scan.points, scan.ring);
  const Eigen::Index n = scan.points.rows();
  Eigen::Index lowest = 0;
  for (const int r : scan.ring) lowest += r == 7;
  EXPECT_EQ(out.new_points, n - lowest);  // every ring but the lowest makes one new point per point
  EXPECT_EQ(out.interpolated, out.new_points);
  EXPECT_EQ(out.gaps + out.discontinuities, 0);
  for (Eigen::Index k = n; k < out.points.rows(); ++k) {
    const int id = out.ring[static_cast<std::size_t>(k)];
    ASSERT_EQ(id % 2, 1);
    const double mid = 0.5 * (spec.elevation_rad[id / 2] + spec.elevation_rad[id / 2 + 1]);
    EXPECT_NEAR(hypot_xy(out.points, k), R, 1e-4) << k;
    EXPECT_NEAR(out.points(k, 2), R * std::tan(mid), 1e-4) << k;
    EXPECT_NEAR(azimuth(out.points, k), azimuth(scan.points, out.source[static_cast<std::size_t>(k)]), 1e-6);
  }
}

/// max |f''| on [lo, hi] from central second differences on a fine grid (f smooth there).
double max_second_derivative(const std::function<double(double)>& f, double lo, double hi) {
  const double step = 1e-4;
  double m = 0.0;
  for (double x = lo; x <= hi; x += (hi - lo) / 50) m = std::max(m, std::abs(f(x + step) - 2 * f(x) + f(x - step)) / (step * step));
  return m;
}

// A tilted plane z = -1.73 + 0.1 x + 0.05 y (rising ahead: faces the sensor) seen from beams at
// h = 0.2. The ranges of neighbouring kept rings differ by 8-12 %, yet nothing is taken for a depth
// jump. Oracle: the new point lies on the mid beam (e_m = mean elevation) at the azimuth of its
// upper point, at the range r* where that beam meets the plane, up to the error of linear
// interpolation: the mean of r at e_m +- d misses r(e_m) by at most d^2/2 max|r_ee| (d = half the
// ring spacing), and the lower ring's range, blended between azimuth neighbours delta apart, is off
// by at most delta^2/8 max|r_aa| (weighted 1/2); plus 1 mm for float32 coordinates and fitted beams. About 3 cm here:
// second order, where taking the upper ring's range instead would be off by ~0.6 m.
TEST(RingUpsampling, InterpOnATiltedPlaneMatchesTheRayPlaneIntersectionToFirstOrder) {
  const double h = 0.2;
  auto plane = [](double e, double a, double origin) {
    return (-1.73 - origin) / (std::tan(e) - 0.1 * std::cos(a) - 0.05 * std::sin(a));
  };
  ScanSpec spec;
  spec.elevation_rad = elevations_deg(-4.0, 1.0, 9);
  spec.offset_m = h;
  spec.from_rad = -40 * kDeg;
  spec.to_rad = 40 * kDeg;
  const RingedTestScan scan = scan_of(plane, spec);
  const auto out = upsample_rings(scan.points, scan.ring);
  EXPECT_EQ(out.discontinuities, 0);
  const double d = 0.5 * kDeg;
  Eigen::Index checked = 0;
  double worst = 0.0;  // largest error / tolerance
  for (Eigen::Index k = scan.points.rows(); k < out.points.rows(); ++k) {
    const int id = out.ring[static_cast<std::size_t>(k)];
    const double e_u = spec.elevation_rad[id / 2], e_l = spec.elevation_rad[id / 2 + 1], e_m = 0.5 * (e_u + e_l);
    const double a = azimuth(out.points, k), r = hypot_xy(out.points, k);
    if (std::abs(a) > 39 * kDeg) continue;  // at the ends of the sector the ring below has one neighbour only
    const double r_ee = max_second_derivative([&](double e) { return plane(e, a, h); }, e_l, e_u);
    const double r_aa = max_second_derivative([&](double x) { return plane(e_l, x, h); }, a - spec.step_rad, a + spec.step_rad);
    const double tolerance = d * d / 2 * r_ee + 0.5 * spec.step_rad * spec.step_rad / 8 * r_aa + 1e-3;
    EXPECT_NEAR(r, plane(e_m, a, h), tolerance) << "point " << k << " ring " << id;
    const double r_upper = hypot_xy(scan.points, out.source[static_cast<std::size_t>(k)]);
    EXPECT_LT(tolerance, 0.2 * std::abs(r_upper - plane(e_m, a, h)));  // far below the error of not interpolating
    worst = std::max(worst, std::abs(r - plane(e_m, a, h)) / tolerance);
    EXPECT_NEAR(out.points(k, 2), h + r * std::tan(e_m), 1e-4);
    ++checked;
  }
  EXPECT_GT(checked, 1000);
  EXPECT_GT(worst, 0.5);  // the bound is not loose: the second-order error is really there (linear in range)
}

// Walls at 10 m and 20 m: in the sector 0-60 deg the even rings see the far wall and the odd rings the
// near one (a depth jump between every pair of neighbouring rings), elsewhere all see the near wall.
// No output point of interp or midpoint may lie between the walls; interp keeps the upper point's range.
TEST(RingUpsampling, DepthJumpsAreNotBridged) {
  auto walls = [](double e, double a, double) {
    const bool far_sector = a >= 0.0 && a < 60 * kDeg;
    const int ring = static_cast<int>(std::lround((-4 * kDeg - e) / kDeg));
    return far_sector && ring % 2 == 0 ? 20.0 : 10.0;
  };
  ScanSpec spec;
  spec.elevation_rad = elevations_deg(-4.0, 1.0, 6);
  const RingedTestScan scan = scan_of(walls, spec);
  for (const auto method : {UpsampleMethod::interp, UpsampleMethod::midpoint}) {
    const auto out = upsample_rings(scan.points, scan.ring, with_method(method));
    EXPECT_GT(out.discontinuities, 5 * 250) << to_string(method);  // 5 pairs, ~300 upper points each in the sector
    EXPECT_GT(out.interpolated, 5 * 1000) << to_string(method);
    for (Eigen::Index k = scan.points.rows(); k < out.points.rows(); ++k) {
      const double r = hypot_xy(out.points, k);
      EXPECT_TRUE(std::abs(r - 10.0) < 1e-3 || std::abs(r - 20.0) < 1e-3) << to_string(method) << " point " << k << " at " << r;
      if (method == UpsampleMethod::interp) {
        const double r_source = hypot_xy(scan.points, out.source[static_cast<std::size_t>(k)]);
        EXPECT_NEAR(r, r_source, 1e-3) << k;  // either both rings see one wall, or the upper point's range is kept
      }
    }
  }
}

// The lower ring misses a 10 deg sector: upper points farther than the window from every lower point
// make no point (oracle: naive azimuth distances), the rest interpolate.
TEST(RingUpsampling, GapsInTheRingBelowMakeNoPoint) {
  ScanSpec spec;
  spec.elevation_rad = elevations_deg(-3.0, 1.0, 2);
  spec.from_rad = -30 * kDeg;
  spec.to_rad = 30 * kDeg;
  RingedTestScan full = scan_of([](double, double, double) { return 12.0; }, spec);
  RingedTestScan scan;
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < full.points.rows(); ++i) {
    const double a = azimuth(full.points, i);
    if (!(full.ring[static_cast<std::size_t>(i)] == 1 && a > 5 * kDeg && a < 15 * kDeg)) keep.push_back(i);
  }
  scan.points.resize(static_cast<Eigen::Index>(keep.size()), 3);
  for (std::size_t k = 0; k < keep.size(); ++k) {
    scan.points.row(static_cast<Eigen::Index>(k)) = full.points.row(keep[k]);
    scan.ring.push_back(full.ring[static_cast<std::size_t>(keep[k])]);
  }
  const RingUpsampleOptions o;
  Eigen::Index expected_gaps = 0;
  for (Eigen::Index i = 0; i < scan.points.rows(); ++i) {
    if (scan.ring[static_cast<std::size_t>(i)] != 0) continue;
    double nearest = 1e9;
    for (Eigen::Index j = 0; j < scan.points.rows(); ++j)
      if (scan.ring[static_cast<std::size_t>(j)] == 1) nearest = std::min(nearest, std::abs(azimuth(scan.points, i) - azimuth(scan.points, j)));
    expected_gaps += nearest > o.azimuth_window_rad;
  }
  ASSERT_GT(expected_gaps, 40);
  for (const auto method : {UpsampleMethod::interp, UpsampleMethod::midpoint}) {
    const auto out = upsample_rings(scan.points, scan.ring, with_method(method));
    EXPECT_EQ(out.gaps, expected_gaps) << to_string(method);
    EXPECT_EQ(out.new_points + out.gaps, std::count(scan.ring.begin(), scan.ring.end(), 0)) << to_string(method);
    for (Eigen::Index k = scan.points.rows(); k < out.points.rows(); ++k) {
      const double a = azimuth(out.points, k);
      EXPECT_FALSE(a > 5.6 * kDeg && a < 14.4 * kDeg) << to_string(method) << " point in the gap at " << a / kDeg << " deg";
    }
  }
}

// Two rings on the wall x = 10, hand-made: each upper point pairs with the lower point nearest in
// azimuth (A-D, B-E, C-E), the lowest ring makes none.
TEST(RingUpsampling, MidpointMatchesHandComputedMidpoints) {
  Cloud p(5, 3);
  p << 10.f, 0.f, -0.5f,   // A, ring 0
      10.f, 0.2f, -0.5f,     // B, ring 0
      10.f, 0.4f, -0.5f,     // C, ring 0
      10.f, 0.05f, -1.f,     // D, ring 1
      10.f, 0.3f, -1.f;      // E, ring 1
  RingUpsampleOptions o = with_method(UpsampleMethod::midpoint);
  o.azimuth_window_rad = 0.05;
  const auto out = upsample_rings(p, {0, 0, 0, 1, 1}, o);
  ASSERT_EQ(out.points.rows(), 8);
  Eigen::Matrix3d expected;
  expected << 10, 0.025, -0.75,  // (A + D) / 2
      10, 0.25, -0.75,           // (B + E) / 2
      10, 0.35, -0.75;           // (C + E) / 2
  for (Eigen::Index k = 0; k < 3; ++k)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(out.points(5 + k, c), expected(k, c), 1e-6) << k << " " << c;
  EXPECT_TRUE(out.points.topRows(5) == p);
  EXPECT_EQ(out.ring, (std::vector<int>{0, 0, 0, 2, 2, 1, 1, 1}));
  EXPECT_EQ(out.source, (std::vector<Eigen::Index>{0, 1, 2, 3, 4, 0, 1, 2}));
  // the default window (0.5 deg) is narrower than B's and C's distance to E (0.57 deg): only A pairs
  const auto narrow = upsample_rings(p, {0, 0, 0, 1, 1}, with_method(UpsampleMethod::midpoint));
  EXPECT_EQ(narrow.new_points, 1);
  EXPECT_EQ(narrow.gaps, 2);
}

TEST(RingUpsampling, DuplicateHasEveryPointExactlyTwice) {
  ScanSpec spec;
  spec.elevation_rad = elevations_deg(-4.0, 1.0, 5);
  spec.from_rad = -40 * kDeg;
  spec.to_rad = 40 * kDeg;
  const RingedTestScan scan = scan_of([](double e, double a, double h) { return (-1.73 - h) / (std::tan(e) - 0.1 * std::cos(a)); }, spec);
  const auto out = upsample_rings(scan.points, scan.ring, with_method(UpsampleMethod::duplicate));
  ASSERT_EQ(out.points.rows(), 2 * scan.points.rows());
  EXPECT_EQ(out.new_points, scan.points.rows());
  std::map<std::array<float, 3>, int> count_in, count_out;
  for (Eigen::Index i = 0; i < scan.points.rows(); ++i) ++count_in[{scan.points(i, 0), scan.points(i, 1), scan.points(i, 2)}];
  for (Eigen::Index i = 0; i < out.points.rows(); ++i) ++count_out[{out.points(i, 0), out.points(i, 1), out.points(i, 2)}];
  ASSERT_EQ(count_in.size(), static_cast<std::size_t>(scan.points.rows()));  // the input points are distinct
  for (const auto& [xyz, c] : count_out) {
    EXPECT_EQ(c, 2);
    EXPECT_EQ(count_in.count(xyz), 1u);
  }
  for (std::size_t k = 0; k < out.ring.size(); ++k) {
    EXPECT_EQ(out.ring[k], 2 * scan.ring[static_cast<std::size_t>(out.source[k])]);  // a copy stays on its ring
    EXPECT_TRUE(out.points.row(static_cast<Eigen::Index>(k)) == scan.points.row(out.source[k]));
  }
}

/// Output ids from top to bottom (mean z per id, descending) for the wall scan with these input ids.
std::vector<int> ids_top_down(const std::vector<int>& ids, UpsampleMethod method) {
  ScanSpec spec;
  spec.elevation_rad = elevations_deg(-3.0, 1.0, static_cast<int>(ids.size()));
  spec.ids = ids;
  const RingedTestScan scan = scan_of([](double, double, double) { return 10.0; }, spec);
  const auto out = upsample_rings(scan.points, scan.ring, with_method(method));
  std::map<int, std::pair<double, int>> z_sum;
  for (std::size_t k = 0; k < out.ring.size(); ++k) {
    z_sum[out.ring[k]].first += out.points(static_cast<Eigen::Index>(k), 2);
    ++z_sum[out.ring[k]].second;
  }
  std::vector<std::pair<double, int>> by_height;
  for (const auto& [id, s] : z_sum) by_height.emplace_back(s.first / s.second, id);
  std::sort(by_height.rbegin(), by_height.rend());
  std::vector<int> top_down;
  for (const auto& [z, id] : by_height) top_down.push_back(id);
  return top_down;
}

TEST(RingUpsampling, KeptAndNewRingIdsInterleave) {
  for (const auto method : {UpsampleMethod::interp, UpsampleMethod::midpoint}) {
    // consecutive ids (firing order): kept i -> 2 i, new rings odd
    EXPECT_EQ(ids_top_down({0, 1, 2, 3}, method), (std::vector<int>{0, 1, 2, 3, 4, 5, 6})) << to_string(method);
    // the original even or odd ids of a decimated scan are kept
    EXPECT_EQ(ids_top_down({0, 2, 4, 6}, method), (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));
    EXPECT_EQ(ids_top_down({1, 3, 5, 7}, method), (std::vector<int>{1, 2, 3, 4, 5, 6, 7}));
    // ids counting upwards (ring 0 the lowest beam): neighbours in elevation, not in id order of appearance
    EXPECT_EQ(ids_top_down({3, 2, 1, 0}, method), (std::vector<int>{6, 5, 4, 3, 2, 1, 0}));
    EXPECT_EQ(ids_top_down({12, 8, 6, 2}, method), (std::vector<int>{12, 10, 8, 7, 6, 4, 2}));
  }
}

// With the HDL-64E table and the original beam ids, the new ring sits at the table's dropped beam,
// calibrated by the neighbours: rings at T[b] + 0.1 deg give new rings at T[m] + 0.1 deg. Between
// beams 30 and 32 (the block boundary: 1/3 deg above 31, 1/2 deg below) that is 0.08 deg above the
// mean elevation, which is what the scan-only fit gives.
TEST(RingUpsampling, InterpWithABeamTableUsesTheDroppedBeamsElevation) {
  const BeamTable table = hdl64();
  const double R = 10.0, calibration = 0.1 * kDeg;
  ScanSpec spec;
  spec.ids = {26, 28, 30, 32, 34};
  for (const int b : spec.ids) spec.elevation_rad.push_back(table.elevation_rad[static_cast<std::size_t>(b)] + calibration);
  const RingedTestScan scan = scan_of([R](double, double, double) { return R; }, spec);
  RingUpsampleOptions o;
  o.beams = &table;
  const auto out = upsample_rings(scan.points, scan.ring, o);
  const auto plain = upsample_rings(scan.points, scan.ring);
  ASSERT_EQ(out.points.rows(), plain.points.rows());
  bool boundary_seen = false;
  for (Eigen::Index k = scan.points.rows(); k < out.points.rows(); ++k) {
    const int m = out.ring[static_cast<std::size_t>(k)];
    EXPECT_NEAR(hypot_xy(out.points, k), R, 1e-4);
    EXPECT_NEAR(out.points(k, 2), R * std::tan(table.elevation_rad[static_cast<std::size_t>(m)] + calibration), 1e-4) << m;
    if (m == 31) {
      boundary_seen = true;
      EXPECT_GT(out.points(k, 2) - plain.points(k, 2), 0.012);  // 10 m * 0.083 deg = 1.45 cm
    }
  }
  EXPECT_TRUE(boundary_seen);
  // consecutive ids are not beam ids; ids beyond the table are not either
  const RingedTestScan consecutive = scan_of([R](double, double, double) { return R; }, {.elevation_rad = spec.elevation_rad});
  EXPECT_THROW(upsample_rings(consecutive.points, consecutive.ring, o), std::invalid_argument);
  RingedTestScan beyond = scan;
  for (int& r : beyond.ring) r += 40;
  EXPECT_THROW(upsample_rings(beyond.points, beyond.ring, o), std::invalid_argument);
}

TEST(RingUpsampling, BadInputThrowsNamingTheFunction) {
  const RingedTestScan scan = scan_of([](double, double, double) { return 10.0; }, {.elevation_rad = elevations_deg(-3.0, 1.0, 2)});
  auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message([&] { upsample_rings(Cloud(0, 3), {}); }).find("upsample_rings"), std::string::npos);
  EXPECT_NE(message([&] { upsample_rings(scan.points, {0, 1}); }).find("ring ids for"), std::string::npos);
  std::vector<int> negative = scan.ring;
  negative[3] = -1;
  EXPECT_NE(message([&] { upsample_rings(scan.points, negative); }).find("point 3 has ring -1"), std::string::npos);
  RingUpsampleOptions o;
  o.depth_tolerance = 1.0;
  EXPECT_NE(message([&] { upsample_rings(scan.points, scan.ring, o); }).find("depth_tolerance"), std::string::npos);
  o = {};
  o.azimuth_window_rad = 0.0;
  EXPECT_NE(message([&] { upsample_rings(scan.points, scan.ring, o); }).find("azimuth_window_rad"), std::string::npos);
  Cloud nan = scan.points;
  nan(2, 1) = std::nanf("");
  EXPECT_NE(message([&] { upsample_rings(nan, scan.ring); }).find("upsample_rings"), std::string::npos);
  EXPECT_EQ(parse_upsample_method("midpoint"), UpsampleMethod::midpoint);
  for (const auto m : {UpsampleMethod::duplicate, UpsampleMethod::interp, UpsampleMethod::midpoint})
    EXPECT_EQ(parse_upsample_method(to_string(m)), m);
  EXPECT_NE(message([] { parse_upsample_method("bicubic"); }).find("'bicubic'"), std::string::npos);
}

// ---- real KITTI scans --------------------------------------------------------------------------

/// Fraction of `truth` points with a point of `cloud` within `radius` (brute force).
double recall_within(const Cloud& truth, const Cloud& cloud, double radius) {
  Eigen::Index hit = 0;
  for (Eigen::Index i = 0; i < truth.rows(); ++i) {
    const Eigen::RowVector3d t = truth.row(i).cast<double>();
    for (Eigen::Index j = 0; j < cloud.rows(); ++j) {
      if ((cloud.row(j).cast<double>() - t).squaredNorm() <= radius * radius) { ++hit; break; }
    }
  }
  return static_cast<double>(hit) / static_cast<double>(truth.rows());
}

// Decimate (even rings kept, as `pcdist decimate` does), upsample, and count the dropped-ring
// points of the real scan that get an output point within 0.1 m: interp must recover more of them
// than duplicating the input does. Fractions are printed (measured values in the README).
TEST(RingUpsampling, InterpRecoversMoreDroppedRingPointsThanDuplicateOnKitti) {
  const auto dir = pcdist::testing::kitti_dir();
  PCDIST_REQUIRE_KITTI("000006.bin", "000007.bin");
  for (const char* name : {"000006.bin", "000007.bin"}) {
    const PointFile file = read_point_file(dir / name);
    const auto rings = rings_from_firing_order(file.points);
    const PointFile low = decimate(file, rings.ring, KeepRings::even);
    const auto low_rings = rings_from_column(low.extras, low.extra_names);
    Cloud dropped(file.points.rows() - low.points.rows(), 3);
    Eigen::Index d = 0;
    for (Eigen::Index i = 0; i < file.points.rows(); ++i)
      if (!is_kept(rings.ring[static_cast<std::size_t>(i)], KeepRings::even)) dropped.row(d++) = file.points.row(i);
    ASSERT_EQ(d, dropped.rows());
    const BeamTable table = hdl64();
    std::map<std::string, double> recall;
    for (const std::string row : {"duplicate", "midpoint", "interp", "interp --beams hdl64"}) {
      RingUpsampleOptions o = with_method(parse_upsample_method(row.substr(0, row.find(' '))));
      if (row.find("hdl64") != std::string::npos) o.beams = &table;
      const auto out = upsample_rings(low.points, low_rings.ring, o);
      recall[row] = recall_within(dropped, out.points, 0.1);
      std::printf("[ KITTI    ] %s %s: %ld -> %ld points (%ld interpolated, %ld at depth jumps, %ld in gaps), "
                  "dropped-ring recall@0.1m %.4f\n",
                  name, row.c_str(), static_cast<long>(low.points.rows()), static_cast<long>(out.points.rows()),
                  static_cast<long>(out.interpolated), static_cast<long>(out.discontinuities), static_cast<long>(out.gaps), recall[row]);
    }
    EXPECT_GT(recall["interp"], recall["duplicate"]) << name;
  }
}

}  // namespace
}  // namespace pcdist::lidar

namespace pcdist::lidar {
namespace {

// 4x: three new rings between kept rings 0 and 4 (and 4 and 8) of a wall at 10 m seen from the origin, at
// t = 1/4, 1/2, 3/4 of the way down in elevation (hand values: tan of -3 - {1, 2, 3} deg), ids 1 2 3 and 5 6 7.
TEST(RingUpsampling, FactorFourInterpPlacesThreeRingsAtTheQuarterElevations) {
  ScanSpec spec;
  spec.elevation_rad = {-3.0 * kDeg, -7.0 * kDeg, -11.0 * kDeg};
  spec.ids = {0, 4, 8};
  spec.from_rad = -10 * kDeg;
  spec.to_rad = 10 * kDeg;
  const RingedTestScan scan = scan_of([](double, double, double) { return 10.0; }, spec);
  RingUpsampleOptions o;
  o.factor = 4;
  const auto out = upsample_rings(scan.points, scan.ring, o);
  std::map<int, int> count;
  for (Eigen::Index k = scan.points.rows(); k < out.points.rows(); ++k) {
    const int id = out.ring[static_cast<std::size_t>(k)];
    ++count[id];
    EXPECT_NEAR(hypot_xy(out.points, k), 10.0, 1e-4);
    EXPECT_NEAR(out.points(k, 2), 10.0 * std::tan((-3.0 - id) * kDeg), 1e-4) << id;
  }
  const int upper_points = static_cast<int>(std::count(scan.ring.begin(), scan.ring.end(), 0));
  EXPECT_EQ(count, (std::map<int, int>{{1, upper_points}, {2, upper_points}, {3, upper_points},
                                       {5, static_cast<int>(std::count(scan.ring.begin(), scan.ring.end(), 4))},
                                       {6, static_cast<int>(std::count(scan.ring.begin(), scan.ring.end(), 4))},
                                       {7, static_cast<int>(std::count(scan.ring.begin(), scan.ring.end(), 4))}}));
  // duplicate: every point four times; factor 2 is unchanged by the new option
  RingUpsampleOptions d = with_method(UpsampleMethod::duplicate);
  d.factor = 4;
  EXPECT_EQ(upsample_rings(scan.points, scan.ring, d).points.rows(), 4 * scan.points.rows());
  RingUpsampleOptions two;
  two.factor = 2;
  const auto a = upsample_rings(scan.points, scan.ring, two), b = upsample_rings(scan.points, scan.ring);
  EXPECT_TRUE(a.points == b.points);
  EXPECT_EQ(a.ring, b.ring);
  o.factor = 3;
  EXPECT_THROW(upsample_rings(scan.points, scan.ring, o), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::lidar

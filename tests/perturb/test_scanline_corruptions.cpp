// Scan-line corruptions against a synthetic scan built here from known beams (elevation e_b,
// origin height h_b): every expected elevation, range and spacing below comes from those known
// beams and hand formulas, not from the library's ring fits. Plus a smoke test on KITTI 000006.

#include <gtest/gtest.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <limits>
#include <numbers>
#include <string>

#include "lidar/test_point_file_support.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/rings.hpp"
#include "pcdist/perturb/scanline_corruptions.hpp"
#include "support/kitti.hpp"
#include "support/angles.hpp"

namespace pcdist::testing {
namespace {

using pcdist::testing::kDeg;

/// Eight beams, id 0 at the top (as on KITTI): an upper block 0.4 deg apart fired from 0.20 m and a
/// lower block 0.5 deg apart fired from 0.12 m, 0.5 deg between the blocks.
struct Beam {
  double elevation_rad, origin_m;
};
const std::vector<Beam> kBeams = {
    {-1.0 * kDeg, 0.20}, {-1.4 * kDeg, 0.20}, {-1.8 * kDeg, 0.20}, {-2.2 * kDeg, 0.20},
    {-2.7 * kDeg, 0.12}, {-3.2 * kDeg, 0.12}, {-3.7 * kDeg, 0.12}, {-4.2 * kDeg, 0.12},
};

/// s_b by hand: beams are listed in descending elevation, so the neighbours in elevation order
/// are b - 1 and b + 1.
double spacing_of_beam(std::size_t b) {
  if (b == 0) return kBeams[0].elevation_rad - kBeams[1].elevation_rad;
  if (b + 1 == kBeams.size()) return kBeams[b - 1].elevation_rad - kBeams[b].elevation_rad;
  return (kBeams[b - 1].elevation_rad - kBeams[b + 1].elevation_rad) / 2.0;
}

struct SyntheticScan {
  Cloud points;
  std::vector<int> ring;
};

/// `per_beam` points per beam at azimuths evenly over [-40, 40) deg; on the left (azimuth < 0) a
/// cylinder wall at r = 8 m, on the right a wall at 40 m in front of which the lower beams reach the
/// ground plane z = -1.73 m. Each point sits exactly on z = h_b + r tan(e_b) (up to float rounding).
SyntheticScan synthetic_scan(int per_beam) {
  SyntheticScan scan{Cloud(static_cast<Eigen::Index>(kBeams.size()) * per_beam, 3), {}};
  Eigen::Index row = 0;
  for (std::size_t b = 0; b < kBeams.size(); ++b) {
    const auto [e, h] = kBeams[b];
    for (int j = 0; j < per_beam; ++j) {
      const double azimuth = (-40.0 + 80.0 * (j + 0.5) / per_beam) * kDeg;
      const double ground_r = (-1.73 - h) / std::tan(e);
      const double r = azimuth < 0.0 ? 8.0 : std::min(40.0, ground_r);
      scan.points.row(row++) << float(r * std::cos(azimuth)), float(r * std::sin(azimuth)), float(h + r * std::tan(e));
      scan.ring.push_back(static_cast<int>(b));
    }
  }
  return scan;
}

/// Elevation, range and azimuth of a point about the origin of beam b.
struct BeamPolar {
  double elevation, rho, azimuth;
};
BeamPolar about_beam(const Cloud& c, Eigen::Index i, std::size_t b) {
  const double r = std::hypot(double(c(i, 0)), double(c(i, 1))), dz = double(c(i, 2)) - kBeams[b].origin_m;
  return {std::atan2(dz, r), std::hypot(r, dz), std::atan2(double(c(i, 1)), double(c(i, 0)))};
}

/// Elevation change of every point divided by its beam's spacing.
std::vector<double> offsets_in_spacings(const SyntheticScan& scan, const Cloud& moved) {
  std::vector<double> t;
  for (Eigen::Index i = 0; i < scan.points.rows(); ++i) {
    const auto b = static_cast<std::size_t>(scan.ring[i]);
    t.push_back((about_beam(moved, i, b).elevation - about_beam(scan.points, i, b).elevation) / spacing_of_beam(b));
  }
  return t;
}

double mean_of(const std::vector<double>& v) {
  double s = 0.0;
  for (const double x : v) s += x;
  return s / double(v.size());
}

double variance_of(const std::vector<double>& v) {
  const double m = mean_of(v);
  double s = 0.0;
  for (const double x : v) s += (x - m) * (x - m);
  return s / double(v.size());
}

bool rows_identical(const Cloud& a, Eigen::Index i, const Cloud& b, Eigen::Index j) {
  return a(i, 0) == b(j, 0) && a(i, 1) == b(j, 1) && a(i, 2) == b(j, 2);
}

// Tolerances on the synthetic scan: coordinates are floats at up to 40 m (ulp 3.8e-6 m), so a
// point's elevation about its origin is known to ~1e-7 rad and its range to ~4e-6 m; the ring fits
// inherit errors of the same order. 1e-6 rad is 1/7000 of the smallest spacing (0.4 deg).
constexpr double kElevationTol = 1e-6, kRhoTol = 2e-5, kAzimuthTol = 1e-6;

TEST(ScanlineCorruptions, LocalBeamSpacingByHand) {
  // sorted: 0 (gap 1), 1 (gaps 1 and 2), 3 (gap 2), given out of order
  EXPECT_EQ(perturb::local_beam_spacing({3.0, 0.0, 1.0}), (std::vector<double>{2.0, 1.0, 1.5}));
  EXPECT_EQ(perturb::local_beam_spacing({0.5, -0.5}), (std::vector<double>{1.0, 1.0}));
}

TEST(ScanlineCorruptions, ShiftByHalfASpacingGoesHalfWayDownAboutTheOwnOrigin) {
  const SyntheticScan scan = synthetic_scan(200);
  const auto out = perturb::shift_rings(scan.points, scan.ring, lidar::KeepRings::even, 0.5);
  ASSERT_EQ(out.points.rows(), scan.points.rows());
  EXPECT_EQ(out.ring, scan.ring);
  for (Eigen::Index i = 0; i < scan.points.rows(); ++i) {
    const auto b = static_cast<std::size_t>(scan.ring[i]);
    if (b % 2 == 0) {
      EXPECT_TRUE(rows_identical(out.points, i, scan.points, i)) << "kept ring " << b << " is untouched";
      continue;
    }
    const BeamPolar before = about_beam(scan.points, i, b), after = about_beam(out.points, i, b);
    EXPECT_NEAR(after.elevation, kBeams[b].elevation_rad - 0.5 * spacing_of_beam(b), kElevationTol) << "ring " << b;
    EXPECT_NEAR(after.rho, before.rho, kRhoTol);
    EXPECT_NEAR(after.azimuth, before.azimuth, kAzimuthTol);
    // rings 1 and 5 have equal gaps above and below: exactly half-way to the next lower beam
    if (b == 1 || b == 5) {
      EXPECT_NEAR(after.elevation, (kBeams[b].elevation_rad + kBeams[b + 1].elevation_rad) / 2.0, kElevationTol);
    }
  }
  // ring 3 sits between a 0.4 and a 0.5 deg gap: s = 0.45 deg, shifted by 0.225 deg
  const auto ring3 = std::find(scan.ring.begin(), scan.ring.end(), 3) - scan.ring.begin();
  EXPECT_NEAR(about_beam(out.points, ring3, 3).elevation, -2.425 * kDeg, kElevationTol);
}

TEST(ScanlineCorruptions, ShiftWithAPredicateAndFractionZero) {
  const SyntheticScan scan = synthetic_scan(50);
  const auto top = perturb::shift_rings(scan.points, scan.ring, [](int id) { return id == 0; }, 1.0);
  for (Eigen::Index i = 0; i < scan.points.rows(); ++i) {
    if (scan.ring[i] == 0) {
      EXPECT_NEAR(about_beam(top.points, i, 0).elevation, kBeams[1].elevation_rad, kElevationTol);  // one spacing down
    } else {
      EXPECT_TRUE(rows_identical(top.points, i, scan.points, i));
    }
  }
  const auto none = perturb::shift_rings(scan.points, scan.ring, lidar::KeepRings::odd, 0.0);
  EXPECT_TRUE(none.points.cwiseEqual(scan.points).all());
}

// 20000 points: the sample standard deviation of N(0, f^2) draws has a standard error of
// f / sqrt(2N) (0.5 % of f), the mean f / sqrt(N); the bands are 5 standard errors, so a fixed seed
// passes unless the distribution is wrong (a wrong spacing, e.g. the sensor-frame elevation or one
// neighbour instead of two, is off by >= 10 % on these beams).
TEST(ScanlineCorruptions, ElevationJitterHasTheRequestedSpreadInSpacings) {
  const SyntheticScan scan = synthetic_scan(2500);
  const double n = double(scan.points.rows());
  for (const double fraction : {0.25, 0.5, 1.0}) {
    const auto out = perturb::elevation_jitter(scan.points, scan.ring, fraction, 11);
    ASSERT_EQ(out.points.rows(), scan.points.rows());
    EXPECT_EQ(out.ring, scan.ring);
    const auto t = offsets_in_spacings(scan, out.points);
    EXPECT_NEAR(mean_of(t), 0.0, 5.0 * fraction / std::sqrt(n)) << fraction;
    EXPECT_NEAR(std::sqrt(variance_of(t)) / fraction, 1.0, 5.0 / std::sqrt(2.0 * n)) << fraction;
    for (Eigen::Index i = 0; i < scan.points.rows(); i += 97) {
      const auto b = static_cast<std::size_t>(scan.ring[i]);
      EXPECT_NEAR(about_beam(out.points, i, b).rho, about_beam(scan.points, i, b).rho, kRhoTol);
      EXPECT_NEAR(about_beam(out.points, i, b).azimuth, about_beam(scan.points, i, b).azimuth, kAzimuthTol);
    }
  }
  const auto still = perturb::elevation_jitter(scan.points, scan.ring, 0.0, 11);
  EXPECT_TRUE(still.points.cwiseEqual(scan.points).all());
}

// U(-1/2, 1/2) in spacings: variance 1/12 with standard error sqrt((1/80 - 1/144) / N) = 5.3e-4
// for N = 20000; ten equal bins hold N/10 each, binomial sd sqrt(N 0.1 0.9) = 42. Bands: 5 sd.
TEST(ScanlineCorruptions, SpreadBetweenLinesIsUniformOverOneSpacing) {
  const SyntheticScan scan = synthetic_scan(2500);
  const double n = double(scan.points.rows());
  const auto out = perturb::spread_between_lines(scan.points, scan.ring, 4);
  ASSERT_EQ(out.points.rows(), scan.points.rows());
  EXPECT_EQ(out.ring, scan.ring);
  const auto t = offsets_in_spacings(scan, out.points);
  const double edge = 0.5 + kElevationTol / (0.4 * kDeg);
  std::vector<int> bins(10, 0);
  for (const double x : t) {
    ASSERT_GE(x, -edge);
    ASSERT_LE(x, edge);
    ++bins[static_cast<std::size_t>(std::clamp(int(std::floor((x + 0.5) * 10.0)), 0, 9))];
  }
  EXPECT_NEAR(mean_of(t), 0.0, 5.0 * std::sqrt(1.0 / 12.0 / n));
  EXPECT_NEAR(variance_of(t), 1.0 / 12.0, 5.0 * std::sqrt((1.0 / 80.0 - 1.0 / 144.0) / n));
  for (const int count : bins) EXPECT_NEAR(count, n / 10.0, 5.0 * std::sqrt(n * 0.1 * 0.9));
}

TEST(ScanlineCorruptions, RemoveRingDropsExactlyThatRing) {
  const SyntheticScan scan = synthetic_scan(30);
  // elevations ascending: rings 7, 6, 5, 4, 3, ...; position floor(7 / 2) = 3 is ring 4
  const int median = perturb::median_elevation_ring(scan.points, scan.ring);
  EXPECT_EQ(median, 4);
  for (const int which : {median, 0, 7}) {
    const auto out = perturb::remove_ring(scan.points, scan.ring, which);
    Eigen::Index k = 0;  // naive filter: the surviving rows in order, bit for bit
    for (Eigen::Index i = 0; i < scan.points.rows(); ++i) {
      if (scan.ring[i] == which) continue;
      ASSERT_LT(k, out.points.rows());
      EXPECT_TRUE(rows_identical(out.points, k, scan.points, i));
      EXPECT_EQ(out.ring[k], scan.ring[i]);
      ++k;
    }
    EXPECT_EQ(k, out.points.rows());
    EXPECT_EQ(out.points.rows(), scan.points.rows() - 30);
    EXPECT_EQ(std::count(out.ring.begin(), out.ring.end(), which), 0);
  }
}

TEST(ScanlineCorruptions, RingIdsNeedNotBeDense) {
  const SyntheticScan scan = synthetic_scan(100);
  std::vector<int> sparse;
  for (const int r : scan.ring) sparse.push_back(10 * r + 3);
  EXPECT_EQ(perturb::median_elevation_ring(scan.points, sparse), 43);
  const auto dense_out = perturb::elevation_jitter(scan.points, scan.ring, 0.5, 2);
  const auto sparse_out = perturb::elevation_jitter(scan.points, sparse, 0.5, 2);
  EXPECT_TRUE(dense_out.points.cwiseEqual(sparse_out.points).all()) << "gaps in the ids do not change the spacing";
  EXPECT_EQ(sparse_out.ring, sparse);
}

TEST(ScanlineCorruptions, SeedsAreReproducible) {
  const SyntheticScan scan = synthetic_scan(100);
  const auto a = perturb::elevation_jitter(scan.points, scan.ring, 0.5, 7);
  const auto b = perturb::elevation_jitter(scan.points, scan.ring, 0.5, 7);
  const auto c = perturb::elevation_jitter(scan.points, scan.ring, 0.5, 8);
  EXPECT_TRUE(a.points.cwiseEqual(b.points).all());
  EXPECT_FALSE(a.points.cwiseEqual(c.points).all());
  const auto d = perturb::spread_between_lines(scan.points, scan.ring, 7);
  const auto e = perturb::spread_between_lines(scan.points, scan.ring, 7);
  const auto f = perturb::spread_between_lines(scan.points, scan.ring, 8);
  EXPECT_TRUE(d.points.cwiseEqual(e.points).all());
  EXPECT_FALSE(d.points.cwiseEqual(f.points).all());
}

TEST(ScanlineCorruptions, RingsWithFewPointsStillMove) {
  // ring 8: one point 0.4 deg below ring 7 about the lower origin; it borrows ring 7's offset
  // (fit_rings) and so sits at its own elevation: ring 7's spacing becomes (0.5 + 0.4) / 2 deg.
  SyntheticScan scan = synthetic_scan(50);
  const double e8 = -4.6 * kDeg, r8 = 8.0;
  scan.points.conservativeResize(scan.points.rows() + 1, 3);
  scan.points.row(scan.points.rows() - 1) << float(r8), 0.0f, float(0.12 + r8 * std::tan(e8));
  scan.ring.push_back(8);
  const auto out = perturb::shift_rings(scan.points, scan.ring, [](int id) { return id >= 7; }, 0.5);
  const Eigen::Index last = scan.points.rows() - 1;
  EXPECT_NEAR(about_beam(out.points, last, 7).elevation, e8 - 0.2 * kDeg, kElevationTol);  // s = 0.4 deg (one neighbour)
  const auto first7 = std::find(scan.ring.begin(), scan.ring.end(), 7) - scan.ring.begin();
  EXPECT_NEAR(about_beam(out.points, first7, 7).elevation, -4.2 * kDeg - 0.225 * kDeg, kElevationTol);
}

TEST(ScanlineCorruptions, ErrorsNameTheFunction) {
  const SyntheticScan scan = synthetic_scan(10);
  const auto& p = scan.points;
  const auto& r = scan.ring;
  const std::vector<int> short_ring(r.begin(), r.end() - 1);
  std::vector<int> negative = r;
  negative[3] = -1;
  Cloud nan_cloud = p;
  nan_cloud(5, 2) = std::numeric_limits<float>::quiet_NaN();
  const std::vector<int> one_ring(r.size(), 2);
  const auto keep_even = lidar::KeepRings::even;
  using F = std::function<void(const Cloud&, const std::vector<int>&)>;
  const std::vector<std::pair<std::string, F>> functions = {
      {"elevation_jitter", [](const Cloud& c, const std::vector<int>& g) { perturb::elevation_jitter(c, g, 0.5, 1); }},
      {"spread_between_lines", [](const Cloud& c, const std::vector<int>& g) { perturb::spread_between_lines(c, g, 1); }},
      {"shift_rings", [=](const Cloud& c, const std::vector<int>& g) { perturb::shift_rings(c, g, keep_even, 0.5); }},
      {"remove_ring", [](const Cloud& c, const std::vector<int>& g) { perturb::remove_ring(c, g, 2); }},
      {"median_elevation_ring", [](const Cloud& c, const std::vector<int>& g) { perturb::median_elevation_ring(c, g); }},
  };
  for (const auto& [name, call] : functions) {
    const std::string fn = "pcdist::perturb::" + name;
    expect_contains(error_of<std::invalid_argument>([&] { call(p, short_ring); }), {fn, "one ring id per point"});
    expect_contains(error_of<std::invalid_argument>([&] { call(p, negative); }), {fn, ">= 0"});
    expect_contains(error_of<std::invalid_argument>([&] { call(nan_cloud, r); }), {fn, "non-finite"});
    expect_contains(error_of<std::invalid_argument>([&] { call(Cloud(0, 3), {}); }), {fn, "empty"});
    if (name != "remove_ring" && name != "median_elevation_ring") {
      expect_contains(error_of<std::invalid_argument>([&] { call(p, one_ring); }), {fn, "at least 2 distinct rings"});
    }
  }
  EXPECT_EQ(perturb::median_elevation_ring(p, one_ring), 2);
  for (const double bad : {-0.1, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    expect_contains(error_of<std::invalid_argument>([&] { perturb::elevation_jitter(p, r, bad, 1); }),
                    {"pcdist::perturb::elevation_jitter", "fraction must be finite and >= 0"});
    expect_contains(error_of<std::invalid_argument>([&] { perturb::shift_rings(p, r, keep_even, bad); }),
                    {"pcdist::perturb::shift_rings", "fraction must be finite and >= 0"});
  }
  expect_contains(error_of<std::invalid_argument>([&] { perturb::shift_rings(p, r, std::function<bool(int)>{}, 0.5); }),
                  {"pcdist::perturb::shift_rings", "predicate"});
  expect_contains(error_of<std::invalid_argument>([&] { perturb::remove_ring(p, r, 9); }),
                  {"pcdist::perturb::remove_ring", "no point has ring id 9"});
  expect_contains(error_of<std::invalid_argument>([&] { perturb::remove_ring(p, one_ring, 2); }),
                  {"pcdist::perturb::remove_ring", "only ring"});
  expect_contains(error_of<std::invalid_argument>([] { perturb::local_beam_spacing({0.1}); }),
                  {"pcdist::perturb::local_beam_spacing", "at least 2 rings"});
  expect_contains(error_of<std::invalid_argument>([] { perturb::local_beam_spacing({0.1, NAN}); }),
                  {"pcdist::perturb::local_beam_spacing", "finite"});
}

// A real scan, rings from the firing order (47 rings, the last one a single point; s_b 0.31-0.60
// deg): every corruption keeps the count (remove_ring: minus
// that ring) and stays finite, and shift_rings(0.5) moves each odd-ring point by the chord
// 2 rho sin(s_b / 4) ~ 0.5 s_b rho about its beam origin (s_b, h_b from fit_rings and
// local_beam_spacing here). The tolerance is float rounding of coordinates up to ~80 m (ulp
// 7.6e-6 m, at most sqrt(3) ulp on the displacement: 2e-5 m) plus 1e-4 relative for the
// chord-arc difference (s^2 / 96 ~ 1e-6) and the rounding of rho.
TEST(ScanlineCorruptions, KittiScanKeepsCountsAndShiftsByHalfASpacing) {
  const auto path = pcdist::testing::kitti_dir() / "000006.bin";
  PCDIST_REQUIRE_KITTI("000006.bin");
  const Cloud scan = lidar::read_cloud(path);
  const auto rings = lidar::rings_from_firing_order(scan);
  const auto& ring = rings.ring;
  const auto finite_with_count = [&](const perturb::CorruptedScan& c, Eigen::Index rows) {
    EXPECT_EQ(c.points.rows(), rows);
    EXPECT_EQ(static_cast<Eigen::Index>(c.ring.size()), rows);
    EXPECT_TRUE(c.points.allFinite());
  };
  for (const double fraction : {0.25, 0.5, 1.0})
    finite_with_count(perturb::elevation_jitter(scan, ring, fraction, 3), scan.rows());
  finite_with_count(perturb::spread_between_lines(scan, ring, 3), scan.rows());
  const int median = perturb::median_elevation_ring(scan, ring);
  finite_with_count(perturb::remove_ring(scan, ring, median), scan.rows() - rings.points[median]);

  const auto shifted = perturb::shift_rings(scan, ring, lidar::KeepRings::even, 0.5);
  finite_with_count(shifted, scan.rows());
  const auto fits = lidar::fit_rings(scan, rings);
  std::vector<double> elevation;
  for (const auto& f : fits) elevation.push_back(f.elevation_rad);
  const auto spacing = perturb::local_beam_spacing(elevation);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < scan.rows(); ++i) {
    const double move = (shifted.points.row(i) - scan.row(i)).cast<double>().norm();
    if (ring[i] % 2 == 0) {
      EXPECT_EQ(move, 0.0);
      continue;
    }
    const double r = std::hypot(double(scan(i, 0)), double(scan(i, 1)));
    const double rho = std::hypot(r, double(scan(i, 2)) - fits[ring[i]].offset_m);
    const double expected = 0.5 * spacing[ring[i]] * rho;
    EXPECT_NEAR(move, expected, 2e-5 + 1e-4 * expected) << "point " << i << " ring " << ring[i];
    worst = std::max(worst, std::abs(move - expected));
  }
  RecordProperty("worst_move_error_m", fmt::format("{:.2g}", worst));  // measured: 2.5e-7 m
}

}  // namespace
}  // namespace pcdist::testing

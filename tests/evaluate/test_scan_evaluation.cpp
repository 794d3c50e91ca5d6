#include "pcdist/evaluate/scan_evaluation.hpp"

#include <cmath>
#include <numbers>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "pcdist/metrics/emd_exact.hpp"
#include "support/naive.hpp"

namespace pcdist::evaluate {
namespace {

constexpr int kRings = 8, kColumns = 200;

/// A synthetic scan whose beams start at the sensor origin (h = 0): ring b at elevation -2 - 0.4 b deg,
/// azimuths -20 .. +19.8 deg in 0.2 deg steps (wider than a 2048-column bin, so no two points of a ring share a
/// range-image cell), on a wavy wall r(az) = 10 + 2 sin(3 az). Scaling a point about the origin keeps its
/// elevation and azimuth, so its ring and its cell.
struct Synthetic {
  Cloud points{kRings * kColumns, 3};
  std::vector<int> ring;
};

Synthetic synthetic_scan() {
  Synthetic s;
  for (int b = 0; b < kRings; ++b)
    for (int c = 0; c < kColumns; ++c) {
      const double e = (-2.0 - 0.4 * b) * std::numbers::pi / 180.0, a = (-20.0 + 0.2 * c) * std::numbers::pi / 180.0;
      const double r = 10.0 + 2.0 * std::sin(3.0 * a);
      const Eigen::Index i = b * kColumns + c;
      s.points.row(i) << static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)), static_cast<float>(r * std::tan(e));
      s.ring.push_back(b);
    }
  return s;
}

/// Even rings exact, odd rings scaled by `factor` about the origin.
Cloud scaled_dropped_rings(const Synthetic& s, float factor) {
  Cloud p = s.points;
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    if (s.ring[static_cast<std::size_t>(i)] % 2 == 1) p.row(i) *= factor;
  return p;
}

double naive_fraction(const std::vector<double>& sq, double tau, const std::vector<char>& select) {
  double n = 0, k = 0;
  for (std::size_t i = 0; i < sq.size(); ++i)
    if (select[i]) n += 1, k += sq[i] < tau * tau ? 1 : 0;
  return k / n;
}

TEST(ScanEvaluation, EmdAtFullSizeUnlessCapped) {
  // the prediction lacks its last 300 points: emd_points 0 (the default) scores EMD on n = 1300, the smaller
  // side in full; a cap subsamples both sides to it
  const auto s = synthetic_scan();
  const Cloud pred = scaled_dropped_rings(s, 1.01f).topRows(s.points.rows() - 300);
  const auto split = split_by_parity(s.ring, lidar::KeepRings::even);
  EvaluationOptions uncapped;
  uncapped.emd_points = 0;
  const auto full = evaluate_scan(pred, s.points, s.ring, split, uncapped);
  EXPECT_EQ(full.emd_points, pred.rows());
  EXPECT_EQ(evaluate_scan(pred, s.points, s.ring, split).emd, full.emd);
  EXPECT_EQ(EvaluationOptions{}.emd_points, 0);  // full size by default
  EvaluationOptions capped;
  capped.emd_points = 500;
  const auto sub = evaluate_scan(pred, s.points, s.ring, split, capped);
  EXPECT_EQ(sub.emd_points, 500);
  EXPECT_NE(sub.emd, full.emd);
  capped.emd_points = -1;
  EXPECT_THROW((void)evaluate_scan(pred, s.points, s.ring, split, capped), std::invalid_argument);
}

TEST(ScanEvaluation, AgreesWithBruteForceOracles) {
  const auto s = synthetic_scan();
  const Cloud pred = scaled_dropped_rings(s, 1.01f);
  const auto split = split_by_parity(s.ring, lidar::KeepRings::even);
  EvaluationOptions o;
  const auto e = evaluate_scan(pred, s.points, s.ring, split, o);

  const auto p2t = testing::naive_min_squared(pred, s.points), t2p = testing::naive_min_squared(s.points, pred);
  double cd = 0, hd2 = 0;
  for (double d : p2t) cd += d / static_cast<double>(p2t.size()), hd2 = std::max(hd2, d);
  for (double d : t2p) cd += d / static_cast<double>(t2p.size()), hd2 = std::max(hd2, d);
  EXPECT_NEAR(e.cd, cd, 1e-12 * cd);
  EXPECT_NEAR(e.hd, std::sqrt(hd2), 1e-12);
  const std::vector<char> all(p2t.size(), 1);
  std::vector<char> dropped(t2p.size()), kept(t2p.size());
  for (std::size_t j = 0; j < t2p.size(); ++j) dropped[j] = s.ring[j] % 2 == 1, kept[j] = !dropped[j];
  ASSERT_EQ(e.taus.size(), 3u);
  for (std::size_t k = 0; k < e.taus.size(); ++k) {
    const double tau = e.taus[k];
    EXPECT_DOUBLE_EQ(e.fscore[k].precision, naive_fraction(p2t, tau, all)) << tau;
    EXPECT_DOUBLE_EQ(e.fscore[k].recall, naive_fraction(t2p, tau, all)) << tau;
    EXPECT_DOUBLE_EQ(*e.dropped_recall[k], naive_fraction(t2p, tau, dropped)) << tau;
    EXPECT_DOUBLE_EQ(*e.kept_recall[k], 1.0) << tau;
  }
  // range image: every cell is hit in both; kept cells exact, dropped cells off by 1 % of their range
  double sum = 0;
  for (Eigen::Index i = 0; i < s.points.rows(); ++i)
    if (s.ring[static_cast<std::size_t>(i)] % 2 == 1)
      sum += std::abs(static_cast<double>(pred.row(i).norm()) - static_cast<double>(s.points.row(i).norm()));
  EXPECT_EQ(e.range.both, kRings * kColumns);
  EXPECT_EQ(e.range.truth_only, 0);
  EXPECT_EQ(e.range.prediction_only, 0);
  EXPECT_NEAR(e.range.mae_m, sum / (kRings * kColumns), 1e-6);
  EXPECT_NEAR(e.range.dropped_mae_m, sum / (kRings / 2 * kColumns), 1e-6);
  EXPECT_GT(e.range.dropped_mae_m, 0.09);  // 1 % of ~10 m
  EXPECT_DOUBLE_EQ(e.kept_ring_balance, 1.0);
  EXPECT_DOUBLE_EQ(e.dropped_ring_balance, 1.0);
  // voxels, counted with a std::set
  auto cells = [](const Cloud& c) {
    std::set<std::tuple<long long, long long, long long>> v;
    for (Eigen::Index i = 0; i < c.rows(); ++i)
      v.emplace(static_cast<long long>(std::floor(double(c(i, 0)) / 0.1)), static_cast<long long>(std::floor(double(c(i, 1)) / 0.1)),
                static_cast<long long>(std::floor(double(c(i, 2)) / 0.1)));
    return v;
  };
  const auto vp = cells(pred), vt = cells(s.points);
  long long common = 0;
  for (const auto& c : vp) common += vt.count(c);
  EXPECT_EQ(e.voxel.common_voxels, common);
  EXPECT_DOUBLE_EQ(e.voxel.iou, double(common) / double(vp.size() + vt.size() - common));
  // EMD: equal sizes, no subsampling; the auction lies within its gap bound above the exact optimum
  EXPECT_EQ(e.emd_points, s.points.rows());
  const double exact = metrics::emd_exact(pred, s.points).value;
  EXPECT_GE(e.emd, exact - 1e-9);
  EXPECT_LE(e.emd, exact + e.emd_gap_bound + 1e-9);
}

TEST(ScanEvaluation, DuplicatedInputIsSeenAsCopiedNotRecovered) {
  const auto s = synthetic_scan();
  const auto split = split_by_parity(s.ring, lidar::KeepRings::even);
  Cloud dup(s.points.rows(), 3);
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < s.points.rows(); ++i)
    if (s.ring[static_cast<std::size_t>(i)] % 2 == 0) dup.row(k++) = s.points.row(i), dup.row(k++) = s.points.row(i);
  dup.conservativeResize(k, 3);
  const auto e = evaluate_scan(dup, s.points, s.ring, split);
  for (std::size_t t = 0; t < e.taus.size(); ++t) EXPECT_DOUBLE_EQ(*e.kept_recall[t], 1.0);
  // ring spacing ~0.4 deg x 10 m = 7 cm: at 5 cm nothing of a dropped ring is recalled
  EXPECT_DOUBLE_EQ(*e.dropped_recall[0], 0.0);
  EXPECT_DOUBLE_EQ(e.kept_ring_balance, 2.0);
  EXPECT_DOUBLE_EQ(e.dropped_ring_balance, 0.0);
  EXPECT_EQ(e.range.dropped_truth_only, kRings / 2 * kColumns);
  EXPECT_EQ(e.range.dropped_both, 0);
}

TEST(ScanEvaluation, ScoredSubsetsSearchNeighboursInTheWholeCloud) {
  const auto s = synthetic_scan();
  const Cloud pred = scaled_dropped_rings(s, 1.02f);
  const auto split = split_by_parity(s.ring, lidar::KeepRings::even);
  std::vector<char> ps(static_cast<std::size_t>(pred.rows())), ts(static_cast<std::size_t>(s.points.rows()));
  for (std::size_t i = 0; i < ps.size(); ++i) ps[i] = i % 3 == 0, ts[i] = i % 2 == 0;
  const auto e = evaluate_scan(pred, s.points, s.ring, split, {}, {&ps, &ts});
  const auto p2t = testing::naive_min_squared(pred, s.points), t2p = testing::naive_min_squared(s.points, pred);
  double a = 0, na = 0, b = 0, nb = 0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps[i]) a += p2t[i], na += 1;
  for (std::size_t j = 0; j < ts.size(); ++j)
    if (ts[j]) b += t2p[j], nb += 1;
  EXPECT_NEAR(e.cd, a / na + b / nb, 1e-12);
  EXPECT_EQ(e.prediction_points, static_cast<Eigen::Index>(na));
  EXPECT_DOUBLE_EQ(e.fscore[1].recall, naive_fraction(t2p, 0.1, ts));
  // all-true selections are the same as none
  const std::vector<char> all_p(ps.size(), 1), all_t(ts.size(), 1);
  const auto whole = evaluate_scan(pred, s.points, s.ring, split), flagged = evaluate_scan(pred, s.points, s.ring, split, {}, {&all_p, &all_t});
  EXPECT_EQ(to_json(whole).dump(), to_json(flagged).dump());
}

TEST(ScanEvaluation, ScanLineFidelityByHand) {
  // the dropped (odd) rings' points raised by 0.12 deg in elevation, the beams 0.4 deg apart: each scores
  // 0.12 / 0.4 = 0.3 beam spacings (off line: > 0.25), the kept rings' points 0; half the points are on odd rings
  const auto s = synthetic_scan();
  Cloud pred = s.points;
  for (Eigen::Index i = 0; i < pred.rows(); ++i) {
    if (s.ring[static_cast<std::size_t>(i)] % 2 == 0) continue;
    const double x = pred(i, 0), y = pred(i, 1), r = std::hypot(x, y);
    const double e = std::atan2(double(pred(i, 2)), r) + 0.12 * std::numbers::pi / 180.0;
    pred(i, 2) = static_cast<float>(r * std::tan(e));
  }
  const auto split = split_by_parity(s.ring, lidar::KeepRings::even);
  const auto e = evaluate_scan(pred, s.points, s.ring, split);
  ASSERT_TRUE(e.fidelity && e.dropped_fidelity);
  EXPECT_NEAR(e.dropped_fidelity->mean, 0.3, 1e-3);
  EXPECT_DOUBLE_EQ(e.dropped_fidelity->off_line, 1.0);
  EXPECT_NEAR(e.fidelity->mean, 0.15, 1e-3);
  EXPECT_DOUBLE_EQ(e.fidelity->off_line, 0.5);
  const auto exact = evaluate_scan(s.points, s.points, s.ring, split);
  EXPECT_NEAR(exact.fidelity->mean, 0.0, 1e-3);
  const auto j = to_json(e);
  EXPECT_NEAR(j["scanline_fidelity"]["dropped_rings"]["mean"].get<double>(), 0.3, 1e-3);
}

TEST(ScanEvaluation, JsonHasTheContractKeys) {
  const auto s = synthetic_scan();
  const auto j = to_json(evaluate_scan(scaled_dropped_rings(s, 1.01f), s.points, s.ring, split_by_parity(s.ring, lidar::KeepRings::even)));
  for (const char* key : {"cd", "hd", "emd", "swd", "fscore", "dropped_rings", "kept_rings", "range_mae", "voxel", "ring_balance",
                          "scanline_fidelity"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* tau : {"0.05", "0.1", "0.2"}) {
    EXPECT_TRUE(j["fscore"][tau].contains("precision")) << tau;
    EXPECT_TRUE(j["fscore"][tau].contains("f")) << tau;
    EXPECT_TRUE(j["dropped_rings"]["recall"].contains(tau)) << tau;
  }
  for (const char* key : {"iou", "precision", "recall", "f1"}) EXPECT_TRUE(j["voxel"].contains(key)) << key;
  const auto c = conventions({}, "parity", "nothing");
  for (const char* key : {"units", "cd", "tau_m", "voxel", "masked"}) EXPECT_TRUE(c.contains(key)) << key;
}

TEST(ScanEvaluation, BadInputNamesTheFunction) {
  const auto s = synthetic_scan();
  const auto split = split_by_parity(s.ring, lidar::KeepRings::even);
  EvaluationOptions bad;
  bad.taus = {0.1, -1.0};
  try {
    evaluate_scan(s.points, s.points, s.ring, split, bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("evaluate_scan"), std::string::npos);
  }
  Cloud nan = s.points;
  nan(3, 1) = std::nanf("");
  EXPECT_THROW(evaluate_scan(nan, s.points, s.ring, split), std::invalid_argument);
  EXPECT_THROW(evaluate_scan(s.points, s.points, std::vector<int>(3, 0), split), std::invalid_argument);
  EXPECT_THROW(evaluate_scan(Cloud(0, 3), s.points, s.ring, split), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::evaluate

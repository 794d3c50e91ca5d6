// Per-point weights through the specs (MetricSpec::evaluate with MetricOptions::set_weights): the checks,
// the metrics that refuse them, and each weighted metric against an independent oracle: brute force for
// Chamfer, and for Sinkhorn and SWD the identity "integer weights = repeated points" (the same measures),
// which the unweighted solvers compute with no weights at all.
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pcdist/metrics/metric_spec.hpp"
#include "support/clouds.hpp"

namespace pcdist::metrics {
namespace {

using namespace pcdist::testing;

MetricOptions weighted(std::vector<double> x, std::vector<double> y, std::map<std::string, OptionValue> values = {}) {
  MetricOptions o(std::move(values));
  o.set_weights({std::move(x), std::move(y)});
  return o;
}

/// The cloud with point i repeated counts[i] times, and the counts as weights.
Cloud repeated(const Cloud& c, const std::vector<int>& counts) {
  Eigen::Index rows = 0;
  for (int k : counts) rows += k;
  Cloud out(rows, 3);
  Eigen::Index r = 0;
  for (Eigen::Index i = 0; i < c.rows(); ++i)
    for (int k = 0; k < counts[static_cast<std::size_t>(i)]; ++k) out.row(r++) = c.row(i);
  return out;
}

std::vector<int> counts(Eigen::Index n, int seed) {
  std::vector<int> out;
  for (Eigen::Index i = 0; i < n; ++i) out.push_back(1 + static_cast<int>((i * 7 + seed) % 3));
  return out;
}

std::vector<double> as_weights(const std::vector<int>& c) { return {c.begin(), c.end()}; }

std::string message_of(const MetricSpec& spec, const Cloud& x, const Cloud& y, const MetricOptions& o) {
  try {
    (void)spec.evaluate(x, y, o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(PointWeights, BadWeightsAreRefusedNamingTheMetricAndTheReason) {
  const Cloud x = uniform_cloud(5, 1), y = uniform_cloud(4, 2);
  const MetricSpec& cd = find_metric("cd");
  EXPECT_EQ(message_of(cd, x, y, weighted({1, 1, 1}, {})),
            "pcdist::metrics::cd: x_weights has 3 entries, one per point needed (5 points)");
  EXPECT_EQ(message_of(cd, x, y, weighted({}, {1, -1, 1, 1})),
            "pcdist::metrics::cd: y_weights must be finite and >= 0, got -1 at index 1");
  EXPECT_EQ(message_of(cd, x, y, weighted({1, 1, NAN, 1, 1}, {})),
            "pcdist::metrics::cd: x_weights must be finite and >= 0, got nan at index 2");
  EXPECT_EQ(message_of(cd, x, y, weighted({0, 0, 0, 0, 0}, {})),
            "pcdist::metrics::cd: x_weights must have a positive finite sum, got 0");
}

TEST(PointWeights, MetricsWithoutAWeightedDefinitionRefuseThem) {
  const Cloud x = uniform_cloud(6, 1), y = uniform_cloud(6, 2);
  EXPECT_EQ(message_of(find_metric("hd"), x, y, weighted({1, 1, 1, 1, 1, 2}, {})),
            "pcdist::metrics::hd: per-point weights are not defined for the Hausdorff distance");
  EXPECT_NE(message_of(find_metric("sgw"), x, y, weighted({}, {1, 1, 1, 1, 1, 1})).find("not defined"), std::string::npos);
  for (const char* name : {"emd", "emd_exact"}) {
    const std::string m = message_of(find_metric(name), x, y, weighted({1, 1, 1, 1, 1, 2}, {}));
    EXPECT_NE(m.find(std::string("pcdist::metrics::") + name + ": "), std::string::npos) << m;
    EXPECT_NE(m.find("must all be equal"), std::string::npos) << m;
  }
}

TEST(PointWeights, EqualWeightsGiveTheAssignmentEmdItself) {
  const Cloud x = uniform_cloud(40, 3), y = uniform_cloud(40, 4);
  for (const char* name : {"emd", "emd_exact"}) {
    const MetricSpec& spec = find_metric(name);
    const double plain = spec.evaluate(x, y).value;
    EXPECT_EQ(spec.evaluate(x, y, weighted(std::vector<double>(40, 0.3), std::vector<double>(40, 7.0))).value, plain);
  }
}

TEST(PointWeights, WeightedChamferIsTheWeightedMeanOfNearestDistances) {
  const Cloud x = uniform_cloud(30, 5), y = uniform_cloud(23, 6);
  std::vector<double> a(30), b(23);
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = 0.1 + static_cast<double>(i % 5);
  for (std::size_t j = 0; j < b.size(); ++j) b[j] = j % 4 == 0 ? 0.0 : 1.0 + static_cast<double>(j);
  auto brute = [&](bool squared) {
    auto directed = [&](const Cloud& p, const Cloud& q, const std::vector<double>& w) {
      double sum = 0.0, total = 0.0;
      for (Eigen::Index i = 0; i < p.rows(); ++i) {
        double best = INFINITY;
        for (Eigen::Index j = 0; j < q.rows(); ++j)
          best = std::min(best, (p.row(i).cast<double>() - q.row(j).cast<double>()).squaredNorm());
        sum += w[static_cast<std::size_t>(i)] * (squared ? best : std::sqrt(best));
        total += w[static_cast<std::size_t>(i)];
      }
      return sum / total;
    };
    return directed(x, y, a) + directed(y, x, b);
  };
  for (bool squared : {true, false}) {
    const double v = find_metric("cd").evaluate(x, y, weighted(a, b, {{"squared", squared}})).value;
    EXPECT_NEAR(v, brute(squared), 1e-12 * brute(squared)) << squared;
  }
}

TEST(PointWeights, WeightedChamferGradientMatchesFiniteDifferences) {
  const Cloud x = uniform_cloud(12, 7), y = uniform_cloud(9, 8);
  std::vector<double> a(12), b(9);
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = 1.0 + static_cast<double>(i % 3);
  for (std::size_t j = 0; j < b.size(); ++j) b[j] = 2.0 + static_cast<double>(j % 2);
  const MetricSpec& cd = find_metric("cd");
  const MetricOutput out = cd.evaluate(x, y, weighted(a, b), {.gradient_x = true, .gradient_y = true});
  const Eigen::MatrixXd fx = finite_difference_gradient([&](const Cloud& p) { return cd.evaluate(p, y, weighted(a, b)).value; }, x, 1e-3f);
  const Eigen::MatrixXd fy = finite_difference_gradient([&](const Cloud& q) { return cd.evaluate(x, q, weighted(a, b)).value; }, y, 1e-3f);
  EXPECT_LT((out.gradient_x.cast<double>() - fx).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT((out.gradient_y.cast<double>() - fy).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(PointWeights, IntegerWeightsEqualRepeatedPointsForSwd) {
  const Cloud x = uniform_cloud(17, 9), y = uniform_cloud(11, 10);
  const auto cx = counts(17, 1), cy = counts(11, 2);
  const MetricSpec& swd = find_metric("swd");
  for (std::int64_t p : {1, 2}) {
    const std::map<std::string, OptionValue> o{{"p", p}, {"projections", std::int64_t{50}}};
    const double plain = swd.evaluate(repeated(x, cx), repeated(y, cy), MetricOptions(o)).value;
    const double w = swd.evaluate(x, y, weighted(as_weights(cx), as_weights(cy), o)).value;
    EXPECT_NEAR(w, plain, 1e-12) << p;
  }
  // uniform weights given explicitly: the unweighted value
  EXPECT_NEAR(swd.evaluate(x, y, weighted(std::vector<double>(17, 2.0), {})).value, swd.evaluate(x, y).value, 1e-14);
}

TEST(PointWeights, WeightedSwdGradientIsThatOfRepeatedPointsSummed) {
  const Cloud x = uniform_cloud(9, 11), y = uniform_cloud(13, 12);
  const auto cx = counts(9, 3);
  const MetricSpec& swd = find_metric("swd");
  const std::map<std::string, OptionValue> o{{"p", std::int64_t{2}}};
  const MetricOutput w = swd.evaluate(x, y, weighted(as_weights(cx), {}, o), {.gradient_x = true});
  const MetricOutput r = swd.evaluate(repeated(x, cx), y, MetricOptions(o), {.gradient_x = true});
  Eigen::Index row = 0;
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
    for (int k = 0; k < cx[static_cast<std::size_t>(i)]; ++k) sum += r.gradient_x.row(row++).cast<double>();
    EXPECT_LT((w.gradient_x.row(i).cast<double>() - sum).norm(), 1e-5) << i;
  }
}

TEST(PointWeights, IntegerWeightsEqualRepeatedPointsForSinkhorn) {
  const Cloud x = uniform_cloud(25, 13), y = uniform_cloud(19, 14);
  const auto cx = counts(25, 4), cy = counts(19, 5);
  const MetricSpec& sinkhorn = find_metric("sinkhorn");
  for (bool debiased : {false, true}) {
    std::map<std::string, OptionValue> o{{"epsilon", 0.05}, {"tolerance", 1e-9}, {"debiased", debiased},
                                         {"regularized", true}, {"solver", std::string("dense")}};
    const double plain = sinkhorn.evaluate(repeated(x, cx), repeated(y, cy), MetricOptions(o)).value;
    for (const std::string solver : {"dense", "multiscale"}) {
      o["solver"] = solver;
      const double w = sinkhorn.evaluate(x, y, weighted(as_weights(cx), as_weights(cy), o)).value;
      EXPECT_NEAR(w, plain, 1e-7 * std::abs(plain) + 1e-9) << debiased << " " << solver;
    }
  }
}

TEST(PointWeights, ZeroWeightPointsOfSinkhornCarryNoMassAndNoGradient) {
  const Cloud x = uniform_cloud(20, 15), y = uniform_cloud(15, 16);
  std::vector<double> a(20, 1.0);
  a[3] = a[11] = 0.0;
  std::vector<Eigen::Index> kept;
  for (Eigen::Index i = 0; i < 20; ++i)
    if (a[static_cast<std::size_t>(i)] > 0.0) kept.push_back(i);
  Cloud xk(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t k = 0; k < kept.size(); ++k) xk.row(static_cast<Eigen::Index>(k)) = x.row(kept[k]);
  const MetricSpec& sinkhorn = find_metric("sinkhorn");
  const std::map<std::string, OptionValue> o{{"epsilon", 0.05}, {"tolerance", 1e-9}, {"regularized", true}};
  const MetricOutput w = sinkhorn.evaluate(x, y, weighted(a, {}, o), {.gradient_x = true});
  const MetricOutput k = sinkhorn.evaluate(xk, y, MetricOptions(o), {.gradient_x = true});
  EXPECT_NEAR(w.value, k.value, 1e-9);
  EXPECT_EQ(w.gradient_x.row(3).norm(), 0.0f);
  EXPECT_EQ(w.gradient_x.row(11).norm(), 0.0f);
  EXPECT_LT((w.gradient_x.row(4) - k.gradient_x.row(3)).norm(), 1e-5f);
}

}  // namespace
}  // namespace pcdist::metrics

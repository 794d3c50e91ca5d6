// dropout: the removed fraction, the refill rule (copies of survivors with tiny jitter), size kept.

#include <gtest/gtest.h>

#include <set>

#include "pcdist/perturb/dropout.hpp"
#include "support/clouds.hpp"

namespace pcdist::testing {
namespace {

TEST(Dropout, RemovesTheRequestedFractionAndRefillsFromSurvivors) {
  const Cloud x = uniform_cloud(2000, 1, 10.0f);
  perturb::ResampleReport report;
  const Cloud y = perturb::dropout(x, {.rate = 0.3, .seed = 4}, &report);
  ASSERT_EQ(y.rows(), x.rows());
  EXPECT_EQ(report.removed_count, 600);
  EXPECT_EQ(std::count(report.removed.begin(), report.removed.end(), 1), 600);
  const double diagonal = (x.colwise().maxCoeff() - x.colwise().minCoeff()).cast<double>().norm();
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    const int s = report.source[i];
    if (!report.removed[i]) {
      EXPECT_EQ(s, i);
      EXPECT_EQ(y.row(i), x.row(i));
    } else {
      EXPECT_FALSE(report.removed[s]) << "refills copy survivors only";
      EXPECT_LE((y.row(i) - x.row(s)).cast<double>().norm(), 6e-4 * diagonal);  // ~1e-4 diag jitter
    }
  }
  // no output point lies near a removed point (other than by chance of the uniform cloud): every
  // output point is within jitter of a survivor
  std::set<int> sources(report.source.begin(), report.source.end());
  for (const int s : sources) EXPECT_FALSE(report.removed[s]);
}

TEST(Dropout, RateZeroIsIdentityAndBadRatesThrow) {
  const Cloud x = uniform_cloud(100, 2);
  EXPECT_EQ(perturb::dropout(x, {.rate = 0.0}), x);
  EXPECT_THROW(perturb::dropout(x, {.rate = 1.0}), std::invalid_argument);
  EXPECT_THROW(perturb::dropout(x, {.rate = -0.1}), std::invalid_argument);
  EXPECT_EQ(perturb::dropout(x, {.rate = 0.5, .seed = 1}), perturb::dropout(x, {.rate = 0.5, .seed = 1}));
}

}  // namespace
}  // namespace pcdist::testing

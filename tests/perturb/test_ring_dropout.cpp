// ring dropout: every k-th ring removed (the paper's 2x decimation), random fraction mode, refill.

#include <gtest/gtest.h>

#include <set>

#include "pcdist/perturb/ring_dropout.hpp"
#include "support/clouds.hpp"

namespace pcdist::testing {
namespace {

std::vector<int> ring_ids(Eigen::Index n, int rings) {
  std::vector<int> r(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) r[i] = static_cast<int>(i % rings);  // scanline_cloud's layout
  return r;
}

TEST(RingDropout, EverySecondRingLeavesOnlyTheOtherRings) {
  const Cloud x = scanline_cloud(1600, 1, 16);
  const auto rings = ring_ids(x.rows(), 16);
  perturb::ResampleReport report;
  const Cloud y = perturb::ring_dropout(x, rings, {.every = 2, .phase = 0, .seed = 3}, &report);
  ASSERT_EQ(y.rows(), x.rows());
  EXPECT_EQ(report.removed_count, 800);
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    EXPECT_EQ(report.removed[i] != 0, rings[i] % 2 == 0);
    EXPECT_EQ(rings[report.source[i]] % 2, 1) << "every output point comes from a kept ring";
  }
}

TEST(RingDropout, RandomFractionRemovesThatShareOfRings) {
  const Cloud x = scanline_cloud(1600, 2, 16);
  const auto rings = ring_ids(x.rows(), 16);
  perturb::ResampleReport report;
  perturb::ring_dropout(x, rings, {.fraction = 0.25, .seed = 5}, &report);
  std::set<int> dropped;
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    if (report.removed[i]) dropped.insert(rings[i]);
  EXPECT_EQ(dropped.size(), 4u);
  EXPECT_EQ(report.removed_count, 400);
}

TEST(RingDropout, BadInputsThrow) {
  const Cloud x = scanline_cloud(32, 3, 2);
  const auto rings = ring_ids(x.rows(), 2);
  EXPECT_THROW(perturb::ring_dropout(x, {1, 2}, {.every = 2}), std::invalid_argument);            // size
  EXPECT_THROW(perturb::ring_dropout(x, rings, {.every = 1}), std::invalid_argument);             // every
  EXPECT_THROW(perturb::ring_dropout(x, rings, {.every = 2, .phase = 2}), std::invalid_argument); // phase
  EXPECT_THROW(perturb::ring_dropout(x, std::vector<int>(32, 0), {.every = 2}), std::invalid_argument);  // all gone
  EXPECT_THROW(perturb::ring_dropout(x, rings, {.fraction = 1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::testing

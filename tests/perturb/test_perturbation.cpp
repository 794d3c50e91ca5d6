// The sweep registry and the random numbers: level 0 is identity, names, ranges, determinism.

#include <gtest/gtest.h>

#include <omp.h>

#include "pcdist/perturb/perturbation.hpp"
#include "pcdist/perturb/random.hpp"
#include "support/clouds.hpp"

namespace pcdist::testing {
namespace {

std::vector<int> rings_of(Eigen::Index n) {
  std::vector<int> r(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) r[i] = static_cast<int>(i % 16);
  return r;
}

TEST(PerturbationRegistry, LevelZeroIsIdentityForEveryPerturbation) {
  const Cloud x = scanline_cloud(256, 1);
  for (const auto& info : perturb::perturbations()) {
    const Cloud y = perturb::apply_perturbation(info.name, x, 0.0, 3, rings_of(x.rows()));
    EXPECT_LE((y - x).cwiseAbs().maxCoeff(), 1e-6f) << info.name;
  }
}

TEST(PerturbationRegistry, DefaultMaxIsValidAndHalfOfItChangesTheCloud) {
  // (rotation at its default max, 360 deg, is the identity: see test_rotation.cpp)
  const Cloud x = scanline_cloud(256, 2);
  for (const auto& info : perturb::perturbations()) {
    const Cloud y = perturb::apply_perturbation(info.name, x, 0.5 * info.default_max, 3, rings_of(x.rows()));
    EXPECT_EQ(y.rows(), x.rows()) << info.name;
    EXPECT_GT((y - x).cwiseAbs().maxCoeff(), 1e-3f) << info.name;
  }
}

TEST(PerturbationRegistry, UnknownNamesAndBadLevelsThrow) {
  const Cloud x = scanline_cloud(64, 3);
  try {
    perturb::apply_perturbation("shear", x, 0.1, 0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown perturbation 'shear'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("jitter"), std::string::npos) << e.what();
  }
  EXPECT_THROW(perturb::apply_perturbation("jitter", x, -0.1, 0), std::invalid_argument);
  EXPECT_THROW(perturb::apply_perturbation("dropout", x, 1.0, 0), std::invalid_argument);
  EXPECT_THROW(perturb::apply_perturbation("ring_dropout", x, 0.5, 0), std::invalid_argument);  // no rings
}

TEST(PerturbationRegistry, SameResultOnEveryThreadCount) {
  const Cloud x = scanline_cloud(512, 4);
  for (const auto& info : perturb::perturbations()) {
    const Cloud serial = perturb::apply_perturbation(info.name, x, info.default_max / 2, 11, rings_of(x.rows()));
    std::vector<Cloud> parallel(4);
#pragma omp parallel for num_threads(4)
    for (int t = 0; t < 4; ++t)
      parallel[t] = perturb::apply_perturbation(info.name, x, info.default_max / 2, 11, rings_of(x.rows()));
    for (const auto& p : parallel) EXPECT_EQ(p, serial) << info.name;
  }
}

TEST(Random, FixedStreamsAndSaneDistributions) {
  perturb::Rng a(42), b(42);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a.next(), b.next());
  EXPECT_NE(perturb::mix_seed(1, 0), perturb::mix_seed(1, 1));
  EXPECT_NE(perturb::mix_seed(1, 0), perturb::mix_seed(2, 0));
  perturb::Rng r(7);
  double sum = 0.0, sum2 = 0.0;
  std::vector<int> counts(5, 0);
  for (int i = 0; i < 100000; ++i) {
    const double z = r.normal();
    sum += z;
    sum2 += z * z;
    ++counts[r.below(5)];
    const double u = r.uniform();
    ASSERT_TRUE(u >= 0.0 && u < 1.0);
  }
  EXPECT_NEAR(sum / 1e5, 0.0, 0.015);
  EXPECT_NEAR(sum2 / 1e5, 1.0, 0.015);
  for (const int c : counts) EXPECT_NEAR(c, 20000, 600);
}

}  // namespace
}  // namespace pcdist::testing

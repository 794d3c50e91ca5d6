// Farthest point sampling against a brute-force re-computation of every step.
#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <set>

#include "pcdist/upsampler/fps.hpp"

namespace pcdist::upsampler {
namespace {

Cloud random_cloud(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Cloud c(n, 3);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) c(i, d) = u(rng);
  return c;
}

// Every step from scratch: the point whose distance to the chosen set is largest (lowest index on ties).
std::vector<std::int64_t> brute_fps(const Cloud& p, std::int64_t m, std::int64_t start) {
  std::vector<std::int64_t> chosen{start};
  while (static_cast<std::int64_t>(chosen.size()) < m) {
    std::int64_t arg = -1;
    float far = -1;
    for (Eigen::Index i = 0; i < p.rows(); ++i) {
      float d = std::numeric_limits<float>::infinity();
      for (auto c : chosen) d = std::min(d, (p.row(i) - p.row(c)).squaredNorm());
      if (d > far) far = d, arg = i;
    }
    chosen.push_back(arg);
  }
  return chosen;
}

TEST(FarthestPointSampling, MatchesBruteForce) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Cloud p = random_cloud(200, seed);
    EXPECT_EQ(farthest_point_sampling(p, 50, 7), brute_fps(p, 50, 7)) << "seed " << seed;
  }
}

TEST(FarthestPointSampling, DistinctAndComplete) {
  const Cloud p = random_cloud(64, 9);
  const auto all = farthest_point_sampling(p, 64);
  EXPECT_EQ(std::set<std::int64_t>(all.begin(), all.end()).size(), 64u);
  EXPECT_EQ(all.front(), 0);
}

TEST(FarthestPointSampling, PicksExtremesOfALine) {
  Cloud p(5, 3);
  p << 0, 0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0, 4, 0, 0;
  EXPECT_EQ(farthest_point_sampling(p, 3, 2), (std::vector<std::int64_t>{2, 0, 4}));
}

TEST(FarthestPointSampling, BadCountThrows) {
  const Cloud p = random_cloud(10, 1);
  EXPECT_THROW(farthest_point_sampling(p, 0), std::invalid_argument);
  EXPECT_THROW(farthest_point_sampling(p, 11), std::invalid_argument);
  EXPECT_THROW(farthest_point_sampling(p, 3, 10), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::upsampler

// 3-NN inverse-distance interpolation against brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include <torch/torch.h>

#include "pcdist/upsampler/interpolation.hpp"

namespace pcdist::upsampler {
namespace {

TEST(Interpolation, ThreeNearestMatchesSortedDistances) {
  torch::manual_seed(3);
  const auto q = torch::rand({40, 3}), r = torch::rand({17, 3});
  const auto t = three_nearest(q.data_ptr<float>(), 40, r.data_ptr<float>(), 17);
  for (int i = 0; i < 40; ++i) {
    std::vector<std::pair<double, int>> d;
    for (int j = 0; j < 17; ++j) d.emplace_back((q[i] - r[j]).norm().item<double>(), j);
    std::sort(d.begin(), d.end());
    double wsum = 0;
    for (int s = 0; s < 3; ++s) wsum += 1.0 / (d[s].first + 1e-8);
    for (int s = 0; s < 3; ++s) {
      EXPECT_EQ(t.index[3 * i + s], d[s].second);
      EXPECT_NEAR(t.weight[3 * i + s], (1.0 / (d[s].first + 1e-8)) / wsum, 1e-5);
    }
  }
}

TEST(Interpolation, FeaturesMatchLoop) {
  torch::manual_seed(4);
  const auto f = torch::randn({2, 5, 9}), q = torch::rand({2, 20, 3}), r = torch::rand({2, 9, 3});
  const auto out = interpolate_features(f, q, r);
  ASSERT_EQ(out.sizes(), (std::vector<std::int64_t>{2, 5, 20}));
  for (int b = 0; b < 2; ++b) {
    auto qb = q[b].contiguous(), rb = r[b].contiguous();
    const auto t = three_nearest(qb.data_ptr<float>(), 20, rb.data_ptr<float>(), 9);
    for (int i = 0; i < 20; ++i) {
      auto expect = torch::zeros({5});
      for (int s = 0; s < 3; ++s) expect += t.weight[3 * i + s] * f[b].select(1, t.index[3 * i + s]);
      EXPECT_TRUE(torch::allclose(out[b].select(1, i), expect, 1e-5, 1e-6));
    }
  }
}

TEST(Interpolation, KnownPointsAreReproduced) {
  const auto f = torch::randn({1, 4, 6}), r = torch::rand({1, 6, 3});
  EXPECT_TRUE(torch::allclose(interpolate_features(f, r, r), f, 1e-4, 1e-5));
}

TEST(Interpolation, FewerThanThreeReferences) {
  const auto f = torch::randn({1, 2, 1}), r = torch::rand({1, 1, 3}), q = torch::rand({1, 5, 3});
  EXPECT_TRUE(torch::allclose(interpolate_features(f, q, r), f.expand({1, 2, 5})));
}

}  // namespace
}  // namespace pcdist::upsampler

// EdgeConv's factored forward against the naive edge-feature loop; kNN against brute force.
#include <gtest/gtest.h>

#include <algorithm>

#include <torch/torch.h>

#include "pcdist/upsampler/edge_conv.hpp"

namespace pcdist::upsampler {
namespace {

TEST(EdgeConv, MatchesNaiveLoop) {
  torch::manual_seed(1);
  EdgeConv layer(6, 10, 5);
  const auto x = torch::randn({2, 6, 30});
  const auto fast = layer->forward(x), naive = layer->forward_naive(x);
  ASSERT_EQ(fast.sizes(), (std::vector<std::int64_t>{2, 10, 30}));
  EXPECT_TRUE(torch::allclose(fast, naive, 1e-4, 1e-5)) << (fast - naive).abs().max().item<float>();
}

TEST(EdgeConv, GradientsMatchNaiveLoop) {
  torch::manual_seed(2);
  EdgeConv layer(3, 4, 3);
  const auto x = torch::randn({1, 3, 12}, torch::requires_grad());
  layer->forward(x).pow(2).sum().backward();
  const auto g_fast = layer->theta.grad().clone(), gx_fast = x.grad().clone();
  layer->theta.grad().zero_();
  x.grad().zero_();
  layer->forward_naive(x).pow(2).sum().backward();
  EXPECT_TRUE(torch::allclose(g_fast, layer->theta.grad(), 1e-4, 1e-5));
  EXPECT_TRUE(torch::allclose(gx_fast, x.grad(), 1e-4, 1e-5));
}

TEST(EdgeConv, KnnMatchesBruteForce) {
  torch::manual_seed(5);
  const auto x = torch::randn({1, 4, 25});
  const auto idx = knn_feature_space(x, 6);
  ASSERT_EQ(idx.sizes(), (std::vector<std::int64_t>{1, 25, 6}));
  for (int i = 0; i < 25; ++i) {
    std::vector<std::pair<float, int>> d;
    for (int j = 0; j < 25; ++j) d.emplace_back((x[0].select(1, i) - x[0].select(1, j)).pow(2).sum().item<float>(), j);
    std::sort(d.begin(), d.end());
    EXPECT_EQ(idx[0][i][0].item<int>(), i);
    std::vector<int> got, want;
    for (int t = 0; t < 6; ++t) got.push_back(idx[0][i][t].item<int>()), want.push_back(d[t].second);
    std::sort(got.begin(), got.end());
    std::sort(want.begin(), want.end());
    EXPECT_EQ(got, want);
  }
}

TEST(EdgeConv, KIsCappedAtN) {
  EdgeConv layer(2, 3, 16);
  EXPECT_EQ(layer->forward(torch::randn({1, 2, 5})).sizes(), (std::vector<std::int64_t>{1, 3, 5}));
}

}  // namespace
}  // namespace pcdist::upsampler

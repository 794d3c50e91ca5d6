// Shapes of every layer of the upsampler, for the smoke, quick and paper configurations.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include "pcdist/upsampler/network.hpp"

namespace pcdist::upsampler {
namespace {

using Shape = std::vector<std::int64_t>;

void expect_shapes(const UpsamplerConfig& c, std::int64_t b, std::int64_t n) {
  torch::manual_seed(0);
  UpsamplerNet net(c);
  ShapeTrace t;
  torch::NoGradGuard no_grad;
  const auto out = net->forward(torch::rand({b, n, 3}), &t);
  const auto C = c.channels, M = n / c.ratio;
  EXPECT_EQ(t["f0"], (Shape{b, C, n}));
  EXPECT_EQ(t["f1"], (Shape{b, C, n}));
  EXPECT_EQ(t["xyz_m"], (Shape{b, M, 3}));
  EXPECT_EQ(t["f1_sampled"], (Shape{b, C, M}));
  EXPECT_EQ(t["f2"], (Shape{b, C, M}));
  EXPECT_EQ(t["global"], (Shape{b, c.global_channels}));
  EXPECT_EQ(t["fp2"], (Shape{b, C, M}));
  EXPECT_EQ(t["interpolated"], (Shape{b, C, n}));
  EXPECT_EQ(t["fp1"], (Shape{b, C, n}));
  EXPECT_EQ(t["exp"], (Shape{b, 2 * C, n}));
  EXPECT_EQ(t["exp_reshaped"], (Shape{b, C, 2 * n}));
  EXPECT_EQ(t["rec1"], (Shape{b, c.rec_hidden, 2 * n}));
  EXPECT_EQ(t["rec2"], (Shape{b, c.rec_hidden, 2 * n}));
  EXPECT_EQ(t["output"], (Shape{b, 2 * n, 3}));
  EXPECT_EQ(out.sizes(), (Shape{b, 2 * n, 3}));
  EXPECT_TRUE(torch::isfinite(out).all().item<bool>());
}

TEST(Network, ShapesSmoke) { expect_shapes(config_by_name("smoke"), 3, 64); }
TEST(Network, ShapesQuick) { expect_shapes(config_by_name("quick"), 2, 256); }
TEST(Network, ShapesPaperSmallBatch) { expect_shapes(config_by_name("paper"), 1, 512); }

TEST(Network, ResidualStartsNearDuplicatedInput) {
  torch::manual_seed(0);
  UpsamplerNet net(config_by_name("smoke"));
  const auto x = torch::rand({1, 64, 3});
  torch::NoGradGuard no_grad;
  const auto out = net->forward(x);
  // output row j comes from input row j / 2
  EXPECT_LT((out - x.repeat_interleave(2, 1)).abs().max().item<float>(), 0.5f);
}

// base interp: the input carries each point's interp partner; the untrained network is exactly the baseline
// (kept rows the input, new rows the partner), and after a gradient step the kept rows still are the input.
TEST(Network, InterpBaseStartsAtTheBaselineAndKeepsKeptPoints) {
  auto c = config_by_name("smoke");
  c.base = "interp";
  torch::manual_seed(0);
  UpsamplerNet net(c);
  const auto xyz = torch::rand({2, 64, 3}), partner = torch::rand({2, 64, 3});
  const auto input = torch::cat({xyz, partner}, 2);
  {
    torch::NoGradGuard no_grad;
    const auto out = net->forward(input);
    ASSERT_EQ(out.sizes(), (Shape{2, 128, 3}));
    for (std::int64_t i = 0; i < 64; ++i) {
      EXPECT_TRUE(torch::equal(out.select(1, 2 * i), xyz.select(1, i)));
      EXPECT_TRUE(torch::equal(out.select(1, 2 * i + 1), partner.select(1, i)));
    }
  }
  torch::optim::SGD sgd(net->parameters(), 0.1);
  net->forward(input).pow(2).sum().backward();
  sgd.step();
  torch::NoGradGuard no_grad;
  const auto out = net->forward(input);
  EXPECT_TRUE(torch::equal(out.view({2, 64, 2, 3}).select(2, 0), xyz));
  EXPECT_GT((out.view({2, 64, 2, 3}).select(2, 1) - partner).abs().max().item<float>(), 0.0f);  // new rows did move
  EXPECT_THROW(net->forward(xyz), std::invalid_argument);  // 3 channels for a 6-channel network
}

TEST(Network, RejectsBadInput) {
  UpsamplerNet net(config_by_name("smoke"));
  EXPECT_THROW(net->forward(torch::rand({1, 10, 2})), std::invalid_argument);
  EXPECT_THROW(net->forward(torch::rand({1, 0, 3})), std::invalid_argument);
}

TEST(Network, ParameterCount) {
  UpsamplerNet net(config_by_name("quick"));
  EXPECT_GT(parameter_count(*net), 1000);
  EXPECT_NEAR(parameter_megabytes(*net), static_cast<double>(parameter_count(*net)) * 4e-6, 1e-9);
}

}  // namespace
}  // namespace pcdist::upsampler

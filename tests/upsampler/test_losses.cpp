// The losses as autograd Functions: gradients against finite differences (all five) and, for CD and SWD,
// values and gradients against the same loss written with plain torch ops.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include "pcdist/metrics/directions.hpp"
#include "pcdist/upsampler/losses.hpp"

namespace pcdist::upsampler {
namespace {

LossOptions options(const std::string& metric) {
  LossOptions o;
  o.metric = metric;
  if (metric == "swd" || metric == "sgw") o.options = {{"projections", std::int64_t{50}}, {"seed", std::int64_t{7}}};
  if (metric == "emd") o.options = {{"relative_gap", 1e-7}};
  if (metric == "sinkhorn") o.options = {{"regularized", true}};
  return o;
}

// central differences of the Function's forward value, double precision on the host side
void expect_fd(const std::string& kind, double h, double tol) {
  torch::manual_seed(11);
  const auto x0 = torch::rand({2, 10, 3}, torch::kFloat);
  const auto y = torch::rand({2, 10, 3}, torch::kFloat);
  auto x = x0.clone().requires_grad_(true);
  const auto o = options(kind);
  point_cloud_loss(x, y, o).backward();
  const auto g = x.grad();
  for (int b = 0; b < 2; ++b)
    for (int i = 0; i < 10; i += 3)
      for (int d = 0; d < 3; ++d) {
        auto xp = x0.clone(), xm = x0.clone();
        xp[b][i][d] += h;
        xm[b][i][d] -= h;
        const double fd = (point_cloud_loss(xp, y, o).item<double>() - point_cloud_loss(xm, y, o).item<double>()) / (2 * h);
        EXPECT_NEAR(g[b][i][d].item<double>(), fd, tol) << kind << " b " << b << " i " << i << " d " << d;
      }
}

TEST(Losses, ChamferGradientMatchesFiniteDifferences) { expect_fd("cd", 1e-3, 2e-3); }
TEST(Losses, EmdGradientMatchesFiniteDifferences) { expect_fd("emd", 1e-3, 5e-3); }
TEST(Losses, SwdGradientMatchesFiniteDifferences) { expect_fd("swd", 1e-3, 2e-3); }
TEST(Losses, SinkhornGradientMatchesFiniteDifferences) { expect_fd("sinkhorn", 1e-3, 5e-3); }
TEST(Losses, SgwGradientMatchesFiniteDifferences) { expect_fd("sgw", 1e-3, 2e-3); }

torch::Tensor chamfer_torch(const torch::Tensor& x, const torch::Tensor& y) {
  const auto d = torch::cdist(x, y).pow(2);  // B x M x K
  return (std::get<0>(d.min(2)).mean(1) + std::get<0>(d.min(1)).mean(1)).mean();
}

torch::Tensor swd_torch(const torch::Tensor& x, const torch::Tensor& y, int L, std::uint64_t seed) {
  const Directions dirs = metrics::random_directions(L, seed);
  const auto dir = torch::from_blob(const_cast<double*>(dirs.data()), {L, 3}, torch::kDouble).to(torch::kFloat);
  const auto px = std::get<0>(torch::matmul(x, dir.t()).sort(1));  // B x n x L
  const auto py = std::get<0>(torch::matmul(y, dir.t()).sort(1));
  return (px - py).abs().mean({1, 2}).mean();
}

void expect_same_as_torch(const std::string& kind) {
  torch::manual_seed(5);
  const auto y = torch::rand({3, 64, 3});
  auto xa = torch::rand({3, 64, 3}).requires_grad_(true);
  auto xb = xa.detach().clone().requires_grad_(true);
  const auto o = options(kind);
  const auto ours = point_cloud_loss(xa, y, o);
  const auto ref = kind == "cd" ? chamfer_torch(xb, y) : swd_torch(xb, y, 50, 7);
  EXPECT_NEAR(ours.item<double>(), ref.item<double>(), 1e-5 * std::max(1.0, ref.item<double>()));
  ours.backward();
  ref.backward();
  EXPECT_TRUE(torch::allclose(xa.grad(), xb.grad(), 1e-4, 1e-6)) << (xa.grad() - xb.grad()).abs().max().item<float>();
}

TEST(Losses, ChamferMatchesPlainTorch) { expect_same_as_torch("cd"); }
TEST(Losses, SwdMatchesPlainTorch) { expect_same_as_torch("swd"); }

TEST(Losses, BatchIsTheMeanOfPatches) {
  torch::manual_seed(2);
  const auto x = torch::rand({2, 16, 3}), y = torch::rand({2, 16, 3});
  const auto o = options("emd");
  const double both = point_cloud_loss(x, y, o).item<double>();
  const double a = point_cloud_loss(x.narrow(0, 0, 1), y.narrow(0, 0, 1), o).item<double>();
  const double b = point_cloud_loss(x.narrow(0, 1, 1), y.narrow(0, 1, 1), o).item<double>();
  EXPECT_NEAR(both, (a + b) / 2, 1e-6);
}

TEST(Losses, EqualCloudsGiveZero) {
  const auto x = torch::rand({1, 20, 3});
  for (auto k : {"cd", "emd", "swd", "sgw"})
    EXPECT_NEAR(point_cloud_loss(x, x, options(k)).item<double>(), 0.0, 1e-6) << k;
}

TEST(Losses, BadShapesThrow) {
  EXPECT_THROW(point_cloud_loss(torch::rand({2, 5, 3}), torch::rand({1, 5, 3}), options("cd")), std::invalid_argument);
  EXPECT_THROW(point_cloud_loss(torch::rand({2, 5, 2}), torch::rand({2, 5, 3}), options("cd")), std::invalid_argument);
  EXPECT_THROW(point_cloud_loss(torch::rand({1, 5, 3}), torch::rand({1, 6, 3}), options("emd")), std::exception);
}

TEST(Losses, EveryMetricIsALoss) {
  // every spec of the one list trains (reachable from the upsampler): a finite value and a gradient
  torch::manual_seed(4);
  const auto x = torch::rand({2, 12, 3}).requires_grad_(true), y = torch::rand({2, 12, 3});
  for (const auto& name : metrics::metric_names()) {
    EXPECT_EQ(parse_loss(name), name);
    x.mutable_grad() = torch::Tensor();
    const auto loss = point_cloud_loss(x, y, training_loss(name, config_by_name("smoke")));
    loss.backward();
    EXPECT_TRUE(std::isfinite(loss.item<double>())) << name;
    EXPECT_GT(x.grad().abs().sum().item<double>(), 0.0) << name;
  }
  EXPECT_THROW(parse_loss("l2"), std::invalid_argument);
  EXPECT_THROW(point_cloud_loss(x, y, {"swd", {{"projections", std::int64_t{0}}}}), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::upsampler

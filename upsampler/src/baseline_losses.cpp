#include "pcdist/upsampler/baseline_losses.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "pcdist/upsampler/grouping.hpp"

namespace pcdist::upsampler {
namespace {

constexpr double kSqrtEpsilon = 1e-12;  // inside sqrt: finite gradients where two points coincide

[[noreturn]] void fail(const char* function, const std::string& what) {
  throw std::invalid_argument(fmt::format("pcdist::upsampler::{}: {}", function, what));
}

std::string shape(const torch::Tensor& t) {
  if (!t.defined()) return "an undefined tensor";
  std::string s = "[";
  for (std::int64_t d = 0; d < t.dim(); ++d) s += fmt::format("{}{}", d == 0 ? "" : ", ", t.size(d));
  return s + "]";
}

// `t` as float after checking it is B x N x 3 with B, N >= 1
torch::Tensor checked_points(const torch::Tensor& t, const char* function, const char* name) {
  if (!t.defined() || t.dim() != 3 || t.size(2) != 3)
    fail(function, fmt::format("{} must be B x N x 3, got {}", name, shape(t)));
  if (t.size(0) < 1 || t.size(1) < 1)
    fail(function, fmt::format("{} must hold B >= 1 patches of N >= 1 points, got {}", name, shape(t)));
  return t.to(torch::kFloat);
}

torch::Tensor checked_scores(const torch::Tensor& t, const char* function, const char* name) {
  if (!t.defined() || t.numel() == 0) fail(function, fmt::format("{} must not be empty, got {}", name, shape(t)));
  return t.to(torch::kFloat);
}

// B x P x Q distances from per-pair coordinate differences (no |a|^2 + |b|^2 - 2ab cancellation), detached:
// only used to choose neighbours
torch::Tensor selection_distances(const torch::Tensor& a, const torch::Tensor& b) {
  torch::NoGradGuard no_grad;
  return torch::cdist(a.detach(), b.detach(), 2.0, /*donot_use_mm_for_euclid_dist*/ 2);
}

// rows of `points` (B x N x 3) at `index` (B x ...): B x ... x 3, differentiable w.r.t. `points`
torch::Tensor gather_points(const torch::Tensor& points, const torch::Tensor& index) {
  const auto flat = index.reshape({index.size(0), -1, 1}).expand({-1, -1, 3});
  auto sizes = index.sizes().vec();
  sizes.push_back(3);
  return points.gather(1, flat).view(sizes);
}

}  // namespace

torch::Tensor repulsion_loss(const torch::Tensor& points, std::int64_t k, double h) {
  constexpr const char* fn = "repulsion_loss";
  const auto p = checked_points(points, fn, "points");
  const auto n = p.size(1);
  if (k < 1 || k >= n) fail(fn, fmt::format("k must be in [1, N), got {} for N = {}", k, n));
  if (!(h > 0.0) || !std::isfinite(h)) fail(fn, fmt::format("h must be finite and > 0, got {}", h));
  torch::Tensor neighbours;  // B x N x k
  {
    torch::NoGradGuard no_grad;
    auto d = selection_distances(p, p);
    d.diagonal(0, 1, 2).fill_(std::numeric_limits<float>::infinity());
    neighbours = d.argsort(/*stable=*/true, /*dim=*/2).narrow(2, 0, k);  // ties: lower index
  }
  const auto d2 = (gather_points(p, neighbours) - p.unsqueeze(2)).pow(2).sum(3);
  return (-torch::sqrt(d2 + kSqrtEpsilon) * torch::exp(-d2 / (h * h))).mean();
}

torch::Tensor truncated_chamfer(const torch::Tensor& prediction, const torch::Tensor& target, double delta, bool relative) {
  constexpr const char* fn = "truncated_chamfer";
  const auto x = checked_points(prediction, fn, "prediction");
  const auto y = checked_points(target, fn, "target");
  if (x.size(0) != y.size(0))
    fail(fn, fmt::format("prediction and target must have the same batch size B, got {} and {}", x.size(0),
                         y.size(0)));
  if (!(delta > 0.0)) fail(fn, fmt::format("delta must be > 0, got {}", delta));
  torch::Tensor x_to_y, y_to_x;  // index of the nearest point on the other side
  {
    torch::NoGradGuard no_grad;
    const auto d = selection_distances(x, y);
    x_to_y = d.argmin(2);
    y_to_x = d.argmin(1);
  }
  const auto side = [delta, relative](const torch::Tensor& from, const torch::Tensor& to, const torch::Tensor& nearest) {
    const auto d2 = (from - gather_points(to, nearest)).pow(2).sum(2);  // B x |from|
    const auto threshold = relative ? delta * d2.detach().mean(1, /*keepdim=*/true) : torch::full({1, 1}, delta, d2.options());
    return (d2 * (d2.detach() <= threshold).to(d2.dtype())).mean(1);
  };
  return (side(x, y, x_to_y) + side(y, x, y_to_x)).mean();
}

torch::Tensor uniform_loss(const torch::Tensor& points, std::int64_t seeds, const std::vector<double>& fractions) {
  constexpr const char* fn = "uniform_loss";
  const auto p = checked_points(points, fn, "points");
  const auto b = p.size(0), n = p.size(1);
  if (n < 2) fail(fn, fmt::format("points must hold N >= 2 points per patch, got {}", n));
  if (seeds == 0) seeds = std::max<std::int64_t>(1, n / 20);
  if (seeds < 1 || seeds > n) fail(fn, fmt::format("seeds must be 0 or in [1, N], got {} for N = {}", seeds, n));
  if (fractions.empty()) fail(fn, "fractions must not be empty");
  for (const double f : fractions)
    if (!(f > 0.0 && f < 1.0)) fail(fn, fmt::format("fractions must each lie in (0, 1), got {}", f));
  const auto seed_distance = selection_distances(gather_points(p, sample_farthest(p.to(torch::kCPU), seeds).to(p.device())), p);  // B x M x N
  auto total = torch::zeros({}, p.options());
  int used = 0;
  for (const double f : fractions) {
    const auto count = std::min(n, std::max<std::int64_t>(2, static_cast<std::int64_t>(std::floor(static_cast<double>(n) * f))));  // n^
    torch::Tensor group, partner;  // B x M x n^ (point indices), B x M x n^ (nearest other entry)
    {
      torch::NoGradGuard no_grad;
      const auto [dist, idx] = seed_distance.topk(count, /*dim=*/2, /*largest=*/false, /*sorted=*/true);
      group = torch::where(dist <= std::sqrt(f), idx, idx.select(2, 0).unsqueeze(2).expand_as(idx));
      const auto g = gather_points(p.detach(), group).reshape({b * seeds, count, 3});
      auto d = selection_distances(g, g).view({b, seeds, count, count});
      d.diagonal(0, 2, 3).fill_(std::numeric_limits<float>::infinity());
      partner = d.argmin(3);
    }
    const auto g = gather_points(p, group);  // B x M x n^ x 3
    const auto nearest = g.gather(2, partner.unsqueeze(3).expand({-1, -1, -1, 3}));
    const auto dk = torch::sqrt((g - nearest).pow(2).sum(3) + kSqrtEpsilon);  // B x M x n^
    const double spacing = std::sqrt(std::numbers::pi * f / static_cast<double>(count));
    const auto per_ball = (dk.mean(2) - spacing).pow(2) / spacing;  // B x M
    total = total + std::pow(100.0 * f, 2) * per_ball.mean();
    ++used;
  }
  return total / static_cast<double>(used);
}

torch::Tensor lsgan_generator_loss(const torch::Tensor& fake_scores) {
  const auto fake = checked_scores(fake_scores, "lsgan_generator_loss", "fake_scores");
  return 0.5 * (fake - 1.0).pow(2).mean();
}

torch::Tensor lsgan_discriminator_loss(const torch::Tensor& real_scores, const torch::Tensor& fake_scores) {
  constexpr const char* fn = "lsgan_discriminator_loss";
  const auto real = checked_scores(real_scores, fn, "real_scores");
  const auto fake = checked_scores(fake_scores, fn, "fake_scores");
  return 0.5 * (real - 1.0).pow(2).mean() + 0.5 * fake.pow(2).mean();
}

}  // namespace pcdist::upsampler

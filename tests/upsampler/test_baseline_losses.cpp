// The baseline training terms (baseline_losses.hpp) against naive double-precision loops that follow the
// header formulas, hand-computed cases, finite differences of those loops, and the error paths.
#include <torch/torch.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pcdist/upsampler/baseline_losses.hpp"

namespace {

using pcdist::upsampler::lsgan_discriminator_loss;
using pcdist::upsampler::lsgan_generator_loss;
using pcdist::upsampler::repulsion_loss;
using pcdist::upsampler::truncated_chamfer;
using pcdist::upsampler::uniform_loss;

// B patches of N points, row-major (patch, point, axis)
struct Batch {
  std::int64_t b = 0, n = 0;
  std::vector<double> xyz;
  double at(std::int64_t s, std::int64_t i, std::int64_t a) const {
    return xyz[static_cast<std::size_t>((s * n + i) * 3 + a)];
  }
};

// every coordinate rounded to float, so the loops and the float tensor see the same points
Batch make_batch(std::int64_t b, std::int64_t n, const std::function<void(double*)>& sample) {
  Batch x{b, n, std::vector<double>(static_cast<std::size_t>(b * n * 3))};
  for (std::size_t i = 0; i < x.xyz.size(); i += 3) {
    sample(&x.xyz[i]);
    for (std::size_t a = 0; a < 3; ++a) x.xyz[i + a] = static_cast<double>(static_cast<float>(x.xyz[i + a]));
  }
  return x;
}

Batch ball_points(std::int64_t b, std::int64_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return make_batch(b, n, [&](double* p) {
    do {
      for (int a = 0; a < 3; ++a) p[a] = u(rng);
    } while (p[0] * p[0] + p[1] * p[1] + p[2] * p[2] > 1.0);
  });
}

// uniform on the unit disk z = 0 with a small z jitter (a normalised surface patch: n^ = N p points per ball)
Batch disk_points(std::int64_t b, std::int64_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return make_batch(b, n, [&](double* p) {
    const double r = std::sqrt(u(rng)), t = 2.0 * std::numbers::pi * u(rng);
    p[0] = r * std::cos(t);
    p[1] = r * std::sin(t);
    p[2] = 0.01 * (u(rng) - 0.5);
  });
}

// groups of 5 points within +-`spread` of a centre in the unit ball
Batch clustered_points(std::int64_t b, std::int64_t n, unsigned seed, double spread) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int left = 0;
  double c[3] = {0, 0, 0};
  return make_batch(b, n, [&](double* p) {
    if (left-- == 0) {
      for (double& v : c) v = 0.6 * u(rng);
      left = 4;
    }
    for (int a = 0; a < 3; ++a) p[a] = c[a] + spread * u(rng);
  });
}

torch::Tensor tensor(const Batch& x) {
  auto t = torch::empty({x.b, x.n, 3}, torch::kFloat);
  float* d = t.data_ptr<float>();
  for (std::size_t i = 0; i < x.xyz.size(); ++i) d[i] = static_cast<float>(x.xyz[i]);
  return t;
}

double dist(const Batch& x, std::int64_t s, std::int64_t i, const Batch& y, std::int64_t j) {
  double d2 = 0;
  for (std::int64_t a = 0; a < 3; ++a) d2 += (x.at(s, i, a) - y.at(s, j, a)) * (x.at(s, i, a) - y.at(s, j, a));
  return std::sqrt(d2);
}

double naive_repulsion(const Batch& x, std::int64_t k, double h) {
  double total = 0;
  for (std::int64_t s = 0; s < x.b; ++s) {
    double patch = 0;
    for (std::int64_t i = 0; i < x.n; ++i) {
      std::vector<std::pair<double, std::int64_t>> others;  // sorted by distance, then index
      for (std::int64_t j = 0; j < x.n; ++j)
        if (j != i) others.emplace_back(dist(x, s, i, x, j), j);
      std::sort(others.begin(), others.end());
      for (std::int64_t t = 0; t < k; ++t) {
        const double r = others[static_cast<std::size_t>(t)].first;
        patch += -r * std::exp(-r * r / (h * h));
      }
    }
    total += patch / static_cast<double>(x.n * k);
  }
  return total / static_cast<double>(x.b);
}

// `truncated`: how many nearest-neighbour terms fell beyond delta
double naive_truncated_chamfer(const Batch& x, const Batch& y, double delta, int* truncated = nullptr, bool relative = false) {
  double total = 0;
  int cut = 0;
  const auto one_side = [&](const Batch& from, const Batch& to, std::int64_t s) {
    std::vector<double> nearest;
    for (std::int64_t i = 0; i < from.n; ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (std::int64_t j = 0; j < to.n; ++j) best = std::min(best, std::pow(dist(from, s, i, to, j), 2));
      nearest.push_back(best);
    }
    double mean = 0;
    for (const double d : nearest) mean += d / static_cast<double>(nearest.size());
    const double threshold = relative ? delta * mean : delta;
    double sum = 0;
    for (const double best : nearest) {
      if (best <= threshold)
        sum += best;
      else
        ++cut;
    }
    return sum / static_cast<double>(from.n);
  };
  for (std::int64_t s = 0; s < x.b; ++s) total += one_side(x, y, s) + one_side(y, x, s);
  if (truncated) *truncated = cut;
  return total / static_cast<double>(x.b);
}

std::vector<std::int64_t> naive_fps(const Batch& x, std::int64_t s, std::int64_t m) {
  std::vector<double> best(static_cast<std::size_t>(x.n), std::numeric_limits<double>::infinity());
  std::vector<std::int64_t> out;
  std::int64_t current = 0;
  while (static_cast<std::int64_t>(out.size()) < m) {
    out.push_back(current);
    std::int64_t arg = 0;
    for (std::int64_t i = 0; i < x.n; ++i) {
      auto& b = best[static_cast<std::size_t>(i)];
      b = std::min(b, std::pow(dist(x, s, i, x, current), 2));
      if (b > best[static_cast<std::size_t>(arg)]) arg = i;
    }
    current = arg;
  }
  return out;
}

struct UniformOracle {
  double value = 0;
  std::size_t largest_ball = 0;  // the most points found within r_p of a seed
  bool padded = false;           // some ball held fewer than n^ points (padded with its nearest point)
};

/// The released-code form of baseline_losses.hpp, written out: seeds by FPS, each ball the n^ nearest points
/// within r_p padded with the nearest, the mean nearest-other-entry distance against sqrt(pi p / n^).
UniformOracle naive_uniform(const Batch& x, std::int64_t m, const std::vector<double>& fractions) {
  UniformOracle o;
  if (m == 0) m = std::max<std::int64_t>(1, x.n / 20);
  for (std::int64_t s = 0; s < x.b; ++s) {
    const auto seeds = naive_fps(x, s, m);
    double patch = 0;
    int used = 0;
    for (const double p : fractions) {
      const auto count = std::min(x.n, std::max<std::int64_t>(2, static_cast<std::int64_t>(std::floor(static_cast<double>(x.n) * p))));
      ++used;
      const double r = std::sqrt(p), spacing = std::sqrt(std::numbers::pi * p / static_cast<double>(count));
      double sum = 0;
      for (const std::int64_t seed : seeds) {
        std::vector<std::pair<double, std::int64_t>> by_distance;
        for (std::int64_t i = 0; i < x.n; ++i) by_distance.push_back({dist(x, s, i, x, seed), i});
        std::sort(by_distance.begin(), by_distance.end());
        std::vector<std::int64_t> ball;
        std::size_t inside = 0;
        for (const auto& [d, i] : by_distance)
          if (d <= r) ++inside;
        o.largest_ball = std::max(o.largest_ball, inside);
        for (std::int64_t t = 0; t < count; ++t) {
          const auto& [d, i] = by_distance[static_cast<std::size_t>(t)];
          ball.push_back(d <= r ? i : by_distance[0].second);
        }
        o.padded = o.padded || static_cast<std::int64_t>(inside) < count;
        double mean = 0;
        for (std::size_t a = 0; a < ball.size(); ++a) {
          double nearest = std::numeric_limits<double>::infinity();
          for (std::size_t c = 0; c < ball.size(); ++c)
            if (c != a) nearest = std::min(nearest, std::sqrt(std::pow(dist(x, s, ball[a], x, ball[c]), 2) + 1e-12));
          mean += nearest / static_cast<double>(ball.size());
        }
        sum += (mean - spacing) * (mean - spacing) / spacing;
      }
      patch += std::pow(100.0 * p, 2) * sum / static_cast<double>(m);
    }
    o.value += patch / static_cast<double>(used);
  }
  o.value /= static_cast<double>(x.b);
  return o;
}

void expect_relative(double value, double expected, double rel = 1e-5) {
  EXPECT_NEAR(value, expected, rel * std::abs(expected) + 1e-9);
}

// autograd of `loss` at x against central differences of the double `oracle` on every 5th coordinate
void expect_gradient(const Batch& x, const std::function<torch::Tensor(const torch::Tensor&)>& loss,
                     const std::function<double(const Batch&)>& oracle) {
  auto t = tensor(x).requires_grad_(true);
  loss(t).backward();
  const auto g = t.grad().contiguous();
  const double step = 1e-6;
  std::vector<double> fd, autograd;
  for (std::size_t c = 0; c < x.xyz.size(); c += 5) {
    Batch plus = x, minus = x;
    plus.xyz[c] += step;
    minus.xyz[c] -= step;
    fd.push_back((oracle(plus) - oracle(minus)) / (2 * step));
    autograd.push_back(static_cast<double>(g.data_ptr<float>()[c]));
  }
  double scale = 0;
  for (const double v : fd) scale = std::max(scale, std::abs(v));
  ASSERT_GT(scale, 0.0);
  for (std::size_t i = 0; i < fd.size(); ++i)
    EXPECT_NEAR(autograd[i], fd[i], 1e-3 * scale + 2e-2 * std::abs(fd[i])) << "coordinate " << 5 * i;
}

// std::invalid_argument whose message names the function and the parameter
void expect_invalid(const std::function<void()>& call, const std::string& function, const std::string& parameter) {
  EXPECT_THROW(call(), std::invalid_argument) << function << " " << parameter;
  try {
    call();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("pcdist::upsampler::" + function + ":"), std::string::npos) << what;
    EXPECT_NE(what.find(parameter), std::string::npos) << what;
  } catch (...) {
  }
}

TEST(BaselineLosses, RepulsionMatchesNaiveLoops) {
  const auto ball = ball_points(2, 30, 1);
  expect_relative(repulsion_loss(tensor(ball), 4, 0.3).item<double>(), naive_repulsion(ball, 4, 0.3));
  expect_relative(repulsion_loss(tensor(ball), 1, 0.5).item<double>(), naive_repulsion(ball, 1, 0.5));
  const auto clustered = clustered_points(2, 30, 2, 0.02);
  const double v = repulsion_loss(tensor(clustered)).item<double>();
  EXPECT_LT(v, -1e-3);  // the default h = 0.03 sees the clusters
  expect_relative(v, naive_repulsion(clustered, 4, 0.03));
  expect_relative(repulsion_loss(tensor(clustered), 7, 0.03).item<double>(), naive_repulsion(clustered, 7, 0.03));
}

TEST(BaselineLosses, RepulsionGradientMatchesFiniteDifferences) {
  const auto x = clustered_points(2, 20, 3, 0.03);
  expect_gradient(x, [](const torch::Tensor& t) { return repulsion_loss(t, 4, 0.05); },
                  [](const Batch& y) { return naive_repulsion(y, 4, 0.05); });
}

TEST(BaselineLosses, RepulsionGradientPushesClosePointsApart) {
  const auto x0 = torch::tensor({0.0f, 0.0f, 0.0f, 0.01f, 0.0f, 0.0f, 0.5f, 0.5f, 0.0f, -0.5f, 0.2f, 0.3f}).view({1, 4, 3});
  auto x = x0.clone().requires_grad_(true);
  repulsion_loss(x, 1, 0.03).backward();
  const auto stepped = x0 - 1e-3 * x.grad();
  const double before = (x0[0][0] - x0[0][1]).norm().item<double>();
  const double after = (stepped[0][0] - stepped[0][1]).norm().item<double>();
  EXPECT_GT(after, before + 1e-4);
  EXPECT_LT(repulsion_loss(stepped, 1, 0.03).item<double>(), repulsion_loss(x0, 1, 0.03).item<double>());
}

TEST(BaselineLosses, TruncatedChamferMatchesNaiveLoops) {
  const auto x = ball_points(2, 25, 4), y = ball_points(2, 31, 5);
  for (const double delta : {0.02, 0.05, 10.0}) {
    int truncated = 0;
    const double expected = naive_truncated_chamfer(x, y, delta, &truncated);
    if (delta == 0.05) {
      EXPECT_GT(truncated, 0);  // both kinds of term occur
    }
    if (delta == 10.0) {
      EXPECT_EQ(truncated, 0);  // the plain Chamfer distance
    }
    expect_relative(truncated_chamfer(tensor(x), tensor(y), delta).item<double>(), expected);
  }
}

TEST(BaselineLosses, TruncatedChamferHandComputedOutlier) {
  // P = {0, (2,0,0)}, Q = {(0.1,0,0), (0,0.2,0)}, delta = 0.05: P -> Q: 0.01 and (1.9^2 > delta) 0, mean 0.005;
  // Q -> P: 0.01 and 0.04, mean 0.025; total 0.03. Gradient at p0 (-0.1,0,0) + (-0.1,0,0) + (0,-0.2,0); p1 none.
  auto p = torch::tensor({0.0f, 0.0f, 0.0f, 2.0f, 0.0f, 0.0f}).view({1, 2, 3}).requires_grad_(true);
  const auto q = torch::tensor({0.1f, 0.0f, 0.0f, 0.0f, 0.2f, 0.0f}).view({1, 2, 3});
  const auto loss = truncated_chamfer(p, q, 0.05);
  EXPECT_NEAR(loss.item<double>(), 0.03, 1e-7);
  loss.backward();
  const auto g = p.grad();
  EXPECT_NEAR(g[0][0][0].item<double>(), -0.2, 1e-6);
  EXPECT_NEAR(g[0][0][1].item<double>(), -0.2, 1e-6);
  EXPECT_NEAR(g[0][0][2].item<double>(), 0.0, 1e-7);
  for (int a = 0; a < 3; ++a) EXPECT_EQ(g[0][1][a].item<double>(), 0.0);
  const auto further = torch::tensor({0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 9.0f}).view({1, 2, 3});
  EXPECT_NEAR(truncated_chamfer(further, q, 0.05).item<double>(), 0.03, 1e-7);  // the outlier adds nothing
}

TEST(BaselineLosses, RelativeTruncationMatchesNaiveLoops) {
  // clustered predictions against a spread target: some far points on both sides exceed 2x the mean
  const auto x = clustered_points(2, 30, 21, 0.05), y = ball_points(2, 26, 22);
  int cut = 0;
  const double expected = naive_truncated_chamfer(x, y, 2.0, &cut, /*relative=*/true);
  EXPECT_GT(cut, 0);
  expect_relative(truncated_chamfer(tensor(x), tensor(y), 2.0, /*relative=*/true).item<double>(), expected);
  expect_gradient(x, [&](const torch::Tensor& t) { return truncated_chamfer(t, tensor(y), 2.0, true); },
                  [&](const Batch& z) { return naive_truncated_chamfer(z, y, 2.0, nullptr, true); });
}

TEST(BaselineLosses, TruncatedChamferGradientMatchesFiniteDifferences) {
  const auto x = ball_points(2, 20, 6), y = ball_points(2, 24, 7);
  expect_gradient(x, [&](const torch::Tensor& t) { return truncated_chamfer(t, tensor(y), 0.05); },
                  [&](const Batch& z) { return naive_truncated_chamfer(z, y, 0.05); });
  expect_gradient(y, [&](const torch::Tensor& t) { return truncated_chamfer(tensor(x), t, 0.05); },
                  [&](const Batch& z) { return naive_truncated_chamfer(x, z, 0.05); });
}

TEST(BaselineLosses, UniformMatchesNaiveLoops) {
  struct Case {
    Batch x;
    std::int64_t seeds;
    std::vector<double> fractions;
  };
  const std::vector<Case> cases = {
      {disk_points(2, 40, 8), 8, {0.05, 0.1, 0.2}},
      {disk_points(2, 200, 9), 16, {0.004, 0.006, 0.008, 0.010, 0.012}},
      {clustered_points(2, 30, 10, 0.05), 30, {0.1, 0.3}},  // every point a seed
  };
  bool padded = false;
  for (const auto& c : cases) {
    const auto o = naive_uniform(c.x, c.seeds, c.fractions);
    padded = padded || o.padded;
    EXPECT_GE(o.largest_ball, 3u);
    EXPECT_GT(o.value, 0.0);
    expect_relative(uniform_loss(tensor(c.x), c.seeds, c.fractions).item<double>(), o.value);
  }
  EXPECT_TRUE(padded);  // the padding rule is exercised
  const auto x = disk_points(1, 600, 12);
  expect_relative(uniform_loss(tensor(x)).item<double>(),
                  naive_uniform(x, 0, {0.004, 0.006, 0.008, 0.010, 0.012}).value);  // the defaults: N / 20 seeds
}

TEST(BaselineLosses, UniformGradientMatchesFiniteDifferences) {
  const auto x = disk_points(2, 40, 11);
  const std::vector<double> fractions = {0.05, 0.1};
  expect_gradient(x, [&](const torch::Tensor& t) { return uniform_loss(t, 8, fractions); },
                  [&](const Batch& y) { return naive_uniform(y, 8, fractions).value; });
}

TEST(BaselineLosses, GradientsFiniteForDuplicatePoints) {
  auto x = torch::zeros({1, 6, 3});
  x[0][3][0] = 0.1f;
  x[0][4][1] = 0.1f;
  x[0][5][2] = 0.5f;  // points 0, 1, 2 coincide
  x.requires_grad_(true);
  (repulsion_loss(x, 2, 0.03) + uniform_loss(x, 3, {0.4, 0.6})).backward();
  EXPECT_TRUE(torch::isfinite(x.grad()).all().item<bool>());
}

TEST(BaselineLosses, LsganMatchesHandComputedValues) {
  // generator: 0.5 (0.25 + 4 + 1 + 1) / 4 = 0.78125; discriminator: 0.5 (0 + 0.25 + 4) / 3 + 0.5 (0.25 + 1 + 4 + 0) / 4
  auto fake = torch::tensor({0.5f, -1.0f, 2.0f, 0.0f}).view({2, 2}).requires_grad_(true);
  const auto real = torch::tensor({1.0f, 0.5f, 3.0f});
  const auto g = lsgan_generator_loss(fake);
  EXPECT_NEAR(g.item<double>(), 0.78125, 1e-7);
  EXPECT_NEAR(lsgan_discriminator_loss(real, fake).item<double>(), 4.25 / 6.0 + 5.25 / 8.0, 1e-6);
  g.backward();  // (s - 1) / 4
  const auto expected = torch::tensor({-0.125f, -0.5f, 0.25f, -0.25f}).view({2, 2});
  EXPECT_TRUE(torch::allclose(fake.grad(), expected));
}

TEST(BaselineLosses, DoubleInputGivesFloatScalar) {
  const auto x = clustered_points(2, 20, 12, 0.05);
  const auto f = tensor(x), d = f.to(torch::kDouble);
  const std::vector<std::pair<torch::Tensor, torch::Tensor>> results = {
      {repulsion_loss(f), repulsion_loss(d)},
      {truncated_chamfer(f, f.flip(1) * 0.9, 0.1), truncated_chamfer(d, d.flip(1) * 0.9, 0.1)},
      {uniform_loss(f, 8, {0.1}), uniform_loss(d, 8, {0.1})},
      {lsgan_generator_loss(f), lsgan_generator_loss(d)},
      {lsgan_discriminator_loss(f, f), lsgan_discriminator_loss(d, d)},
  };
  for (const auto& [from_float, from_double] : results) {
    EXPECT_EQ(from_double.dim(), 0);
    EXPECT_EQ(from_double.scalar_type(), torch::kFloat);
    EXPECT_EQ(from_float.scalar_type(), torch::kFloat);
    expect_relative(from_double.item<double>(), from_float.item<double>());
  }
}

TEST(BaselineLosses, RepulsionRejectsBadInputs) {
  const auto x = torch::rand({2, 5, 3});
  try {
    repulsion_loss(x, 5);
    ADD_FAILURE() << "k = N accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "pcdist::upsampler::repulsion_loss: k must be in [1, N), got 5 for N = 5");
  }
  expect_invalid([&] { repulsion_loss(torch::rand({5, 3})); }, "repulsion_loss", "points");
  expect_invalid([&] { repulsion_loss(torch::rand({2, 5, 2})); }, "repulsion_loss", "points");
  expect_invalid([&] { repulsion_loss(x, 0); }, "repulsion_loss", "k");
  expect_invalid([&] { repulsion_loss(x, 6); }, "repulsion_loss", "k");
  expect_invalid([&] { repulsion_loss(x, 2, 0.0); }, "repulsion_loss", "h");
  expect_invalid([&] { repulsion_loss(x, 2, -0.1); }, "repulsion_loss", "h");
  expect_invalid([&] { repulsion_loss(x, 2, std::nan("")); }, "repulsion_loss", "h");
}

TEST(BaselineLosses, TruncatedChamferRejectsBadInputs) {
  const auto x = torch::rand({2, 5, 3}), y = torch::rand({2, 7, 3});
  expect_invalid([&] { truncated_chamfer(torch::rand({5, 3}), y, 0.1); }, "truncated_chamfer", "prediction");
  expect_invalid([&] { truncated_chamfer(x, torch::rand({2, 7, 4}), 0.1); }, "truncated_chamfer", "target");
  expect_invalid([&] { truncated_chamfer(torch::rand({2, 0, 3}), y, 0.1); }, "truncated_chamfer", "prediction");
  expect_invalid([&] { truncated_chamfer(x, torch::rand({3, 7, 3}), 0.1); }, "truncated_chamfer", "batch size");
  expect_invalid([&] { truncated_chamfer(x, y, 0.0); }, "truncated_chamfer", "delta");
  expect_invalid([&] { truncated_chamfer(x, y, -1.0); }, "truncated_chamfer", "delta");
}

TEST(BaselineLosses, UniformRejectsBadInputs) {
  const auto x = torch::rand({2, 10, 3});
  expect_invalid([&] { uniform_loss(torch::rand({1, 2, 10, 3})); }, "uniform_loss", "points");
  expect_invalid([&] { uniform_loss(torch::rand({2, 10, 2}), 4); }, "uniform_loss", "points");
  expect_invalid([&] { uniform_loss(x, -1); }, "uniform_loss", "seeds");
  expect_invalid([&] { uniform_loss(torch::rand({1, 1, 3})); }, "uniform_loss", "N >= 2");
  expect_invalid([&] { uniform_loss(x, 11); }, "uniform_loss", "seeds");
  expect_invalid([&] { uniform_loss(x, 4, {}); }, "uniform_loss", "fractions");
  expect_invalid([&] { uniform_loss(x, 4, {0.0}); }, "uniform_loss", "fractions");
  expect_invalid([&] { uniform_loss(x, 4, {1.0}); }, "uniform_loss", "fractions");
  expect_invalid([&] { uniform_loss(x, 4, {0.01, -0.2}); }, "uniform_loss", "fractions");
}

TEST(BaselineLosses, LsganRejectsEmptyScores) {
  const auto s = torch::rand({4}), empty = torch::empty({0});
  expect_invalid([&] { lsgan_generator_loss(empty); }, "lsgan_generator_loss", "fake_scores");
  expect_invalid([&] { lsgan_discriminator_loss(empty, s); }, "lsgan_discriminator_loss", "real_scores");
  expect_invalid([&] { lsgan_discriminator_loss(s, empty); }, "lsgan_discriminator_loss", "fake_scores");
}

}  // namespace

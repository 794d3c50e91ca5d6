// Runtime benchmarks of the assignment metrics: auction EMD (random and scan-line clouds, with and
// without gradient) and exact EMD (Jonker-Volgenant). Counters: bids, phases, gap bound.
#include <cstdint>
#include <random>

#include <benchmark/benchmark.h>

#include "pcdist/cloud.hpp"
#include "pcdist/metrics/auction_emd.hpp"
#include "pcdist/metrics/emd_exact.hpp"

namespace {

using pcdist::Cloud;

Cloud uniform(Eigen::Index n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Cloud c(n, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) c(i, k) = u(rng);
  return c;
}

/// Points on 16 scan lines over a tilted ground plane with 2 cm noise (as tests/support/clouds.hpp).
Cloud scanlines(Eigen::Index n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::normal_distribution<float> g(0.0f, 0.02f);
  Cloud c(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const float x = 5.0f + 0.4f * static_cast<float>(i % 16) + g(rng);
    c(i, 0) = x;
    c(i, 1) = 2.0f * u(rng);
    c(i, 2) = -1.73f + 0.02f * x + g(rng);
  }
  return c;
}

enum Kind : std::int64_t { kUniform = 0, kScanlines = 1 };

Cloud make(std::int64_t kind, Eigen::Index n, std::uint64_t seed) {
  return kind == kScanlines ? scanlines(n, seed) : uniform(n, seed);
}

void BM_AuctionEmd(benchmark::State& state) {
  const auto n = static_cast<Eigen::Index>(state.range(0));
  const Cloud x = make(state.range(1), n, 1);
  const Cloud y = make(state.range(1), n, 2);
  pcdist::metrics::AuctionEmdOptions options;
  options.compute_gradient = state.range(2) != 0;
  pcdist::metrics::AuctionEmdResult r;
  for (auto _ : state) {
    r = pcdist::metrics::auction_emd(x, y, options);
    benchmark::DoNotOptimize(r.value);
  }
  state.counters["bids"] = static_cast<double>(r.bids);
  state.counters["phases"] = r.iterations;
  state.counters["gap_rel"] = r.value > 0.0 ? r.gap_bound / r.value : 0.0;
  state.counters["value"] = r.value;
}
BENCHMARK(BM_AuctionEmd)
    ->ArgNames({"n", "scanlines", "grad"})
    ->ArgsProduct({{256, 512, 1024, 2048, 4096}, {kUniform, kScanlines}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

void BM_EmdExact(benchmark::State& state) {
  const auto n = static_cast<Eigen::Index>(state.range(0));
  const Cloud x = uniform(n, 1);
  const Cloud y = uniform(n, 2);
  pcdist::metrics::EmdExactResult r;
  for (auto _ : state) {
    r = pcdist::metrics::emd_exact(x, y);
    benchmark::DoNotOptimize(r.value);
  }
  state.counters["paths"] = r.iterations;
  state.counters["value"] = r.value;
}
BENCHMARK(BM_EmdExact)->ArgName("n")->RangeMultiplier(2)->Range(256, 2048)->Unit(benchmark::kMillisecond);

}  // namespace


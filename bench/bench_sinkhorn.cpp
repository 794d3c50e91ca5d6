// Google Benchmark: log-domain Sinkhorn on unit-cube clouds, N = 256 .. 4096.
//   BM_Sinkhorn/N/eps_mode/gradient: eps_mode 0 = absolute eps 0.01, 1 = default relative eps.
// Counters: iterations (all annealing stages + target iterations), marginal_error at exit,
// ms_per_iteration.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <random>

#include "pcdist/metrics/sinkhorn.hpp"

namespace {

pcdist::Cloud cube(Eigen::Index n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  pcdist::Cloud c(n, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) c(i, k) = u(rng);
  return c;
}

void BM_Sinkhorn(benchmark::State& state) {
  const auto n = static_cast<Eigen::Index>(state.range(0));
  const pcdist::Cloud x = cube(n, 1), y = cube(n, 2);
  pcdist::metrics::SinkhornOptions options;
  options.epsilon = state.range(1) == 0 ? 0.01 : 0.0;
  options.compute_gradient = state.range(2) != 0;
  pcdist::metrics::SinkhornResult result;
  for (auto _ : state) {
    result = pcdist::metrics::sinkhorn(x, y, options);
    benchmark::DoNotOptimize(result.value);
  }
  state.counters["iterations"] = result.iterations;
  state.counters["marginal_error"] = result.marginal_error;
  state.counters["epsilon"] = result.epsilon;
  state.counters["converged"] = result.status == pcdist::metrics::Status::converged ? 1 : 0;
  state.counters["s_per_iteration"] = benchmark::Counter(
      static_cast<double>(result.iterations), benchmark::Counter::kIsIterationInvariantRate |
                                                  benchmark::Counter::kInvert);
}

void BM_SinkhornDebiased(benchmark::State& state) {
  const auto n = static_cast<Eigen::Index>(state.range(0));
  const pcdist::Cloud x = cube(n, 1), y = cube(n, 2);
  pcdist::metrics::SinkhornOptions options;
  options.epsilon = 0.01;
  options.debiased = true;
  options.compute_gradient = true;
  pcdist::metrics::SinkhornResult result;
  for (auto _ : state) {
    result = pcdist::metrics::sinkhorn(x, y, options);
    benchmark::DoNotOptimize(result.divergence);
  }
  state.counters["iterations"] = result.iterations;
  state.counters["marginal_error"] = result.marginal_error;
}

}  // namespace

BENCHMARK(BM_Sinkhorn)
    ->ArgsProduct({{256, 1024, 4096}, {0, 1}, {0, 1}})
    ->ArgNames({"N", "default_eps", "gradient"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_SinkhornDebiased)->Arg(256)->Arg(1024)->ArgName("N")->Unit(benchmark::kMillisecond)->UseRealTime();

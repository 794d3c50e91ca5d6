// Google Benchmark: runtime of the nearest-neighbour and sliced metrics (values and gradients).
// The assignment and Sinkhorn metrics have their own files (bench_emd.cpp, bench_sinkhorn.cpp).
//   ./build/bench/pcdist_bench --benchmark_filter=Chamfer --benchmark_format=json

#include <benchmark/benchmark.h>

#include "bench_clouds.hpp"
#include "pcdist/metrics/chamfer.hpp"
#include "pcdist/metrics/hausdorff.hpp"
#include "pcdist/metrics/sliced_gromov_wasserstein.hpp"
#include "pcdist/metrics/sliced_wasserstein.hpp"

namespace {

using namespace pcdist;
using namespace pcdist::metrics;

template <class Metric>
void run(benchmark::State& state, Metric&& metric) {
  const auto n = static_cast<Eigen::Index>(state.range(0));
  const Cloud x = bench::uniform_cloud(n, 1), y = bench::uniform_cloud(n, 2);
  for (auto _ : state) benchmark::DoNotOptimize(metric(x, y).value);
  state.SetComplexityN(state.range(0));
}

void BM_Chamfer(benchmark::State& s) { run(s, [](auto& x, auto& y) { return chamfer(x, y); }); }
void BM_ChamferKdTree(benchmark::State& s) {
  run(s, [](auto& x, auto& y) { return chamfer(x, y, {.search = NeighborSearch::kd_tree}); });
}
void BM_ChamferBruteForce(benchmark::State& s) {
  run(s, [](auto& x, auto& y) { return chamfer(x, y, {.search = NeighborSearch::brute_force}); });
}
void BM_ChamferGradient(benchmark::State& s) {
  run(s, [](auto& x, auto& y) { return chamfer(x, y, {.compute_gradient = true}); });
}
void BM_Hausdorff(benchmark::State& s) { run(s, [](auto& x, auto& y) { return hausdorff(x, y); }); }
void BM_SlicedWasserstein(benchmark::State& s) { run(s, [](auto& x, auto& y) { return sliced_wasserstein(x, y); }); }
void BM_SlicedWassersteinGradient(benchmark::State& s) {
  run(s, [](auto& x, auto& y) { return sliced_wasserstein(x, y, {.compute_gradient = true}); });
}
void BM_SlicedGromovWasserstein(benchmark::State& s) {
  run(s, [](auto& x, auto& y) { return sliced_gromov_wasserstein(x, y); });
}
void BM_SlicedGromovWassersteinGradient(benchmark::State& s) {
  run(s, [](auto& x, auto& y) { return sliced_gromov_wasserstein(x, y, {.compute_gradient = true}); });
}

#define PCDIST_SIZES ArgName("N")->RangeMultiplier(4)->Range(256, 16384)->Complexity()->Unit(benchmark::kMillisecond)
BENCHMARK(BM_Chamfer)->PCDIST_SIZES;
BENCHMARK(BM_ChamferKdTree)->PCDIST_SIZES;
BENCHMARK(BM_ChamferBruteForce)->PCDIST_SIZES;
BENCHMARK(BM_ChamferGradient)->PCDIST_SIZES;
BENCHMARK(BM_Hausdorff)->PCDIST_SIZES;
BENCHMARK(BM_SlicedWasserstein)->PCDIST_SIZES;
BENCHMARK(BM_SlicedWassersteinGradient)->PCDIST_SIZES;
BENCHMARK(BM_SlicedGromovWasserstein)->PCDIST_SIZES;
BENCHMARK(BM_SlicedGromovWassersteinGradient)->PCDIST_SIZES;

}  // namespace


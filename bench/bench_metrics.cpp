// Nearest-neighbour and sliced metrics, values and gradients: cd, hd, swd, sgw (all OpenMP-parallel),
// N = 256 .. 16384, random and patch inputs, 1 and 2 threads. Counters: projections (swd, sgw).
//   build/bench/pcdist_bench --benchmark_filter='BM_(cd|hd)'

#include "bench_common.hpp"
#include "pcdist/metrics/chamfer.hpp"
#include "pcdist/metrics/hausdorff.hpp"
#include "pcdist/metrics/sliced_gromov_wasserstein.hpp"
#include "pcdist/metrics/sliced_wasserstein.hpp"

namespace {

using namespace pcdist;
using namespace pcdist::metrics;
using pcdist::bench::Family;

template <class Metric>
bench::Body timed(Metric metric) {
  return [metric](benchmark::State& state, const Cloud& x, const Cloud& y) {
    int iterations = 0;
    for (auto _ : state) {
      const auto r = metric(x, y);
      benchmark::DoNotOptimize(r.value);
      iterations = r.iterations;
    }
    // swd/sgw report the projections used as their iterations (cd/hd: 0, no counter). Not named
    // "iterations": that key is Google Benchmark's own in the JSON output.
    if (iterations > 0) state.counters["projections"] = iterations;
  };
}

const bool registered = [] {
  const auto sizes = bench::sizes_up_to(16384);
  bench::register_family({"cd", sizes, {1, 2}, {bench::Input::random, bench::Input::patch},
                          timed([](const Cloud& x, const Cloud& y) { return chamfer(x, y); })});
  bench::register_family({"cd_gradient", sizes, {1, 2}, {bench::Input::random, bench::Input::patch},
                          timed([](const Cloud& x, const Cloud& y) { return chamfer(x, y, {.compute_gradient = true}); })});
  bench::register_family({"hd", sizes, {1, 2}, {bench::Input::random, bench::Input::patch},
                          timed([](const Cloud& x, const Cloud& y) { return hausdorff(x, y); })});
  bench::register_family({"hd_gradient", sizes, {1, 2}, {bench::Input::random, bench::Input::patch},
                          timed([](const Cloud& x, const Cloud& y) { return hausdorff(x, y, {.compute_gradient = true}); })});
  bench::register_family({"swd", sizes, {1, 2}, {bench::Input::random, bench::Input::patch},
                          timed([](const Cloud& x, const Cloud& y) { return sliced_wasserstein(x, y); })});
  bench::register_family({"swd_gradient", sizes, {1, 2}, {bench::Input::random, bench::Input::patch},
                          timed([](const Cloud& x, const Cloud& y) {
                            return sliced_wasserstein(x, y, {.compute_gradient = true});
                          })});
  bench::register_family({"sgw", sizes, {1, 2}, {bench::Input::random, bench::Input::patch},
                          timed([](const Cloud& x, const Cloud& y) { return sliced_gromov_wasserstein(x, y); })});
  bench::register_family({"sgw_gradient", sizes, {1, 2}, {bench::Input::random, bench::Input::patch},
                          timed([](const Cloud& x, const Cloud& y) {
                            return sliced_gromov_wasserstein(x, y, {.compute_gradient = true});
                          })});
  return true;
}();

}  // namespace

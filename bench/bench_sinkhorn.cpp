// Log-domain Sinkhorn at the default eps (1e-3 x squared bounding-box diagonal). The slowest metric
// (O(N^2) per iteration, ~200 iterations: ~2 s at N = 4096 with 1 thread on this machine, 8 s at 8192),
// so the sizes are cut: sinkhorn/random: N to 8192 with 1 thread, to 4096 with 2; sinkhorn/patch: to
// 2048; sinkhorn_gradient/random: to 2048; sinkhorn_debiased_gradient/random: to 1024, 1 thread.
// Repetitions as for every family (--benchmark_repetitions; ~20 s of Sinkhorn per repetition).
// Counters: sinkhorn_iterations (annealing stages + target iterations), marginal_error at exit,
// converged (1/0), epsilon (absolute).

#include "bench_common.hpp"
#include "pcdist/metrics/sinkhorn.hpp"

namespace {

using namespace pcdist;
using namespace pcdist::metrics;

bench::Body body(SinkhornOptions options) {
  return [options](benchmark::State& state, const Cloud& x, const Cloud& y) {
    SinkhornResult r;
    for (auto _ : state) {
      r = sinkhorn(x, y, options);
      benchmark::DoNotOptimize(r.value);
    }
    state.counters["sinkhorn_iterations"] = r.iterations;  // not "iterations": Google Benchmark's own JSON key
    state.counters["marginal_error"] = r.marginal_error;
    state.counters["converged"] = r.status == Status::converged ? 1 : 0;
    state.counters["epsilon"] = r.epsilon;
  };
}

const bool registered = [] {
  using bench::Input;
  bench::register_family({"sinkhorn", bench::sizes_up_to(8192), {1, 2}, {Input::random}, body({}), 0, 4096});
  bench::register_family({"sinkhorn", bench::sizes_up_to(2048), {1, 2}, {Input::patch}, body({})});
  bench::register_family({"sinkhorn_gradient", bench::sizes_up_to(2048), {1, 2}, {Input::random},
                          body({.compute_gradient = true})});
  bench::register_family({"sinkhorn_debiased_gradient", bench::sizes_up_to(1024), {1}, {Input::random},
                          body({.debiased = true, .compute_gradient = true})});
  return true;
}();

}  // namespace

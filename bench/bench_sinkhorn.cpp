// Log-domain Sinkhorn at the default eps (1e-3 x squared bounding-box diagonal), value and gradient,
// N = 256 .. 8192, random and patch inputs, 1 and 2 threads; the debiased divergence with gradient to
// 2048. Counters: iterations (annealing stages + target iterations), marginal_error at exit,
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
    state.counters["iterations"] = r.iterations;
    state.counters["marginal_error"] = r.marginal_error;
    state.counters["converged"] = r.status == Status::converged ? 1 : 0;
    state.counters["epsilon"] = r.epsilon;
  };
}

const bool registered = [] {
  const std::vector<bench::Input> both = {bench::Input::random, bench::Input::patch};
  bench::register_family({"sinkhorn", bench::sizes_up_to(8192), {1, 2}, both, body({})});
  bench::register_family({"sinkhorn_gradient", bench::sizes_up_to(8192), {1, 2}, both, body({.compute_gradient = true})});
  bench::register_family({"sinkhorn_debiased_gradient", bench::sizes_up_to(2048), {1, 2}, {bench::Input::random},
                          body({.debiased = true, .compute_gradient = true})});
  return true;
}();

}  // namespace

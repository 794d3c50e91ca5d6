// Assignment metrics (single-threaded, so threads:1 only): auction EMD (value and gradient) to
// N = 8192 and exact EMD (Jonker-Volgenant, O(N^3)) to 2048, random and patch inputs.
// Counters: bids, phases (epsilon-scaling phases), gap_rel (guaranteed gap bound / value) for the
// auction; paths (augmenting paths) for the exact solver; value for both.

#include "bench_common.hpp"
#include "pcdist/metrics/auction_emd.hpp"
#include "pcdist/metrics/emd_exact.hpp"

namespace {

using namespace pcdist;
using namespace pcdist::metrics;

bench::Body auction(bool gradient) {
  return [gradient](benchmark::State& state, const Cloud& x, const Cloud& y) {
    AuctionEmdResult r;
    for (auto _ : state) {
      r = auction_emd(x, y, {.compute_gradient = gradient});
      benchmark::DoNotOptimize(r.value);
    }
    state.counters["bids"] = static_cast<double>(r.bids);
    state.counters["phases"] = r.iterations;
    state.counters["gap_rel"] = r.value > 0.0 ? r.gap_bound / r.value : 0.0;
    state.counters["value"] = r.value;
  };
}

void exact(benchmark::State& state, const Cloud& x, const Cloud& y) {
  EmdExactResult r;
  for (auto _ : state) {
    r = emd_exact(x, y);
    benchmark::DoNotOptimize(r.value);
  }
  state.counters["paths"] = r.iterations;
  state.counters["value"] = r.value;
}

const bool registered = [] {
  const std::vector<bench::Input> both = {bench::Input::random, bench::Input::patch};
  bench::register_family({"emd", bench::sizes_up_to(8192), {1}, both, auction(false)});
  bench::register_family({"emd_gradient", bench::sizes_up_to(8192), {1}, both, auction(true)});
  bench::register_family({"emd_exact", bench::sizes_up_to(2048), {1}, both, exact});
  return true;
}();

}  // namespace

// pcdist_gate_probe: runs one metric once on fixed inputs, counting instructions only around the
// metric call when run under callgrind (--collect-atstart=no). Used by bench/gate/gate.py.
//   valgrind --tool=callgrind --collect-atstart=no pcdist_gate_probe --metric swd
// --repeat-work K (test only) runs the metric K times inside the counted region: an injected slowdown
// that the gate must catch.

#include <valgrind/callgrind.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <random>
#include <string>

#include "pcdist/metrics/auction_emd.hpp"
#include "pcdist/metrics/chamfer.hpp"
#include "pcdist/metrics/emd_exact.hpp"
#include "pcdist/metrics/hausdorff.hpp"
#include "pcdist/metrics/sinkhorn.hpp"
#include "pcdist/metrics/sliced_gromov_wasserstein.hpp"
#include "pcdist/metrics/sliced_wasserstein.hpp"

namespace {

using namespace pcdist;
using namespace pcdist::metrics;

/// Fixed inputs: n points uniform in the unit cube (std::mt19937_64 is fully specified).
Cloud fixed_cloud(Eigen::Index n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Cloud c(n, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) c(i, k) = static_cast<float>(static_cast<double>(rng() >> 11) * 0x1.0p-53);
  return c;
}

const std::map<std::string, std::function<double()>>& probes() {
  static const Cloud x = fixed_cloud(1024, 1), y = fixed_cloud(1024, 2);
  static const Cloud xs = fixed_cloud(256, 3), ys = fixed_cloud(256, 4);
  static const std::map<std::string, std::function<double()>> table = {
      {"cd", [] { return chamfer(x, y).value; }},
      {"cd_gradient", [] { return chamfer(x, y, {.compute_gradient = true}).gradient.sum(); }},
      {"hd", [] { return hausdorff(x, y).value; }},
      {"emd", [] { return auction_emd(x, y).value; }},
      {"emd_gradient", [] { return auction_emd(x, y, {.compute_gradient = true}).gradient.sum(); }},
      {"emd_exact", [] { return emd_exact(xs, ys).value; }},
      {"sinkhorn", [] { return sinkhorn(x, y).value; }},
      {"sinkhorn_gradient", [] { return sinkhorn(x, y, {.compute_gradient = true}).gradient.sum(); }},
      {"swd", [] { return sliced_wasserstein(x, y).value; }},
      {"swd_gradient", [] { return sliced_wasserstein(x, y, {.compute_gradient = true}).gradient.sum(); }},
      {"sgw", [] { return sliced_gromov_wasserstein(x, y).value; }},
      {"sgw_gradient", [] { return sliced_gromov_wasserstein(x, y, {.compute_gradient = true}).gradient.sum(); }},
  };
  return table;
}

}  // namespace

int main(int argc, char** argv) {
  std::string metric;
  int repeat = 1;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--metric") && i + 1 < argc) {
      metric = argv[++i];
    } else if (!std::strcmp(argv[i], "--repeat-work") && i + 1 < argc) {
      repeat = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--list")) {
      for (const auto& [name, _] : probes()) std::printf("%s\n", name.c_str());
      return 0;
    } else {
      std::fprintf(stderr, "pcdist_gate_probe: unknown argument '%s'\n", argv[i]);
      return 2;
    }
  }
  const auto it = probes().find(metric);
  if (it == probes().end() || repeat < 1) {
    std::fprintf(stderr, "pcdist_gate_probe: needs --metric NAME (see --list) and --repeat-work >= 1\n");
    return 2;
  }
  it->second();  // warm-up outside the counted region: static inputs, allocator, OpenMP pool
  double sink = 0.0;
  CALLGRIND_TOGGLE_COLLECT;
  for (int r = 0; r < repeat; ++r) sink += it->second();
  CALLGRIND_TOGGLE_COLLECT;
  std::printf("%s %.17g\n", metric.c_str(), sink);
  return 0;
}

// pcdist_gate_probe: runs one metric on fixed inputs, counting instructions only around the metric
// call when run under callgrind (--collect-atstart=no). Used by bench/gate/gate.py.
//   valgrind --tool=callgrind --collect-atstart=no pcdist_gate_probe --metric swd
//   pcdist_gate_probe --list            # probe names, one a line
// Inputs are fixed and fully specified (std::mt19937_64 bits, no std:: distributions, whose output
// differs between standard libraries): uniform clouds in the unit cube, and for emd_scanlines a
// scan-line-like cloud (16 lines over a tilted ground plane), so the auction is also counted on
// structured input. One thread (gate.py sets OMP_NUM_THREADS=1).
// A warm-up call on 64 points runs outside the counted region (symbol binding, allocator, OpenMP pool).
// --repeat-work K (test only) runs the metric K times inside the counted region: an injected slowdown
// that the gate must catch.

#include <valgrind/callgrind.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <random>
#include <string>

#include "pcdist/metrics/metric_spec.hpp"

namespace {

using namespace pcdist;
using namespace pcdist::metrics;

/// Uniform in [0, 1) from the top 53 bits of one mt19937_64 draw.
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// n points uniform in the unit cube.
Cloud fixed_cloud(Eigen::Index n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Cloud c(n, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) c(i, k) = static_cast<float>(unit(rng));
  return c;
}

/// n points on 16 scan lines (x = 5 + 0.4 line) over a ground plane tilted by 0.02, +-2 cm uniform noise.
Cloud fixed_scanlines(Eigen::Index n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Cloud c(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double x = 5.0 + 0.4 * static_cast<double>(i % 16) + 0.04 * (unit(rng) - 0.5);
    c(i, 0) = static_cast<float>(x);
    c(i, 1) = static_cast<float>(4.0 * unit(rng) - 2.0);
    c(i, 2) = static_cast<float>(-1.73 + 0.02 * x + 0.04 * (unit(rng) - 0.5));
  }
  return c;
}

/// Keeps a value alive (the warm-up result is otherwise unused).
void benchmark_sink(double v) { asm volatile("" : : "r,m"(v) : "memory"); }

double gsum(const CloudGradient& g) { return g.cast<double>().sum(); }

/// 1e-2 x the squared bounding-box diagonal of X u Y, with the operations metrics/src/sinkhorn.cpp used when
/// Sinkhorn's eps could be given relative to it: the absolute eps the Sinkhorn probes have always run at,
/// bit for bit, so that they count the same work as in the baseline.
double relative_1e2_epsilon(const Cloud& x, const Cloud& y) {
  double extent2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double lo = std::min(static_cast<double>(x.col(k).minCoeff()), static_cast<double>(y.col(k).minCoeff()));
    const double hi = std::max(static_cast<double>(x.col(k).maxCoeff()), static_cast<double>(y.col(k).maxCoeff()));
    extent2 += (hi - lo) * (hi - lo);
  }
  return 1e-2 * extent2;
}

using Metric = std::function<double(const Cloud&, const Cloud&)>;
struct Probe {
  const Cloud* x;
  const Cloud* y;
  Metric metric;
};

/// Every metric of metric_specs() as "<name>" (the value) and "<name>_gradient" (value and d/dX), plus
/// "emd_scanlines" (the auction on structured input).
const std::map<std::string, Probe>& probes() {
  // Sizes keep every probe to seconds under callgrind (about 50x slower than native).
  static const Cloud x = fixed_cloud(2048, 1), y = fixed_cloud(2048, 2);    // nearest-neighbour, sliced
  static const Cloud xm = fixed_cloud(1024, 3), ym = fixed_cloud(1024, 4);  // auction
  static const Cloud xs = fixed_cloud(512, 5), ys = fixed_cloud(512, 6);    // exact EMD, O(n^3)
  static const Cloud xk = fixed_cloud(256, 9), yk = fixed_cloud(256, 10);   // Sinkhorn
  static const Cloud lx = fixed_scanlines(1024, 7), ly = fixed_scanlines(1024, 8);
  struct Inputs {
    const Cloud* x;
    const Cloud* y;
    MetricOptions options;
  };
  // Sinkhorn at eps = 1e-2 x the squared bbox diagonal (~40 iterations): the log-domain float kernel, at a
  // cost callgrind gets through in seconds; an explicit epsilon, not the metric's default blur, so that the
  // probe measures the same work whatever the default.
  static const std::map<std::string, Inputs> inputs = {
      {"emd", {&xm, &ym, {}}},
      {"emd_exact", {&xs, &ys, {}}},
      {"sinkhorn", {&xk, &yk, MetricOptions({{"epsilon", relative_1e2_epsilon(xk, yk)}})}},
  };
  static const std::map<std::string, Probe> table = [] {
    std::map<std::string, Probe> t;
    for (const auto& spec : metric_specs()) {
      const auto it = inputs.find(spec.name);
      const Inputs in = it == inputs.end() ? Inputs{&x, &y, {}} : it->second;
      const MetricSpec* s = &spec;
      const MetricOptions options = s->resolve(in.options.values());  // resolved once, outside the count
      t[spec.name] = {in.x, in.y, [s, options](const Cloud& a, const Cloud& b) { return s->evaluator(a, b, options, {}).value; }};
      t[spec.name + "_gradient"] = {in.x, in.y, [s, options](const Cloud& a, const Cloud& b) {
                                      return gsum(s->evaluator(a, b, options, {.gradient_x = true}).gradient_x);
                                    }};
    }
    const MetricSpec* emd = &find_metric("emd");
    t["emd_scanlines"] = {&lx, &ly, [emd](const Cloud& a, const Cloud& b) { return emd->evaluator(a, b, emd->defaults(), {}).value; }};
    return t;
  }();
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
  const Probe& p = it->second;
  // Warm-up outside the counted region on the first 64 points (lazy symbol binding, allocator,
  // OpenMP pool), so the counted call is in steady state without paying for a second full call.
  const Cloud wx = p.x->topRows(64), wy = p.y->topRows(64);
  benchmark_sink(p.metric(wx, wy));
  double sink = 0.0, first = 0.0;
  CALLGRIND_TOGGLE_COLLECT;
  for (int r = 0; r < repeat; ++r) {
    const double v = p.metric(*p.x, *p.y);
    if (r == 0) first = v;
    sink += v;
  }
  CALLGRIND_TOGGLE_COLLECT;
  if (!std::isfinite(sink) || !std::isfinite(first)) {
    std::fprintf(stderr, "pcdist_gate_probe: %s gave a non-finite value\n", metric.c_str());
    return 3;
  }
  std::printf("%s %.17g\n", metric.c_str(), first);
  return 0;
}

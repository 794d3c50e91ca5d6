#include "metric_runner.hpp"

#include <algorithm>
#include <chrono>
#include <functional>
#include <map>

#include "pcdist/metrics/auction_emd.hpp"
#include "pcdist/metrics/chamfer.hpp"
#include "pcdist/metrics/emd_exact.hpp"
#include "pcdist/metrics/hausdorff.hpp"
#include "pcdist/metrics/sinkhorn.hpp"
#include "pcdist/metrics/sliced_gromov_wasserstein.hpp"
#include "pcdist/metrics/sliced_wasserstein.hpp"

namespace pcdist::cli {
namespace {

using Runner = std::function<void(const Cloud&, const Cloud&, const MetricSettings&, MetricReport&)>;

/// Times `compute` alone (no I/O) and stores the seconds. The OpenMP thread pool is started before
/// the clock (a one-off cost of the process, not of the metric).
template <class F>
auto timed(MetricReport& report, F&& compute) {
  static const bool pool_started = [] {
    int threads = 0;
#pragma omp parallel
    {
#pragma omp atomic
      ++threads;
    }
    return threads > 0;
  }();
  (void)pool_started;
  const auto start = std::chrono::steady_clock::now();
  auto result = compute();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report.value = result.value;
  report.status = std::string(metrics::to_string(result.status));
  return result;
}

const std::map<std::string, Runner>& runners() {
  static const std::map<std::string, Runner> table = {
      {"cd",
       [](const Cloud& x, const Cloud& y, const MetricSettings&, MetricReport& r) {
         const auto res = timed(r, [&] { return metrics::chamfer(x, y); });
         r.params = {{"squared", true}, {"forward", res.forward}, {"backward", res.backward}};
       }},
      {"hd",
       [](const Cloud& x, const Cloud& y, const MetricSettings&, MetricReport& r) {
         const auto res = timed(r, [&] { return metrics::hausdorff(x, y); });
         r.params = {{"forward", res.forward}, {"backward", res.backward}};
       }},
      {"emd",
       [](const Cloud& x, const Cloud& y, const MetricSettings&, MetricReport& r) {
         const metrics::AuctionEmdOptions options;
         const auto res = timed(r, [&] { return metrics::auction_emd(x, y, options); });
         r.params = {{"cost", "euclidean"},   {"relative_gap", options.relative_gap}, {"epsilon", res.epsilon},
                     {"gap_bound", res.gap_bound}, {"bids", res.bids},                 {"phases", res.iterations}};
       }},
      {"emd_exact",
       [](const Cloud& x, const Cloud& y, const MetricSettings&, MetricReport& r) {
         const auto res = timed(r, [&] { return metrics::emd_exact(x, y); });
         r.params = {{"cost", "euclidean"}, {"augmentations", res.iterations}};
       }},
      {"sinkhorn",
       [](const Cloud& x, const Cloud& y, const MetricSettings& s, MetricReport& r) {
         metrics::SinkhornOptions options;
         if (s.epsilon) options.epsilon = *s.epsilon;
         const auto res = timed(r, [&] { return metrics::sinkhorn(x, y, options); });
         r.params = {{"epsilon", res.epsilon},
                     {"epsilon_source", s.epsilon ? "--epsilon" : "relative_epsilon * bbox_diagonal^2"},
                     {"relative_epsilon", options.relative_epsilon},
                     {"iterations", res.iterations},
                     {"marginal_error", res.marginal_error},
                     {"regularized_value", res.regularized_value},
                     {"cost", "squared_euclidean"}};
       }},
      {"swd",
       [](const Cloud& x, const Cloud& y, const MetricSettings& s, MetricReport& r) {
         timed(r, [&] { return metrics::sliced_wasserstein(x, y, {.projections = s.projections, .p = s.p, .seed = s.seed}); });
         r.params = {{"p", s.p}, {"projections", s.projections}, {"seed", s.seed}};
       }},
      {"sgw",
       [](const Cloud& x, const Cloud& y, const MetricSettings& s, MetricReport& r) {
         timed(r, [&] {
           return metrics::sliced_gromov_wasserstein(x, y, {.projections = s.projections, .seed = s.seed});
         });
         r.params = {{"projections", s.projections}, {"seed", s.seed}};
       }},
  };
  return table;
}

}  // namespace

const std::vector<std::string>& default_metrics() {
  static const std::vector<std::string> names = {"cd", "hd", "emd", "sinkhorn", "swd", "sgw"};
  return names;
}

const std::vector<std::string>& known_metrics() {
  static const std::vector<std::string> names = {"cd", "hd", "emd", "emd_exact", "sinkhorn", "swd", "sgw"};
  return names;
}

bool needs_equal_sizes(const std::string& name) { return name == "emd" || name == "emd_exact" || name == "sgw"; }

MetricReport run_metric(const std::string& name, const Cloud& x, const Cloud& y, const MetricSettings& settings) {
  MetricReport report;
  report.name = name;
  runners().at(name)(x, y, settings, report);
  return report;
}

}  // namespace pcdist::cli

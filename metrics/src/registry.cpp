#include "pcdist/metrics/registry.hpp"

#include <algorithm>
#include <functional>
#include <sstream>
#include <map>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "pcdist/metrics/auction_emd.hpp"
#include "pcdist/metrics/chamfer.hpp"
#include "pcdist/metrics/emd_exact.hpp"
#include "pcdist/metrics/hausdorff.hpp"
#include "pcdist/metrics/sinkhorn.hpp"
#include "pcdist/metrics/sliced_gromov_wasserstein.hpp"
#include "pcdist/metrics/sliced_wasserstein.hpp"

namespace pcdist::metrics {
namespace {

using Evaluator = std::function<MetricEvaluation(const Cloud&, const Cloud&, const MetricSettings&)>;

const std::map<std::string, Evaluator>& evaluators() {
  static const std::map<std::string, Evaluator> table = {
      {"cd",
       [](const Cloud& x, const Cloud& y, const MetricSettings&) {
         const auto r = chamfer(x, y);
         return MetricEvaluation{r.value, r.status, {{"squared", true}, {"forward", r.forward}, {"backward", r.backward}}};
       }},
      {"hd",
       [](const Cloud& x, const Cloud& y, const MetricSettings&) {
         const auto r = hausdorff(x, y);
         return MetricEvaluation{r.value, r.status, {{"forward", r.forward}, {"backward", r.backward}}};
       }},
      {"emd",
       [](const Cloud& x, const Cloud& y, const MetricSettings& s) {
         const auto r = auction_emd(x, y, {.relative_gap = s.emd_relative_gap});
         return MetricEvaluation{r.value, r.status,
                                 {{"algorithm", "auction"}, {"cost", "euclidean"}, {"relative_gap", s.emd_relative_gap},
                                  {"epsilon", r.epsilon}, {"gap_bound", r.gap_bound}, {"bids", r.bids},
                                  {"phases", r.iterations}}};
       }},
      {"emd_exact",
       [](const Cloud& x, const Cloud& y, const MetricSettings&) {
         const auto r = emd_exact(x, y);
         return MetricEvaluation{r.value, r.status, {{"cost", "euclidean"}, {"augmentations", r.iterations}}};
       }},
      {"sinkhorn",
       [](const Cloud& x, const Cloud& y, const MetricSettings& s) {
         SinkhornOptions o;
         if (s.sinkhorn_epsilon) o.epsilon = *s.sinkhorn_epsilon;
         o.relative_epsilon = s.sinkhorn_relative_epsilon;
         o.max_iterations = s.sinkhorn_max_iterations;
         o.tolerance = s.sinkhorn_tolerance;
         const auto r = sinkhorn(x, y, o);
         return MetricEvaluation{
             r.value, r.status,
             {{"cost", "squared_euclidean"},
              {"epsilon", r.epsilon},
              {"epsilon_source", s.sinkhorn_epsilon ? "absolute" : "relative_epsilon * bbox_diagonal^2"},
              {"relative_epsilon", o.relative_epsilon},
              {"tolerance", o.tolerance},
              {"max_iterations", o.max_iterations},
              {"iterations", r.iterations},
              {"marginal_error", r.marginal_error},
              {"regularized_value", r.regularized_value}}};
       }},
      {"swd",
       [](const Cloud& x, const Cloud& y, const MetricSettings& s) {
         const auto r = sliced_wasserstein(x, y, {.projections = s.projections, .p = s.p, .seed = s.seed});
         return MetricEvaluation{r.value, r.status, {{"p", s.p}, {"projections", s.projections}, {"seed", s.seed}}};
       }},
      {"sgw",
       [](const Cloud& x, const Cloud& y, const MetricSettings& s) {
         const auto r = sliced_gromov_wasserstein(x, y, {.projections = s.projections, .seed = s.seed});
         return MetricEvaluation{r.value, r.status, {{"projections", s.projections}, {"seed", s.seed}}};
       }},
  };
  return table;
}

}  // namespace

const std::vector<std::string>& default_metric_names() {
  static const std::vector<std::string> names = {"cd", "hd", "emd", "sinkhorn", "swd", "sgw"};
  return names;
}

const std::vector<std::string>& known_metric_names() {
  static const std::vector<std::string> names = {"cd", "hd", "emd", "emd_exact", "sinkhorn", "swd", "sgw"};
  return names;
}

std::vector<std::string> expand_metric_list(const std::string& list) {
  std::vector<std::string> names;
  auto add = [&](const std::string& name) {
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  };
  std::stringstream stream(list);
  std::string name;
  while (std::getline(stream, name, ',')) {
    if (name == "all") {
      for (const auto& n : default_metric_names()) add(n);
    } else {
      add(name);
    }
  }
  return names;
}

bool needs_equal_sizes(const std::string& name) { return name == "emd" || name == "emd_exact" || name == "sgw"; }

MetricEvaluation evaluate_metric(const std::string& name, const Cloud& x, const Cloud& y, const MetricSettings& settings) {
  const auto it = evaluators().find(name);
  if (it == evaluators().end()) {
    throw std::invalid_argument(fmt::format("pcdist::metrics::evaluate_metric: unknown metric '{}' (known: {})", name,
                                            fmt::join(known_metric_names(), ", ")));
  }
  return it->second(x, y, settings);
}

}  // namespace pcdist::metrics

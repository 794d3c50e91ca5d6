#include "pcdist/evaluate/dataset_summary.hpp"

#include <stdexcept>

#include "pcdist/evaluate/bootstrap.hpp"

namespace pcdist::evaluate {
namespace {

void walk(const std::vector<const nlohmann::json*>& nodes, nlohmann::json& mean, nlohmann::json& ci, int resamples,
          std::uint64_t seed) {
  const nlohmann::json& shape = *nodes.front();
  if (shape.is_object()) {
    mean = nlohmann::json::object();
    ci = nlohmann::json::object();
    for (const auto& [key, value] : shape.items()) {
      if (value.is_array() || value.is_string() || value.is_boolean()) continue;
      std::vector<const nlohmann::json*> children;
      for (const auto* n : nodes)
        if (n->is_object() && n->contains(key)) children.push_back(&(*n)[key]);
      nlohmann::json m, c;
      walk(children, m, c, resamples, seed);
      if (!m.is_null()) mean[key] = m, ci[key] = c;
    }
    return;
  }
  std::vector<double> values;
  for (const auto* n : nodes)
    if (n->is_number()) values.push_back(n->get<double>());
  if (values.empty()) return;  // null in every scan (e.g. no dropped ring)
  double sum = 0.0;
  for (double v : values) sum += v;
  mean = sum / static_cast<double>(values.size());
  const auto interval = bootstrap_mean_interval(values, resamples, 0.95, seed);
  ci = nlohmann::json::array({interval.low, interval.high});
}

}  // namespace

DatasetSummary summarize_scans(const std::vector<nlohmann::json>& scans, int resamples, std::uint64_t seed) {
  if (scans.empty()) throw std::invalid_argument("summarize_scans: no scans");
  std::vector<const nlohmann::json*> nodes;
  for (const auto& s : scans) nodes.push_back(&s);
  DatasetSummary out;
  walk(nodes, out.mean, out.ci95, resamples, seed);
  return out;
}

}  // namespace pcdist::evaluate

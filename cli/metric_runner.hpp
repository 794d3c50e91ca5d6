#pragma once
// One metric as `pcdist distance` reports it: pcdist::metrics::evaluate_metric (the registry of the
// metrics by name) timed alone, with value, compute seconds, status and the parameters used.

#include <string>

#include <nlohmann/json.hpp>

#include "pcdist/cloud.hpp"
#include "pcdist/metrics/registry.hpp"

namespace pcdist::cli {

struct MetricReport {
  std::string name;
  bool skipped = false;
  std::string reason;  ///< why it was skipped
  double value = 0.0;
  double seconds = 0.0;  ///< compute time of the metric alone
  std::string status;
  nlohmann::json params = nlohmann::json::object();
};

/// Runs one metric. Throws std::invalid_argument from the metric on bad input.
MetricReport run_metric(const std::string& name, const Cloud& x, const Cloud& y, const metrics::MetricSettings& settings);

}  // namespace pcdist::cli

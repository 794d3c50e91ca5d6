#pragma once
// One metric as `pcdist distance` reports it: the metric's spec (metric_spec.hpp) evaluated and timed
// alone, with value, compute seconds, status and the parameters used.

#include <string>

#include <nlohmann/json.hpp>

#include "pcdist/cloud.hpp"
#include "pcdist/metrics/metric_spec.hpp"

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

/// Runs one metric with resolved options. Throws std::invalid_argument from the metric on bad input.
MetricReport run_metric(const metrics::MetricSpec& spec, const Cloud& x, const Cloud& y,
                        const metrics::MetricOptions& options);

}  // namespace pcdist::cli

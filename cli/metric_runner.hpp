#pragma once
// The metrics as the CLI names them (DESIGN.md section 4), run with the user's options and
// reported uniformly: value, compute seconds, status and the parameters actually used.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pcdist/cloud.hpp"

namespace pcdist::cli {

/// Options of `pcdist distance` that reach the metrics.
struct MetricSettings {
  std::optional<double> epsilon;  ///< absolute Sinkhorn eps; unset: the metric's scale-free default
  int projections = 100;          ///< L for swd and sgw
  int p = 1;                      ///< swd exponent
  std::uint64_t seed = 0;         ///< swd / sgw directions
};

struct MetricReport {
  std::string name;
  bool skipped = false;
  std::string reason;  ///< why it was skipped
  double value = 0.0;
  double seconds = 0.0;  ///< compute time of the metric alone
  std::string status;
  nlohmann::json params = nlohmann::json::object();
};

/// The six metrics `all` stands for, in report order (emd_exact is asked for by name only:
/// it is O(n^3) and exists to validate the auction).
const std::vector<std::string>& default_metrics();
/// Every name accepted by --metric.
const std::vector<std::string>& known_metrics();
/// True for metrics defined through a bijection (need #X == #Y).
bool needs_equal_sizes(const std::string& name);

/// Runs one metric. Throws std::invalid_argument from the metric on bad input.
MetricReport run_metric(const std::string& name, const Cloud& x, const Cloud& y, const MetricSettings& settings);

}  // namespace pcdist::cli

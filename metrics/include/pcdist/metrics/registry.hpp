#pragma once
/// @file registry.hpp
/// The metrics by the names DESIGN.md section 4 gives them (cd, hd, emd, emd_exact, sinkhorn, swd,
/// sgw), run with one settings struct shared by every caller (`pcdist distance`, the sensitivity
/// sweeps) and reported uniformly: value, status and the parameters actually used.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pcdist/cloud.hpp"
#include "pcdist/metrics/status.hpp"

namespace pcdist::metrics {

/// The knobs callers set; every other option is the metric's default.
struct MetricSettings {
  int projections = 100;                   ///< swd, sgw: L
  int p = 1;                               ///< swd exponent (1 or 2)
  std::uint64_t seed = 0;                  ///< swd, sgw: directions
  double emd_relative_gap = 1e-3;          ///< auction stop: gap bound <= this * value
  std::optional<double> sinkhorn_epsilon;  ///< absolute eps; unset: sinkhorn_relative_epsilon * bbox diagonal^2
  double sinkhorn_relative_epsilon = 1e-3;
  int sinkhorn_max_iterations = 10000;
  double sinkhorn_tolerance = 1e-5;
};

struct MetricEvaluation {
  double value = 0.0;
  Status status = Status::converged;
  nlohmann::json params = nlohmann::json::object();  ///< settings used and solver diagnostics
};

/// The six metrics of the paper's comparisons, in report order: cd, hd, emd, sinkhorn, swd, sgw
/// (emd_exact is asked for by name only: O(n^3), it exists to validate the auction).
const std::vector<std::string>& default_metric_names();
/// Every name evaluate_metric accepts: the six and emd_exact.
const std::vector<std::string>& known_metric_names();
/// A comma-separated list as the CLI takes it ("cd,swd", "all", "all,emd_exact") in order, "all"
/// expanded to default_metric_names(), duplicates dropped. Names are not checked: callers report
/// unknown ones against known_metric_names() in their own terms.
std::vector<std::string> expand_metric_list(const std::string& list);
/// True for metrics defined through a bijection or a plan between equal sizes (need #X == #Y).
bool needs_equal_sizes(const std::string& name);

/// metric(X, Y) by name.
/// @throws std::invalid_argument for an unknown name (listing the known ones) and from the metric
///   on bad input or options
MetricEvaluation evaluate_metric(const std::string& name, const Cloud& x, const Cloud& y,
                                 const MetricSettings& settings = {});

}  // namespace pcdist::metrics

#pragma once
/// @file metric_spec.hpp
/// One self-describing specification per metric: its name, whether it needs equal sizes, its options
/// (type, default, validation, JSON name, CLI flag, help) and `evaluate(X, Y, options, request)`
/// returning the value, status, the gradients asked for, the parameters used and, when asked, the
/// metric's own by-products (nearest indices, the assignment, potentials, directions). Every caller (the
/// CLI's `distance`, the sensitivity sweep, the upsampler's losses and evaluation, the instruction-count
/// gate, the benchmarks and the Python binding) iterates over the one list, metric_specs().
/// Adding a metric: its own files (header, source, `<name>_spec()` beside the metric) and one entry in
/// metric_specs.cpp. No JSON and no Torch here: parameters are plain values (spec_json.hpp converts).

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "pcdist/cloud.hpp"
#include "pcdist/metrics/progress.hpp"
#include "pcdist/metrics/status.hpp"

namespace pcdist::metrics {

/// An option or parameter value: switches, integers (counts, seeds, exponents), reals, words.
using OptionValue = std::variant<bool, std::int64_t, double, std::string>;

enum class OptionType { boolean, integer, real, choice };

/// One option of one metric. Validation: `minimum`/`maximum` (reals and integers, inclusive unless
/// the *_exclusive flag says otherwise) and `choices` (choice options; integer options may also list
/// the allowed values there, e.g. p in {"1", "2"}). Anything else the metric itself checks.
struct OptionSpec {
  std::string name;      ///< JSON key and Python keyword, snake_case ("projections", "relative_gap")
  std::string cli_flag;  ///< CLI long flag without dashes ("projections", "emd-gap"); metrics may share one
  OptionType type = OptionType::real;
  OptionValue default_value;
  std::string help;      ///< one line, with the unit
  double minimum = -1e308, maximum = 1e308;
  bool minimum_exclusive = false, maximum_exclusive = false;
  std::vector<std::string> choices;  ///< allowed values (choice: words; integer: decimal spellings)
  /// Another option of the same metric that this one, when away from its default (its default being
  /// "off": sinkhorn's epsilon 0), replaces (sinkhorn: epsilon replaces blur), or "".
  /// MetricSpec::refuse_alternatives refuses this one away from its default with the other given at any
  /// value; MetricSpec::resolve refuses both away from their defaults (it cannot tell a value given
  /// from a default passed on in a resolved map: there this one wins).
  std::string excludes;
};

/// Per-point masses of the two clouds (docs/metrics.md, "Weights"): x has #X entries or is empty
/// (uniform 1/#X), likewise y. MetricSpec::evaluate checks them (finite, >= 0, positive sum) and hands
/// the metric its weights normalised to sum 1; empty on both sides is the unweighted metric itself.
struct PointWeights {
  std::vector<double> x, y;
  [[nodiscard]] bool empty() const { return x.empty() && y.empty(); }
};

/// Which per-point weights a metric is defined for (MetricSpec::weights).
enum class WeightSupport {
  none,     ///< none: weights are refused (hd: a max over points; sgw: defined through a bijection)
  uniform,  ///< only equal weights on both sides (the assignment EMDs: a bijection carries 1/n per point)
  general,  ///< any non-negative weights with a positive sum (cd, sinkhorn, swd)
};

/// Resolved option values of one metric, by OptionSpec::name (every option present after resolve()),
/// and where a long evaluation reports progress and the per-point weights (neither is an option value:
/// not in values(), kept by MetricSpec::evaluate; the sliced metrics call progress per chunk of
/// projections, others never).
class MetricOptions {
 public:
  MetricOptions() = default;
  explicit MetricOptions(std::map<std::string, OptionValue> values) : values_(std::move(values)) {}
  bool has(std::string_view name) const { return values_.find(std::string(name)) != values_.end(); }
  void set(const std::string& name, OptionValue value) { values_[name] = std::move(value); }
  /// Typed reads; @throws std::invalid_argument naming the option when it is absent or of another type
  /// (an integer reads as a real too).
  bool boolean(std::string_view name) const;
  std::int64_t integer(std::string_view name) const;
  double real(std::string_view name) const;
  const std::string& word(std::string_view name) const;
  const std::map<std::string, OptionValue>& values() const { return values_; }
  void set_progress(ProgressCallback progress) { progress_ = std::move(progress); }
  const ProgressCallback& progress() const { return progress_; }
  void set_weights(PointWeights weights) { weights_ = std::move(weights); }
  /// As given to MetricSpec::evaluate; inside an evaluator: checked and normalised to sum 1 per side.
  const PointWeights& weights() const { return weights_; }

 private:
  const OptionValue& at(std::string_view name) const;
  std::map<std::string, OptionValue> values_;
  ProgressCallback progress_;
  PointWeights weights_;
};

/// An option that failed validation (MetricSpec::resolve): what() is
/// "pcdist::metrics::<metric>: option '<option>' <reason>" (an unknown name: "... unknown option
/// '<option>' (options: ...)"), and the parts are kept, so that a caller can name the option in its own
/// terms (the CLI names its flag).
class OptionError : public std::invalid_argument {
 public:
  OptionError(std::string metric, std::string option, std::string reason);
  /// `option` is not an option of `metric`; `known` lists the options it has.
  static OptionError unknown(const std::string& metric, const std::string& option, const std::string& known);
  bool is_unknown() const { return unknown_; }
  const std::string& metric() const { return metric_; }
  const std::string& option() const { return option_; }
  const std::string& reason() const { return reason_; }

 private:
  OptionError(std::string metric, std::string option, std::string reason, std::string message);
  std::string metric_, option_, reason_;
  bool unknown_ = false;
};

/// What evaluate() fills beyond the value, status and params.
struct EvaluationRequest {
  bool gradient_x = false;  ///< d value / d X, #X by 3
  bool gradient_y = false;  ///< d value / d Y, #Y by 3 (from the same solve)
  bool details = false;     ///< MetricOutput::details
};

/// A named parameter of a result: an option used or a solver diagnostic (epsilon, bids, iterations).
struct MetricParam {
  std::string name;
  OptionValue value;
};

/// The by-products a metric computes on its way to the value (EvaluationRequest::details), by name.
/// Each metric's header lists its own (e.g. cd: nearest_in_y, nearest_in_x, distances_x_to_y, ...).
struct MetricDetails {
  std::vector<MetricParam> scalars;                               ///< beyond params (hd: x_index, y_index)
  std::map<std::string, std::vector<std::int32_t>> indices;       ///< index vectors (nearest, assignment)
  std::map<std::string, std::vector<double>> vectors;             ///< per-point reals (distances, prices, f, g)
  std::map<std::string, Directions> matrices;                     ///< L by 3 (the sliced metrics' directions)
};

struct MetricOutput {
  double value = 0.0;
  Status status = Status::converged;
  CloudGradient gradient_x;  ///< #X by 3 when EvaluationRequest::gradient_x, else empty
  CloudGradient gradient_y;  ///< #Y by 3 when EvaluationRequest::gradient_y, else empty
  std::vector<MetricParam> params;  ///< the resolved options, then diagnostics, in a fixed order
  MetricDetails details;            ///< when EvaluationRequest::details, else empty
};

/// The metric's own computation; options are resolved (every option present and valid).
using MetricEvaluator =
    std::function<MetricOutput(const Cloud& x, const Cloud& y, const MetricOptions& options, EvaluationRequest request)>;

struct MetricSpec {
  std::string name;        ///< "cd" (docs/metrics.md)
  std::string title;       ///< "Chamfer distance"
  std::string definition;  ///< the formula in one line
  bool equal_sizes = false;  ///< defined through a bijection: #X == #Y required
  bool in_default_set = true;  ///< part of "all" (false: emd_exact, a validation tool)
  WeightSupport weights = WeightSupport::none;  ///< the per-point weights evaluate() accepts
  std::vector<OptionSpec> options;
  MetricEvaluator evaluator;

  /// The option of this name, or nullptr.
  const OptionSpec* option(std::string_view name) const;
  /// Every option at its default.
  MetricOptions defaults() const;
  /// Defaults overridden by `given`, each checked against its OptionSpec (an integer is accepted for
  /// a real option). @throws OptionError "pcdist::metrics::<name>: option '<o>' ..." for an unknown
  /// name, a wrong type, a value out of range or two alternatives (OptionSpec::excludes) both away from
  /// their defaults.
  MetricOptions resolve(const std::map<std::string, OptionValue>& given) const;
  /// What the user gave (the CLI's flags, Python's keywords) before resolve(): @throws OptionError
  /// naming both when an option with OptionSpec::excludes is given away from its default and the
  /// option it excludes is given too (sinkhorn: epsilon > 0 with blur, whatever blur's value).
  void refuse_alternatives(const std::map<std::string, OptionValue>& given) const;
  /// evaluator(x, y, resolve(options.values()) with options.progress() and options.weights() normalised,
  /// request). Weights: refused where `weights` is none, and where it is uniform unless every weight
  /// equals the others (then dropped: the unweighted metric runs). @throws OptionError from resolve,
  /// std::invalid_argument from the metric on bad input (empty, NaN/Inf, #X != #Y where equal_sizes) and
  /// on weights of the wrong count, negative, non-finite or summing to 0 (normalized_weights).
  MetricOutput evaluate(const Cloud& x, const Cloud& y, const MetricOptions& options = {},
                        EvaluationRequest request = {}) const;
  /// The weights evaluate() hands the evaluator: normalised, or empty where `weights` is uniform.
  /// @throws std::invalid_argument as evaluate() does for weights
  PointWeights checked_weights(const Cloud& x, const Cloud& y, const PointWeights& given) const;
};

/// THE list, in report order: cd, hd, emd, emd_exact, sinkhorn, swd, sgw (metric_specs.cpp).
const std::vector<MetricSpec>& metric_specs();
/// The spec named `name`; @throws std::invalid_argument listing the known names.
const MetricSpec& find_metric(std::string_view name);
/// True when `name` is in metric_specs().
bool is_metric(std::string_view name);
/// Names of the specs with in_default_set (what "all" means), in list order.
std::vector<std::string> default_metric_names();
/// Every name in metric_specs(), in list order.
std::vector<std::string> metric_names();
/// A comma-separated list as the CLI takes it ("cd,swd", "all", "all,emd_exact") in order, "all"
/// expanded to default_metric_names(), duplicates dropped. Names are not checked here.
std::vector<std::string> expand_metric_list(const std::string& list);

/// Parses a CLI/Python spelling ("true", "1e-3", "100", "uniform") into the option's type.
/// @throws std::invalid_argument naming the option and the text
OptionValue parse_option_value(const OptionSpec& option, const std::string& text);
/// A boolean option's spelling: true for "true", "1", "on", "yes", false for "false", "0", "off", "no",
/// nullopt for any other text.
std::optional<bool> parse_boolean(std::string_view text);
/// The allowed values of an option as text: its choices ("1, 2"), else its bounds ("> 0",
/// ">= 1 and <= 2147483647"), else "" (any value of its type).
std::string option_range(const OptionSpec& option);
/// The value as text ("true", "0.001", "100").
std::string to_string(const OptionValue& value);

}  // namespace pcdist::metrics

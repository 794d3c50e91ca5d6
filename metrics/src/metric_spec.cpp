#include "pcdist/metrics/metric_spec.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "pcdist/metrics/validation.hpp"

namespace pcdist::metrics {
namespace {

std::string_view type_name(OptionType t) {
  switch (t) {
    case OptionType::boolean: return "a boolean";
    case OptionType::integer: return "an integer";
    case OptionType::real: return "a number";
    case OptionType::choice: return "a word";
  }
  return "a value";
}

/// Checks `v` against `o`; returns it in the option's own type (integer -> real where the option is real).
OptionValue checked(const std::string& metric, const OptionSpec& o, const OptionValue& v) {
  auto fail = [&](const std::string& why) { return OptionError(metric, o.name, why); };
  switch (o.type) {
    case OptionType::boolean:
      if (!std::holds_alternative<bool>(v)) throw fail(fmt::format("must be {}, got {}", type_name(o.type), to_string(v)));
      return v;
    case OptionType::choice: {
      if (!std::holds_alternative<std::string>(v)) throw fail(fmt::format("must be one of {}", fmt::join(o.choices, ", ")));
      const auto& w = std::get<std::string>(v);
      if (std::find(o.choices.begin(), o.choices.end(), w) == o.choices.end())
        throw fail(fmt::format("must be one of {}, got '{}'", fmt::join(o.choices, ", "), w));
      return v;
    }
    case OptionType::integer:
    case OptionType::real: {
      double x = 0.0;
      if (std::holds_alternative<std::int64_t>(v)) {
        x = static_cast<double>(std::get<std::int64_t>(v));
      } else if (std::holds_alternative<double>(v) && o.type == OptionType::real) {
        x = std::get<double>(v);
      } else {
        throw fail(fmt::format("must be {}, got {}", type_name(o.type), to_string(v)));
      }
      if (!std::isfinite(x)) throw fail(fmt::format("must be finite, got {}", x));
      const bool low = o.minimum_exclusive ? x <= o.minimum : x < o.minimum;
      const bool high = o.maximum_exclusive ? x >= o.maximum : x > o.maximum;
      if (low || high) throw fail(fmt::format("must be {}, got {}", option_range(o), to_string(v)));
      if (o.type == OptionType::integer && !o.choices.empty() &&
          std::find(o.choices.begin(), o.choices.end(), to_string(v)) == o.choices.end())
        throw fail(fmt::format("must be one of {}, got {}", fmt::join(o.choices, ", "), to_string(v)));
      if (o.type == OptionType::real) return OptionValue(x);
      return v;
    }
  }
  return v;
}

}  // namespace

OptionError::OptionError(std::string metric, std::string option, std::string reason, std::string message)
    : std::invalid_argument(message), metric_(std::move(metric)), option_(std::move(option)), reason_(std::move(reason)) {}

OptionError::OptionError(std::string metric, std::string option, std::string reason)
    : OptionError(metric, option, reason, fmt::format("pcdist::metrics::{}: option '{}' {}", metric, option, reason)) {}

OptionError OptionError::unknown(const std::string& metric, const std::string& option, const std::string& known) {
  const std::string reason = fmt::format("is unknown (options: {})", known.empty() ? std::string("none") : known);
  OptionError e(metric, option, reason,
                fmt::format("pcdist::metrics::{}: unknown option '{}' (options: {})", metric, option,
                            known.empty() ? std::string("none") : known));
  e.unknown_ = true;
  return e;
}

const OptionValue& MetricOptions::at(std::string_view name) const {
  const auto it = values_.find(std::string(name));
  if (it == values_.end()) throw std::invalid_argument(fmt::format("pcdist::metrics::MetricOptions: no option '{}'", name));
  return it->second;
}

bool MetricOptions::boolean(std::string_view name) const {
  const auto& v = at(name);
  if (!std::holds_alternative<bool>(v))
    throw std::invalid_argument(fmt::format("pcdist::metrics::MetricOptions: option '{}' is not a boolean", name));
  return std::get<bool>(v);
}

std::int64_t MetricOptions::integer(std::string_view name) const {
  const auto& v = at(name);
  if (!std::holds_alternative<std::int64_t>(v))
    throw std::invalid_argument(fmt::format("pcdist::metrics::MetricOptions: option '{}' is not an integer", name));
  return std::get<std::int64_t>(v);
}

double MetricOptions::real(std::string_view name) const {
  const auto& v = at(name);
  if (std::holds_alternative<double>(v)) return std::get<double>(v);
  if (std::holds_alternative<std::int64_t>(v)) return static_cast<double>(std::get<std::int64_t>(v));
  throw std::invalid_argument(fmt::format("pcdist::metrics::MetricOptions: option '{}' is not a number", name));
}

const std::string& MetricOptions::word(std::string_view name) const {
  const auto& v = at(name);
  if (!std::holds_alternative<std::string>(v))
    throw std::invalid_argument(fmt::format("pcdist::metrics::MetricOptions: option '{}' is not a word", name));
  return std::get<std::string>(v);
}

const OptionSpec* MetricSpec::option(std::string_view option_name) const {
  for (const auto& o : options)
    if (o.name == option_name) return &o;
  return nullptr;
}

MetricOptions MetricSpec::defaults() const {
  MetricOptions out;
  for (const auto& o : options) out.set(o.name, o.default_value);
  return out;
}

namespace {

OptionError alternatives_error(const std::string& metric, const OptionSpec& o, const OptionSpec& other) {
  return OptionError(metric, o.name,
                     fmt::format("cannot be given together with '{}': they are alternatives, give one of them", other.name));
}

/// v equals o's default (an integer given for a real option compares as that real).
bool at_default(const OptionSpec& o, const OptionValue& v) {
  if (o.type == OptionType::real && std::holds_alternative<std::int64_t>(v) && std::holds_alternative<double>(o.default_value))
    return static_cast<double>(std::get<std::int64_t>(v)) == std::get<double>(o.default_value);
  return v == o.default_value;
}

}  // namespace

MetricOptions MetricSpec::resolve(const std::map<std::string, OptionValue>& given) const {
  MetricOptions out = defaults();
  for (const auto& [key, value] : given) {
    const OptionSpec* o = option(key);
    if (o == nullptr) {
      std::vector<std::string> known;
      for (const auto& k : options) known.push_back(k.name);
      throw OptionError::unknown(name, key, fmt::format("{}", fmt::join(known, ", ")));
    }
    out.set(key, checked(name, *o, value));
  }
  // alternatives: both away from their defaults (a resolved map passed on holds both at some value)
  for (const auto& o : options) {
    if (o.excludes.empty()) continue;
    const OptionSpec* other = option(o.excludes);
    if (other == nullptr) continue;
    const auto& values = out.values();
    if (!at_default(o, values.at(o.name)) && !at_default(*other, values.at(other->name)))
      throw alternatives_error(name, o, *other);
  }
  return out;
}

void MetricSpec::refuse_alternatives(const std::map<std::string, OptionValue>& given) const {
  for (const auto& o : options) {
    const auto it = given.find(o.name);
    if (!o.excludes.empty() && it != given.end() && !at_default(o, it->second) && given.count(o.excludes) != 0) {
      const OptionSpec* other = option(o.excludes);
      if (other != nullptr) throw alternatives_error(name, o, *other);
    }
  }
}

MetricOutput MetricSpec::evaluate(const Cloud& x, const Cloud& y, const MetricOptions& given,
                                  EvaluationRequest request) const {
  MetricOptions resolved = resolve(given.values());
  resolved.set_progress(given.progress());
  if (!given.weights().empty()) resolved.set_weights(checked_weights(x, y, given.weights()));
  return evaluator(x, y, resolved, request);
}

PointWeights MetricSpec::checked_weights(const Cloud& x, const Cloud& y, const PointWeights& given) const {
  const std::string function = fmt::format("pcdist::metrics::{}", name);
  if (weights == WeightSupport::none) {
    throw std::invalid_argument(fmt::format("{}: per-point weights are not defined for the {}", function, title));
  }
  PointWeights out;
  if (!given.x.empty()) out.x = normalized_weights(given.x, static_cast<long>(x.rows()), function, "x_weights");
  if (!given.y.empty()) out.y = normalized_weights(given.y, static_cast<long>(y.rows()), function, "y_weights");
  if (weights == WeightSupport::uniform) {
    // equal masses on both sides (x and y have one size here, or the metric refuses them) are the metric
    // itself; anything else is a transport problem the assignment does not solve
    for (const auto* w : {&out.x, &out.y}) {
      if (w->empty()) continue;
      const auto [lo, hi] = std::minmax_element(w->begin(), w->end());
      if (*hi - *lo > 1e-12 * *hi) {
        throw std::invalid_argument(fmt::format(
            "{}: the {} solves an assignment (1/n per point): per-point weights must all be equal; for other "
            "marginals use sinkhorn with weights (entropic) or an exact transport solver",
            function, title));
      }
    }
    return {};
  }
  return out;
}

const MetricSpec& find_metric(std::string_view name) {
  for (const auto& s : metric_specs())
    if (s.name == name) return s;
  throw std::invalid_argument(
      fmt::format("pcdist::metrics: unknown metric '{}' (known: {})", name, fmt::join(metric_names(), ", ")));
}

bool is_metric(std::string_view name) {
  const auto& specs = metric_specs();
  return std::any_of(specs.begin(), specs.end(), [&](const MetricSpec& s) { return s.name == name; });
}

std::vector<std::string> default_metric_names() {
  std::vector<std::string> out;
  for (const auto& s : metric_specs())
    if (s.in_default_set) out.push_back(s.name);
  return out;
}

std::vector<std::string> metric_names() {
  std::vector<std::string> out;
  for (const auto& s : metric_specs()) out.push_back(s.name);
  return out;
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

std::optional<bool> parse_boolean(std::string_view text) {
  if (text == "true" || text == "1" || text == "on" || text == "yes") return true;
  if (text == "false" || text == "0" || text == "off" || text == "no") return false;
  return std::nullopt;
}

OptionValue parse_option_value(const OptionSpec& o, const std::string& text) {
  auto fail = [&] {
    return std::invalid_argument(fmt::format("option '{}': '{}' is not {}", o.name, text, type_name(o.type)));
  };
  switch (o.type) {
    case OptionType::boolean:
      if (const std::optional<bool> b = parse_boolean(text)) return *b;
      throw fail();
    case OptionType::choice: return text;
    case OptionType::integer: {
      std::int64_t v = 0;
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
      if (ec != std::errc() || end != text.data() + text.size() || text.empty()) throw fail();
      return v;
    }
    case OptionType::real: {
      try {
        std::size_t used = 0;
        const double v = std::stod(text, &used);
        if (used != text.size()) throw fail();
        return v;
      } catch (const std::logic_error&) {
        throw fail();
      }
    }
  }
  throw fail();
}

std::string option_range(const OptionSpec& o) {
  if (!o.choices.empty()) return fmt::format("{}", fmt::join(o.choices, ", "));
  std::vector<std::string> parts;
  if (o.minimum > -1e308) parts.push_back(fmt::format("{} {}", o.minimum_exclusive ? ">" : ">=", o.minimum));
  if (o.maximum < 1e308) parts.push_back(fmt::format("{} {}", o.maximum_exclusive ? "<" : "<=", o.maximum));
  return fmt::format("{}", fmt::join(parts, " and "));
}

std::string to_string(const OptionValue& value) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>) return v ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>) return v;
        else return fmt::format("{}", v);
      },
      value);
}

}  // namespace pcdist::metrics

#pragma once
/// @file spec_json.hpp
/// JSON views of metric_spec.hpp's values, for the callers that write JSON (the CLI, the sensitivity
/// sweep, the upsampler's checkpoints and reports). Kept out of pcdist::metrics so its public headers
/// need no JSON library (target pcdist::metrics_json).

#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "pcdist/metrics/metric_spec.hpp"

namespace pcdist::metrics {

/// true / 100 / 0.001 / "auction".
nlohmann::json to_json(const OptionValue& value);
/// {"name": value, ...} in the order given.
nlohmann::json params_json(const std::vector<MetricParam>& params);
/// {"option": value, ...} of resolved options.
nlohmann::json options_json(const MetricOptions& options);
/// The reverse of options_json for `spec` (booleans, integers, reals, words by the option's type; an
/// integer is accepted for a real). @throws std::invalid_argument naming the spec and the key.
std::map<std::string, OptionValue> options_from_json(const MetricSpec& spec, const nlohmann::json& json);

}  // namespace pcdist::metrics

#include "pcdist/metrics_json/spec_json.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace pcdist::metrics {

nlohmann::json to_json(const OptionValue& value) {
  return std::visit([](const auto& v) { return nlohmann::json(v); }, value);
}

nlohmann::json params_json(const std::vector<MetricParam>& params) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& p : params) out[p.name] = to_json(p.value);
  return out;
}

nlohmann::json options_json(const MetricOptions& options) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [name, value] : options.values()) out[name] = to_json(value);
  return out;
}

std::map<std::string, OptionValue> options_from_json(const MetricSpec& spec, const nlohmann::json& json) {
  if (!json.is_object())
    throw std::invalid_argument(fmt::format("pcdist::metrics::options_from_json: options of {} must be an object", spec.name));
  std::map<std::string, OptionValue> out;
  for (const auto& [key, v] : json.items()) {
    const OptionSpec* o = spec.option(key);
    if (o == nullptr)
      throw std::invalid_argument(fmt::format("pcdist::metrics::options_from_json: {} has no option '{}'", spec.name, key));
    if (v.is_boolean()) out[key] = v.get<bool>();
    else if (v.is_number_integer()) out[key] = v.get<std::int64_t>();
    else if (v.is_number()) out[key] = v.get<double>();
    else if (v.is_string()) out[key] = v.get<std::string>();
    else throw std::invalid_argument(fmt::format("pcdist::metrics::options_from_json: {}.{} is not a value", spec.name, key));
  }
  return out;
}

}  // namespace pcdist::metrics

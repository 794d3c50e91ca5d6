#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "pcdist/sensitivity/sweep.hpp"

namespace pcdist::sensitivity {
namespace {

nlohmann::json optional_number(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json indices_json(const SensitivityIndices& i) {
  nlohmann::json snr = nlohmann::json::array();
  for (const auto& v : i.snr) snr.push_back(optional_number(v));
  return {{"first_response", optional_number(i.first_response)},
          {"first_gain", optional_number(i.first_gain)},
          {"half_max_level", optional_number(i.half_max_level)},
          {"monotonicity", optional_number(i.monotonicity)},
          {"snr_first", optional_number(i.snr_first)},
          {"snr", snr}};
}

void write_curve(nlohmann::json& out, const MetricCurve& c) {
  out["metrics"][c.metric] = {{"mean", c.mean},     {"std", c.stddev},      {"normalized", c.normalized},
                              {"values", c.values}, {"seconds", c.seconds}};
  out["indices"][c.metric] = indices_json(c.indices);
}

/// A number of a sweep JSON; null (how nlohmann::json writes NaN) reads as NaN.
double number_or_nan(const nlohmann::json& v) { return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>(); }

constexpr const char* kMerge = "pcdist::sensitivity::merge_sweep_shards";

/// A shard's JSON without what differs between shards of one sweep: values, statistics, timings, the shard's own keys.
nlohmann::json settings_of(nlohmann::json sweep) {
  for (const char* key : {"metrics", "indices", "provenance", "shard", "kind"}) sweep.erase(key);
  if (sweep.contains("params")) sweep["params"].erase("seconds");
  return sweep;
}

}  // namespace

nlohmann::json merge_sweep_shards(const std::vector<nlohmann::json>& shards) {
  if (shards.empty()) throw std::invalid_argument(fmt::format("{}: no shards", kMerge));
  const nlohmann::json& first = shards.front();
  const nlohmann::json settings = settings_of(first);
  for (std::size_t s = 1; s < shards.size(); ++s) {
    const auto other = settings_of(shards[s]);
    for (const auto& [key, value] : settings.items())
      if (!other.contains(key) || other[key] != value)
        throw std::invalid_argument(fmt::format("{}: shard {} differs from shard 1 in \"{}\": not shards of one sweep", kMerge, s + 1, key));
  }
  const auto levels = first.at("levels").get<std::vector<double>>();
  const auto repeats = first.at("params").at("repeats").get<std::size_t>();
  const bool monotone = first.at("params").at("monotone_expected").get<bool>();
  nlohmann::json out = first;
  out.erase("shard");
  out.erase("kind");
  double seconds = 0.0;
  for (const auto& shard : shards) seconds += shard.at("params").at("seconds").get<double>();
  out["params"]["seconds"] = seconds;
  for (const auto& name : first.at("metric_order")) {
    MetricCurve curve;
    curve.metric = name.get<std::string>();
    curve.values.assign(levels.size(), std::vector<double>(repeats, 0.0));
    for (std::size_t k = 0; k < levels.size(); ++k) {
      for (std::size_t r = 0; r < repeats; ++r) {
        int found = 0;
        for (const auto& shard : shards) {
          const auto& v = shard.at("metrics").at(curve.metric).at("values").at(k).at(r);
          if (number_or_nan(v) != number_or_nan(v)) continue;  // NaN (null once written): another shard's job
          curve.values[k][r] = v.get<double>();
          ++found;
        }
        if (found != 1)
          throw std::invalid_argument(fmt::format("{}: {} level {} repeat {} is in {} shards (must be in exactly one): a shard "
                                                  "missing or given twice?", kMerge, curve.metric, k, r, found));
      }
    }
    for (const auto& shard : shards) curve.seconds += shard.at("metrics").at(curve.metric).at("seconds").get<double>();
    summarize_curve(curve, levels, monotone);
    write_curve(out, curve);
  }
  return out;
}

nlohmann::json sweep_json(const SweepResult& r, Eigen::Index points, const SweepContext& context) {
  nlohmann::json out;
  out["perturbation"] = r.perturbation;
  out["input"] = context.input;
  out["points"] = points;
  out["levels"] = r.levels;
  out["metrics"] = nlohmann::json::object();
  out["indices"] = nlohmann::json::object();
  std::vector<std::string> names;
  for (const auto& c : r.curves) {
    names.push_back(c.metric);
    write_curve(out, c);
  }
  out["metric_order"] = names;
  out["params"] = {{"level_unit", r.level_unit},
                   {"max", r.levels.back()},
                   {"level_count", r.levels.size()},
                   {"repeats", r.repeats},
                   {"seed", r.seed},
                   {"seeds", "repeat r: perturbation mix_seed(seed, 2r), swd/sgw projections mix_seed(seed, 2r+1); same at every level"},
                   {"comparison", "metric(perturbed patch, clean patch)"},
                   {"monotone_expected", r.monotone_expected},
                   {"std", "sample standard deviation over repeats (R - 1)"},
                   {"patch", context.patch},
                   {"metric_settings", metric_options_json(r.metric_options)},
                   {"seconds", r.seconds}};
  if (const std::string variant = sinkhorn_variant(r); !variant.empty()) {
    out["params"]["sinkhorn"] = variant;
    out["params"]["sinkhorn_value"] = variant == "debiased"
                                          ? "S_eps(X', X) = OT_eps(X', X) - (OT_eps(X', X') + OT_eps(X, X)) / 2 (0 at X' = X)"
                                          : "<P_eps, C> (biased: > 0 at X' = X)";
  }
  out["command"] = context.command;
  return out;
}

void write_sweep_csv(const nlohmann::json& sweep, std::ostream& out) {
  out << "# " << sweep.at("command").get<std::string>() << '\n';
  out << "level";
  const auto names = sweep.at("metric_order").get<std::vector<std::string>>();
  for (const auto& m : names) out << ',' << m << "_mean," << m << "_std," << m << "_normalized";
  out << '\n';
  const auto& levels = sweep.at("levels");
  for (std::size_t k = 0; k < levels.size(); ++k) {
    out << fmt::format("{}", number_or_nan(levels[k]));
    for (const auto& m : names) {
      const auto& c = sweep.at("metrics").at(m);
      out << fmt::format(",{},{},{}", number_or_nan(c.at("mean").at(k)), number_or_nan(c.at("std").at(k)),
                         number_or_nan(c.at("normalized").at(k)));
    }
    out << '\n';
  }
}

}  // namespace pcdist::sensitivity

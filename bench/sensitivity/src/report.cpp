#include <cmath>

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

}  // namespace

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
    out["metrics"][c.metric] = {{"mean", c.mean},     {"std", c.stddev},      {"normalized", c.normalized},
                                {"values", c.values}, {"seconds", c.seconds}};
    out["indices"][c.metric] = indices_json(c.indices);
  }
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

void write_sweep_csv(const SweepResult& r, const std::string& command, std::ostream& out) {
  out << "# " << command << '\n';
  out << "level";
  for (const auto& c : r.curves) out << ',' << c.metric << "_mean," << c.metric << "_std," << c.metric << "_normalized";
  out << '\n';
  for (std::size_t k = 0; k < r.levels.size(); ++k) {
    out << fmt::format("{}", r.levels[k]);
    for (const auto& c : r.curves) out << fmt::format(",{},{},{}", c.mean[k], c.stddev[k], c.normalized[k]);
    out << '\n';
  }
}

}  // namespace pcdist::sensitivity

#include "pcdist/evaluate/dataset_report.hpp"

#include <fmt/format.h>

#include "pcdist/evaluate/scan_evaluation.hpp"

namespace pcdist::evaluate {
namespace {

using nlohmann::json;
using Columns = std::vector<std::pair<std::string, json::json_pointer>>;

/// The table's columns: (header, JSON pointer) pairs.
Columns table_columns(const std::vector<double>& taus) {
  Columns c = {{"CD (m^2)", json::json_pointer("/cd")}, {"HD (m)", json::json_pointer("/hd")},
               {"EMD (m)", json::json_pointer("/emd")}, {"SWD (m)", json::json_pointer("/swd")}};
  for (double t : taus) c.emplace_back(fmt::format("F@{}", t), json::json_pointer("/fscore/" + tau_key(t) + "/f"));
  for (double t : taus)
    c.emplace_back(fmt::format("dropped R@{}", t), json::json_pointer("/dropped_rings/recall/" + tau_key(t)));
  for (double t : taus)
    c.emplace_back(fmt::format("kept R@{}", t), json::json_pointer("/kept_rings/recall/" + tau_key(t)));
  c.emplace_back("range MAE (m)", json::json_pointer("/range_mae"));
  c.emplace_back("voxel IoU", json::json_pointer("/voxel/iou"));
  c.emplace_back("balance kept", json::json_pointer("/ring_balance/kept"));
  c.emplace_back("balance dropped", json::json_pointer("/ring_balance/dropped"));
  return c;
}

std::string table_row(const std::string& name, const json& j, const Columns& cols) {
  std::string row = "| " + name + " |";
  for (const auto& [header, ptr] : cols) row += " " + (j.contains(ptr) ? table_number(j.at(ptr)) : std::string("-")) + " |";
  return row + "\n";
}

std::string interval_row(const json& ci, const Columns& cols) {
  std::string row = "| 95 % interval |";
  for (const auto& [header, ptr] : cols) {
    if (!ci.contains(ptr)) {
      row += " - |";
      continue;
    }
    const auto& v = ci.at(ptr);
    row += fmt::format(" {} - {} |", table_number(v[0]), table_number(v[1]));
  }
  return row + "\n";
}

/// The JSON pointers of the numbers summarize_scans averages over `nodes` (dataset_summary.cpp's walk).
void number_pointers(const std::vector<const json*>& nodes, const json::json_pointer& at, std::vector<json::json_pointer>& out) {
  const json& shape = *nodes.front();
  if (shape.is_object()) {
    for (const auto& [key, value] : shape.items()) {
      if (value.is_array() || value.is_string() || value.is_boolean()) continue;
      std::vector<const json*> children;
      for (const auto* n : nodes)
        if (n->is_object() && n->contains(key)) children.push_back(&(*n)[key]);
      number_pointers(children, at / key, out);
    }
    return;
  }
  for (const auto* n : nodes)
    if (n->is_number()) {
      out.push_back(at);
      return;
    }
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

}  // namespace

std::string scans_csv(const std::vector<json>& scans) {
  std::vector<json::json_pointer> columns;
  if (!scans.empty()) {
    std::vector<const json*> nodes;
    for (const auto& s : scans) nodes.push_back(&s);
    number_pointers(nodes, json::json_pointer(), columns);
  }
  std::string out = "scan";
  for (const auto& c : columns) out += "," + csv_field(c.to_string().substr(1));
  out += "\n";
  for (const auto& s : scans) {
    out += csv_field(s.at("name").get<std::string>());
    for (const auto& c : columns) {
      out += ",";
      if (s.contains(c) && s.at(c).is_number()) out += fmt::format("{}", s.at(c).get<double>());
    }
    out += "\n";
  }
  return out;
}

std::string table_number(const json& value) {
  if (value.is_null()) return "-";
  return fmt::format("{:.4g}", value.get<double>());
}

json dataset_header(const std::string& method, const std::string& prediction_dir, const std::string& truth_dir,
                    const std::string& low_dir, int bootstrap, std::uint64_t seed, const json& conventions) {
  return {{"method", method},
          {"prediction_dir", prediction_dir},
          {"truth_dir", truth_dir},
          {"low_dir", low_dir.empty() ? json(nullptr) : json(low_dir)},
          {"bootstrap", bootstrap},
          {"seed", seed},
          {"conventions", conventions}};
}

json dataset_report(const json& header, const std::vector<json>& scans) {
  const int bootstrap = header.at("bootstrap").get<int>();
  const auto seed = header.at("seed").get<std::uint64_t>();
  const auto summary = summarize_scans(scans, bootstrap, seed);
  return {{"method", header.at("method")},
          {"prediction_dir", header.at("prediction_dir")},
          {"truth_dir", header.at("truth_dir")},
          {"low_dir", header.at("low_dir")},
          {"count", scans.size()},
          {"mean", summary.mean},
          {"ci95", summary.ci95},
          {"interval", fmt::format("95 % percentile bootstrap over scans, {} resamples, seed {}", bootstrap, seed)},
          {"scans", scans},
          {"conventions", header.at("conventions")}};
}

std::string evaluation_table(const std::vector<json>& rows, const std::optional<DatasetSummary>& summary,
                             const std::vector<double>& taus) {
  const auto cols = table_columns(taus);
  std::string out = "| scan |";
  for (const auto& c : cols) out += " " + c.first + " |";
  out += "\n|---|";
  for (std::size_t i = 0; i < cols.size(); ++i) out += "---|";
  out += "\n";
  for (const auto& s : rows) out += table_row(s["name"].get<std::string>(), s, cols);
  if (summary) {
    out += table_row(fmt::format("mean of {}", rows.size()), summary->mean, cols);
    out += interval_row(summary->ci95, cols);
  }
  return out;
}

std::string dataset_table(const json& report) {
  return evaluation_table(report.at("scans").get<std::vector<json>>(),
                          DatasetSummary{report.at("mean"), report.at("ci95")},
                          report.at("conventions").at("tau_m").get<std::vector<double>>());
}

}  // namespace pcdist::evaluate

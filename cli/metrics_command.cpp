// `pcdist metrics`: the metric specs (metric_spec.hpp) — every metric, its definition and its options
// with CLI flag, type, default, range and help — as a table, JSON or the README's Markdown table.

#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "pcdist/metrics/metric_spec.hpp"
#include "pcdist/metrics_json/spec_json.hpp"
#include "usage_error.hpp"

namespace pcdist::cli {
namespace {

using metrics::OptionSpec;
using metrics::OptionType;

std::string type_name(OptionType t) {
  switch (t) {
    case OptionType::boolean: return "bool";
    case OptionType::integer: return "int";
    case OptionType::real: return "real";
    case OptionType::choice: return "word";
  }
  return "?";
}

nlohmann::json specs_json() {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& s : metrics::metric_specs()) {
    nlohmann::json options = nlohmann::json::array();
    for (const auto& o : s.options)
      options.push_back({{"name", o.name}, {"flag", "--" + o.cli_flag}, {"type", type_name(o.type)},
                         {"default", metrics::to_json(o.default_value)}, {"range", metrics::option_range(o)}, {"help", o.help}});
    out.push_back({{"name", s.name}, {"title", s.title}, {"definition", s.definition}, {"equal_sizes", s.equal_sizes},
                   {"in_all", s.in_default_set}, {"options", options}});
  }
  return out;
}

void print_markdown() {
  fmt::print("| metric | option | flag | type | default | range | meaning |\n|---|---|---|---|---|---|---|\n");
  for (const auto& s : metrics::metric_specs()) {
    const std::string name = fmt::format("`{}`{}", s.name, s.equal_sizes ? " (#X = #Y)" : "");
    if (s.options.empty()) fmt::print("| {} | - | | | | | {} |\n", name, s.title);
    for (std::size_t i = 0; i < s.options.size(); ++i) {
      const auto& o = s.options[i];
      fmt::print("| {} | `{}` | `--{}` | {} | `{}` | {} | {} |\n", i == 0 ? name : "", o.name, o.cli_flag, type_name(o.type),
                 metrics::to_string(o.default_value), metrics::option_range(o), o.help);
    }
  }
}

void print_table() {
  for (const auto& s : metrics::metric_specs()) {
    fmt::print("{} — {}{}{}\n  {}\n", s.name, s.title, s.equal_sizes ? " (needs #X = #Y)" : "",
               s.in_default_set ? "" : " (not in 'all')", s.definition);
    for (const auto& o : s.options)
      fmt::print("  --{:<26} {:<5} default {:<8} {}{}\n", fmt::format("{} ({})", o.cli_flag, o.name), type_name(o.type),
                 metrics::to_string(o.default_value), o.help, metrics::option_range(o).empty() ? "" : "; " + metrics::option_range(o));
  }
}

}  // namespace

void add_metrics_command(CLI::App& app) {
  auto format = std::make_shared<std::string>("table");
  CLI::App* cmd = app.add_subcommand("metrics", "List the metrics and their options (the metric specs)");
  cmd->add_option("--format", *format, "table, json or markdown")->capture_default_str();
  cmd->callback([format] {
    if (*format == "json") std::cout << specs_json().dump(2) << '\n';
    else if (*format == "markdown") print_markdown();
    else if (*format == "table") print_table();
    else throw UsageError(fmt::format("--format must be table, json or markdown, got '{}'", *format));
  });
}

}  // namespace pcdist::cli

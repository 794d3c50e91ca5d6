#include "metric_flags.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "usage_error.hpp"

namespace pcdist::cli {
namespace {

/// "swd, sgw: L random directions (default 100)" from every option that uses `flag`.
std::string help_for(const std::string& flag) {
  std::vector<std::string> users;
  std::string help, default_text;
  for (const auto& spec : metrics::metric_specs()) {
    for (const auto& o : spec.options) {
      if (o.cli_flag != flag) continue;
      users.push_back(spec.name);
      if (help.empty()) help = o.help, default_text = metrics::to_string(o.default_value);
    }
  }
  return fmt::format("{}: {} (default {})", fmt::join(users, ", "), help, default_text);
}

/// The CLI flags of the boolean options of every spec (without "--").
std::set<std::string> boolean_flags() {
  std::set<std::string> flags;
  for (const auto& spec : metrics::metric_specs())
    for (const auto& o : spec.options)
      if (o.type == metrics::OptionType::boolean) flags.insert(o.cli_flag);
  return flags;
}

}  // namespace

std::vector<std::string> with_switch_values(int argc, char** argv) {
  const std::set<std::string> switches = boolean_flags();
  const auto is_switch = [&](const std::string& arg) { return arg.starts_with("--") && switches.count(arg.substr(2)) > 0; };
  std::vector<std::string> out;
  for (int i = 0; i < argc; ++i) {
    out.emplace_back(argv[i]);
    if (i > 0 && is_switch(out.back()) && (i + 1 == argc || !metrics::parse_boolean(argv[i + 1]))) out.emplace_back("true");
  }
  return out;
}

void MetricFlags::add_to(CLI::App* command, const std::set<std::string>& skip) {
  for (const auto& spec : metrics::metric_specs()) {
    for (const auto& o : spec.options) {
      if (skip.count(o.cli_flag) || values_.count(o.cli_flag)) continue;
      values_[o.cli_flag] = std::nullopt;
    }
  }
  const std::set<std::string> switches = boolean_flags();
  for (auto& [flag, value] : values_) {
    command->add_option("--" + flag, value, help_for(flag) + (switches.count(flag) ? "; alone, a switch: true" : ""));
  }
}

std::map<std::string, metrics::OptionValue> MetricFlags::given_for(const metrics::MetricSpec& spec) const {
  std::map<std::string, metrics::OptionValue> given;
  for (const auto& o : spec.options) {
    const auto it = values_.find(o.cli_flag);
    if (it == values_.end() || !it->second) continue;
    try {
      given[o.name] = metrics::parse_option_value(o, *it->second);
    } catch (const std::invalid_argument&) {
      throw UsageError(fmt::format("--{}: '{}' is not {}", o.cli_flag, *it->second,
                                   o.type == metrics::OptionType::boolean   ? "true or false"
                                   : o.type == metrics::OptionType::integer ? "an integer"
                                                                            : "a number"));
    }
  }
  return given;
}

metrics::MetricOptions MetricFlags::options_for(const metrics::MetricSpec& spec) const {
  const auto given = given_for(spec);
  try {
    spec.refuse_alternatives(given);  // sinkhorn's --epsilon (> 0) with --blur
    return spec.resolve(given);
  } catch (const metrics::OptionError& e) {
    // "pcdist::metrics::swd: option 'projections' must be >= 1, got 0" -> "--projections must be >= 1, got 0 (swd)";
    // "--epsilon cannot be given together with 'blur': ... (sinkhorn)"
    const metrics::OptionSpec* o = spec.option(e.option());
    if (o == nullptr) throw UsageError(e.what());
    throw UsageError(fmt::format("--{} {} ({})", o->cli_flag, e.reason(), spec.name));
  }
}

std::optional<std::string> MetricFlags::raw(const std::string& flag) const {
  const auto it = values_.find(flag);
  return it == values_.end() ? std::nullopt : it->second;
}

std::string MetricFlags::given_text() const {
  std::string out;
  for (const auto& [flag, value] : values_)
    if (value) out += fmt::format(" --{} {}", flag, *value);
  return out;
}

}  // namespace pcdist::cli

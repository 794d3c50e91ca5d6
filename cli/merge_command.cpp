// `pcdist merge SHARDS... [--out FILE] [--format json|table|csv]`: the shards that `pcdist evaluate --shard I/N`
// or `pcdist sensitivity --shard I/N` wrote, combined into exactly the result of the unsharded run (evaluate:
// scans in file-name order, the mean and the bootstrap interval recomputed over all of them; sensitivity:
// each job's values from its shard, the curves' statistics and indices recomputed).

#include <algorithm>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "evaluate_report.hpp"
#include "output_text.hpp"
#include "pcdist/provenance.hpp"
#include "pcdist/sensitivity/sweep.hpp"
#include "shard.hpp"
#include "usage_error.hpp"

namespace pcdist::cli {
namespace {

using nlohmann::json;

struct MergeArgs {
  std::vector<std::string> shards;
  std::string out;
  std::string format = "json";
};

json read_shard(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw UsageError(fmt::format("{}: cannot open", path));
  json j = json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) throw UsageError(fmt::format("{}: not JSON", path));
  const std::string kind = j.is_object() && j.contains("kind") && j["kind"].is_string() ? j["kind"].get<std::string>() : "";
  if (kind != kEvaluateShardKind && kind != kSensitivityShardKind)
    throw UsageError(fmt::format("{}: not a shard of pcdist evaluate or sensitivity --shard (no \"kind\": \"{}\" or \"{}\")", path,
                                 kEvaluateShardKind, kSensitivityShardKind));
  // the keys merge reads (a hand-edited or truncated shard is refused here, naming the file and the key)
  const auto require = [&](const json& parent, const char* key, bool ok, const char* what) {
    if (!parent.contains(key) || !ok) throw UsageError(fmt::format("{}: a shard needs \"{}\" ({})", path, key, what));
  };
  require(j, "shard", j.contains("shard") && j["shard"].is_object(), "an object with integers index and count");
  const json& shard = j["shard"];
  for (const char* key : {"index", "count"})
    require(shard, key, shard.contains(key) && shard[key].is_number_integer(), "an integer, in \"shard\"");
  if (kind == kEvaluateShardKind) {
    require(j, "header", j.contains("header") && j["header"].is_object(), "an object");
    require(j["header"], "seed", j["header"].contains("seed") && j["header"]["seed"].is_number_unsigned(),
            "an unsigned integer, in \"header\"");
    require(j, "settings", true, "the run's settings");
    require(j, "data_set_scans", j.contains("data_set_scans") && j["data_set_scans"].is_number_unsigned(), "an unsigned integer");
    require(j, "scans", j.contains("scans") && j["scans"].is_array(), "an array");
    for (const json& scan : j["scans"])
      require(scan, "name", scan.is_object() && scan.contains("name") && scan["name"].is_string(), "a string, in each of \"scans\"");
  }
  return j;
}

/// Checks that the shards are of one kind and are the N parts of a run, each once. @throws UsageError naming the file
void check_partition(const std::vector<json>& shards, const std::vector<std::string>& paths) {
  const json& first = shards.front();
  const int count = first["shard"]["count"].get<int>();
  std::set<int> seen;
  for (std::size_t s = 0; s < shards.size(); ++s) {
    const json& j = shards[s];
    if (j["kind"] != first["kind"])
      throw UsageError(fmt::format("{}: a {}, {} is a {}", paths[s], j["kind"].get<std::string>(), paths.front(), first["kind"].get<std::string>()));
    if (j["shard"]["count"].get<int>() != count)
      throw UsageError(fmt::format("{}: shard of {} parts, {} is of {}", paths[s], j["shard"]["count"].get<int>(), paths.front(), count));
    if (!seen.insert(j["shard"]["index"].get<int>()).second)
      throw UsageError(fmt::format("{}: shard {}/{} given twice", paths[s], j["shard"]["index"].get<int>(), count));
  }
  if (static_cast<int>(seen.size()) != count) {
    std::vector<int> missing;
    for (int i = 1; i <= count; ++i)
      if (!seen.contains(i)) missing.push_back(i);
    throw UsageError(fmt::format("missing shard(s) {} of {}", fmt::join(missing, ", "), count));
  }
}

/// The data-set evaluation of all scans of the shards (dataset_report, as the unsharded `pcdist evaluate`).
json merge_evaluations(const std::vector<json>& shards, const std::vector<std::string>& paths) {
  for (std::size_t s = 1; s < shards.size(); ++s)
    for (const char* key : {"header", "settings", "data_set_scans"})
      if (shards[s][key] != shards.front()[key])
        throw UsageError(fmt::format("{}: its \"{}\" differs from {}'s: shards of different runs", paths[s], key, paths.front()));
  std::vector<json> scans;
  for (const auto& j : shards)
    for (const auto& s : j["scans"]) scans.push_back(s);
  std::sort(scans.begin(), scans.end(), [](const json& x, const json& y) { return x["name"].get<std::string>() < y["name"].get<std::string>(); });
  for (std::size_t i = 1; i < scans.size(); ++i)
    if (scans[i]["name"] == scans[i - 1]["name"])
      throw UsageError(fmt::format("scan {} is in two shards", scans[i]["name"].get<std::string>()));
  const auto expected = shards.front()["data_set_scans"].get<std::size_t>();
  if (scans.size() != expected)
    throw UsageError(fmt::format("the shards hold {} scans, the data set has {}: an unfinished shard?", scans.size(), expected));
  const json& header = shards.front()["header"];
  json report = dataset_report(header, scans);
  report["provenance"] = provenance(header["seed"].get<std::uint64_t>());
  return report;
}

std::string merged_text(const std::vector<json>& shards, const MergeArgs& a, bool evaluation);

void run(const MergeArgs& a) {
  if (a.shards.empty()) throw UsageError("needs the shard files (SHARDS...)");
  if (a.format != "json" && a.format != "table" && a.format != "csv")
    throw UsageError(fmt::format("--format must be json, table or csv, got '{}'", a.format));
  std::vector<json> shards;
  for (const auto& path : a.shards) shards.push_back(read_shard(path));
  check_partition(shards, a.shards);
  const bool evaluation = shards.front()["kind"] == kEvaluateShardKind;
  if (a.format == (evaluation ? "csv" : "table"))
    throw UsageError(fmt::format("--format {} does not apply to {}s ({})", a.format, shards.front()["kind"].get<std::string>(),
                                 evaluation ? "json or table" : "json or csv"));

  std::string text;
  try {
    text = merged_text(shards, a, evaluation);
  } catch (const json::exception& e) {  // a value of the wrong type deeper in a shard (hand-edited)
    throw UsageError(fmt::format("a shard's content is malformed: {}", e.what()));
  }
  write_output(a.out, text);
}

/// The merged result as the text to write (the run's JSON, its table or its CSV).
std::string merged_text(const std::vector<json>& shards, const MergeArgs& a, bool evaluation) {
  std::string text;
  if (evaluation) {
    const json report = merge_evaluations(shards, a.shards);
    text = a.format == "json" ? report.dump(2) + "\n" : dataset_table(report);
  } else {
    json sweep;
    try {
      sweep = sensitivity::merge_sweep_shards(shards);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    sweep["provenance"] = provenance(sweep["params"]["seed"].get<std::uint64_t>());
    std::ostringstream csv;
    if (a.format == "csv") sensitivity::write_sweep_csv(sweep, csv);
    text = a.format == "json" ? sweep.dump(2) + "\n" : csv.str();
  }
  return text;
}

}  // namespace

void add_merge_command(CLI::App& app) {
  auto a = std::make_shared<MergeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "merge", "Combine the shards of `pcdist evaluate --shard I/N` or `pcdist sensitivity --shard I/N` into the unsharded result");
  cmd->add_option("SHARDS", a->shards, "The N shard JSON files, in any order");
  cmd->add_option("--out", a->out, "Write the result here instead of stdout");
  cmd->add_option("--format", a->format,
                  "json (the JSON of the unsharded run), table (evaluate: its Markdown table) or csv (sensitivity: its --csv)")
      ->capture_default_str();
  cmd->callback([a] { run(*a); });
}

}  // namespace pcdist::cli

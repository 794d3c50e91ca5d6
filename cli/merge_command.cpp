// `pcdist merge SHARDS... [--out FILE] [--format json|table|csv] [--csv FILE]`: the shards that `pcdist evaluate --shard I/N`
// or `pcdist sensitivity --shard I/N` wrote, combined into exactly the result of the unsharded run (evaluate:
// scans in file-name order, the mean and the bootstrap interval recomputed over all of them; sensitivity:
// each job's values from its shard, the curves' statistics and indices recomputed).

#include <fstream>
#include <memory>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "output_text.hpp"
#include "pcdist/evaluate/dataset_report.hpp"
#include "pcdist/evaluate/shards.hpp"
#include "pcdist/provenance.hpp"
#include "pcdist/sensitivity/sweep.hpp"
#include "shard_flag.hpp"
#include "usage_error.hpp"

namespace pcdist::cli {
namespace {

using nlohmann::json;

struct MergeArgs {
  std::vector<std::string> shards;
  std::string out;
  std::string format = "json";
  std::string csv;  // evaluate shards: the data set's per-scan CSV (--csv)
};

/// A shard file, with the keys its kind needs (a hand-edited or truncated shard is refused here, naming the file and the key).
json read_shard(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw UsageError(fmt::format("{}: cannot open", path));
  json j = json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) throw UsageError(fmt::format("{}: not JSON", path));
  const std::string kind = j.is_object() && j.contains("kind") && j["kind"].is_string() ? j["kind"].get<std::string>() : "";
  if (kind != evaluate::kEvaluateShardKind && kind != kSensitivityShardKind)
    throw UsageError(fmt::format("{}: not a shard of pcdist evaluate or sensitivity --shard (no \"kind\": \"{}\" or \"{}\")", path,
                                 evaluate::kEvaluateShardKind, kSensitivityShardKind));
  if (kind == evaluate::kEvaluateShardKind) evaluate::check_evaluation_shard_keys(j, path);
  else evaluate::check_shard_keys(j, path);
  return j;
}

std::string merged_text(const std::vector<json>& shards, const MergeArgs& a, bool evaluation);

void run(const MergeArgs& a) {
  if (a.shards.empty()) throw UsageError("needs the shard files (SHARDS...)");
  if (a.format != "json" && a.format != "table" && a.format != "csv")
    throw UsageError(fmt::format("--format must be json, table or csv, got '{}'", a.format));
  std::vector<json> shards;
  for (const auto& path : a.shards) shards.push_back(read_shard(path));
  evaluate::check_shard_partition(shards, a.shards);
  const bool evaluation = shards.front()["kind"] == evaluate::kEvaluateShardKind;
  if (a.format == (evaluation ? "csv" : "table"))
    throw UsageError(fmt::format("--format {} does not apply to {}s ({})", a.format, shards.front()["kind"].get<std::string>(),
                                 evaluation ? "json or table" : "json or csv"));

  if (!a.csv.empty() && !evaluation)
    throw UsageError("--csv applies to pcdist evaluate shards; a sweep's CSV is `--format csv`");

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
    json report = evaluate::merge_evaluation_shards(shards, a.shards);
    report["provenance"] = provenance(shards.front()["header"]["seed"].get<std::uint64_t>());
    text = a.format == "json" ? report.dump(2) + "\n" : evaluate::dataset_table(report);
    if (!a.csv.empty()) write_output(a.csv, evaluate::scans_csv(report.at("scans").get<std::vector<json>>()), "--csv");
  } else {
    json sweep;
    try {
      sweep = sensitivity::merge_sweep_shards(shards);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    sweep["provenance"] = provenance(sweep.at("params").at("seed").get<std::uint64_t>());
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
  cmd->add_option("--csv", a->csv, "evaluate: also write the per-scan CSV of the unsharded `pcdist evaluate --csv` here");
  cmd->callback([a] { run(*a); });
}

}  // namespace pcdist::cli

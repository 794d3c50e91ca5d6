#include "pcdist/evaluate/shards.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "pcdist/evaluate/dataset_report.hpp"

namespace pcdist::evaluate {
namespace {

using nlohmann::json;

constexpr const char* kMerge = "pcdist::evaluate::merge_evaluation_shards";

/// @throws std::invalid_argument "NAME: a shard needs "KEY" (WHAT)" unless `parent` has `key` and `ok`.
void require_key(const json& parent, const char* key, bool ok, const char* what, const std::string& name) {
  if (!parent.is_object() || !parent.contains(key) || !ok)
    throw std::invalid_argument(fmt::format("{}: a shard needs \"{}\" ({})", name, key, what));
}

}  // namespace

void validate_shard(const Shard& shard) {
  if (shard.count < 1 || shard.index < 1 || shard.index > shard.count)
    throw std::invalid_argument(fmt::format("pcdist::evaluate::validate_shard: shard {} of {} is not one of 1..N with N >= 1",
                                            shard.index, shard.count));
}

void check_shard_keys(const json& j, const std::string& name) {
  require_key(j, "kind", j.contains("kind") && j["kind"].is_string(), "a string", name);
  require_key(j, "shard", j.contains("shard") && j["shard"].is_object(), "an object with integers index and count", name);
  const json& shard = j["shard"];
  for (const char* key : {"index", "count"})
    require_key(shard, key, shard.contains(key) && shard[key].is_number_integer(), "an integer, in \"shard\"", name);
}

void check_evaluation_shard_keys(const json& j, const std::string& name) {
  check_shard_keys(j, name);
  require_key(j, "header", j.contains("header") && j["header"].is_object(), "an object", name);
  const json& header = j["header"];
  require_key(header, "seed", header.contains("seed") && header["seed"].is_number_unsigned(), "an unsigned integer, in \"header\"",
              name);
  // read by dataset_report; a value of the wrong type there is reported where it is read
  for (const char* key : {"bootstrap", "method", "prediction_dir", "truth_dir", "low_dir", "conventions"})
    require_key(header, key, true, "in \"header\"", name);
  require_key(j, "settings", true, "the run's settings", name);
  require_key(j, "data_set_scans", j.contains("data_set_scans") && j["data_set_scans"].is_number_unsigned(), "an unsigned integer",
              name);
  require_key(j, "scans", j.contains("scans") && j["scans"].is_array(), "an array", name);
  for (const json& scan : j["scans"])
    require_key(scan, "name", scan.is_object() && scan.contains("name") && scan["name"].is_string(), "a string, in each of \"scans\"",
                name);
}

void check_shard_partition(const std::vector<json>& shards, const std::vector<std::string>& names) {
  constexpr const char* fn = "pcdist::evaluate::check_shard_partition";
  if (shards.empty()) throw std::invalid_argument(fmt::format("{}: no shards", fn));
  if (names.size() != shards.size())
    throw std::invalid_argument(fmt::format("{}: {} names for {} shards", fn, names.size(), shards.size()));
  const json& first = shards.front();
  const int count = first["shard"]["count"].get<int>();
  std::set<int> seen;
  for (std::size_t s = 0; s < shards.size(); ++s) {
    const json& j = shards[s];
    if (j["kind"] != first["kind"])
      throw std::invalid_argument(fmt::format("{}: a {}, {} is a {}", names[s], j["kind"].get<std::string>(), names.front(),
                                              first["kind"].get<std::string>()));
    if (j["shard"]["count"].get<int>() != count)
      throw std::invalid_argument(fmt::format("{}: shard of {} parts, {} is of {}", names[s], j["shard"]["count"].get<int>(),
                                              names.front(), count));
    if (!seen.insert(j["shard"]["index"].get<int>()).second)
      throw std::invalid_argument(fmt::format("{}: shard {}/{} given twice", names[s], j["shard"]["index"].get<int>(), count));
  }
  if (static_cast<int>(seen.size()) != count) {
    std::vector<int> missing;
    for (int i = 1; i <= count; ++i)
      if (!seen.contains(i)) missing.push_back(i);
    throw std::invalid_argument(fmt::format("{}: missing shard(s) {} of {}", fn, fmt::join(missing, ", "), count));
  }
}

json merge_evaluation_shards(const std::vector<json>& shards, const std::vector<std::string>& names) {
  if (names.size() != shards.size())
    throw std::invalid_argument(fmt::format("{}: {} names for {} shards", kMerge, names.size(), shards.size()));
  for (std::size_t s = 0; s < shards.size(); ++s) {
    check_evaluation_shard_keys(shards[s], names[s]);
    if (shards[s]["kind"] != kEvaluateShardKind)
      throw std::invalid_argument(fmt::format("{}: {}: not a data-set evaluation's shard (\"kind\" is not \"{}\")", kMerge,
                                              names[s], kEvaluateShardKind));
  }
  check_shard_partition(shards, names);
  for (std::size_t s = 1; s < shards.size(); ++s)
    for (const char* key : {"header", "settings", "data_set_scans"})
      if (shards[s][key] != shards.front()[key])
        throw std::invalid_argument(
            fmt::format("{}: its \"{}\" differs from {}'s: shards of different runs", names[s], key, names.front()));
  std::vector<json> scans;
  for (const auto& j : shards)
    for (const auto& s : j["scans"]) scans.push_back(s);
  std::sort(scans.begin(), scans.end(),
            [](const json& x, const json& y) { return x["name"].get<std::string>() < y["name"].get<std::string>(); });
  for (std::size_t i = 1; i < scans.size(); ++i)
    if (scans[i]["name"] == scans[i - 1]["name"])
      throw std::invalid_argument(fmt::format("{}: scan {} is in two shards", kMerge, scans[i]["name"].get<std::string>()));
  const auto expected = shards.front()["data_set_scans"].get<std::size_t>();
  if (scans.size() != expected)
    throw std::invalid_argument(
        fmt::format("{}: the shards hold {} scans, the data set has {}: an unfinished shard?", kMerge, scans.size(), expected));
  return dataset_report(shards.front()["header"], scans);
}

}  // namespace pcdist::evaluate

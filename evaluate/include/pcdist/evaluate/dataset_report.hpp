#pragma once
/// @file dataset_report.hpp
/// The reports of a data-set evaluation, which merge_evaluation_shards rebuilds from shards: the data-set
/// JSON and the Markdown table (one row per scan or patch, the mean and its 95 % bootstrap interval).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pcdist/evaluate/dataset_summary.hpp"

namespace pcdist::evaluate {

/// A data set's result without its scans: {"method", "prediction_dir", "truth_dir", "low_dir",
/// "bootstrap", "seed", "conventions"} (what the scores and their interval depend on; a shard carries it).
nlohmann::json dataset_header(const std::string& method, const std::string& prediction_dir, const std::string& truth_dir,
                              const std::string& low_dir, int bootstrap, std::uint64_t seed, const nlohmann::json& conventions);

/// The data-set JSON: the header's method, folders and
/// conventions, "count", "mean", "ci95" (summarize_scans with the header's bootstrap and seed),
/// "interval" and "scans" (in the given order: by name). No provenance.
nlohmann::json dataset_report(const nlohmann::json& header, const std::vector<nlohmann::json>& scans);

/// Markdown table of `rows` (each with a "name") over the columns of the taus in conventions "tau_m",
/// with "mean of N" and "95 % interval" rows when `summary` is given.
std::string evaluation_table(const std::vector<nlohmann::json>& rows, const std::optional<DatasetSummary>& summary,
                             const std::vector<double>& taus);

/// evaluation_table of a dataset_report: its scans, mean and interval.
std::string dataset_table(const nlohmann::json& report);

/// The per-scan CSV of a data set: a header line "scan,COLUMN,...", then one row per scan (in the given
/// order): its name, then each column's value. The columns are the numbers summarize_scans averages (the
/// first scan's shape, arrays and strings left out), in the JSON's key order, each named by its JSON
/// pointer without the leading "/" ("cd", "fscore/0.1/f"). Values are written in the shortest form that
/// reads back exactly; a null or missing value is an empty field. A name holding a comma or a quote is quoted.
std::string scans_csv(const std::vector<nlohmann::json>& scans);

/// "-" for null, else 4 significant digits.
std::string table_number(const nlohmann::json& value);

}  // namespace pcdist::evaluate

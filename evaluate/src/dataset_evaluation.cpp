#include "pcdist/evaluate/dataset_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "pcdist/evaluate/dataset_summary.hpp"
#include "pcdist/evaluate/patch_regions.hpp"
#include "pcdist/evaluate/ring_split.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/range_projection.hpp"
#include "pcdist/lidar/rings.hpp"

namespace pcdist::evaluate {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kPair = "pcdist::evaluate::pair_dataset_files";

bool is_point_file(const fs::path& p) {
  try {
    (void)lidar::format_from_path(p);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

/// stem -> path of the point files of a folder. @throws std::invalid_argument for a missing folder or two files of one stem.
std::map<std::string, std::string> point_files_by_stem(const std::string& dir, const char* what) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw std::invalid_argument(fmt::format("{}: {} {}: not a folder", kPair, what, dir));
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file() || !is_point_file(e.path())) continue;
    const auto stem = e.path().stem().string();
    if (out.contains(stem))
      throw std::invalid_argument(
          fmt::format("{}: {} {}: two point files named {} ({} and {})", kPair, what, dir, stem, out[stem], e.path().string()));
    out[stem] = e.path().string();
  }
  return out;
}

}  // namespace

void validate_dataset_options(const DatasetOptions& o) {
  constexpr const char* fn = "pcdist::evaluate::validate_dataset_options";
  try {
    (void)lidar::parse_ring_source(o.rings);
    (void)lidar::parse_keep_rings(o.keep);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: {}", fn, e.what()));
  }
  if (o.factor != 2 && o.factor != 4 && o.factor != 8)
    throw std::invalid_argument(fmt::format("{}: factor must be 2, 4 or 8, got {}", fn, o.factor));
  if (o.patches < 0) throw std::invalid_argument(fmt::format("{}: patches must be >= 0, got {}", fn, o.patches));
  if (o.patch_points < 1) throw std::invalid_argument(fmt::format("{}: patch_points must be >= 1, got {}", fn, o.patch_points));
  if (o.margin_m && (!(*o.margin_m >= 0.0) || !std::isfinite(*o.margin_m)))
    throw std::invalid_argument(fmt::format("{}: margin_m must be finite and >= 0, got {}", fn, *o.margin_m));
  if (o.bootstrap < 1) throw std::invalid_argument(fmt::format("{}: bootstrap must be >= 1, got {}", fn, o.bootstrap));
  if (o.scoring.taus.empty()) throw std::invalid_argument(fmt::format("{}: scoring.taus is empty", fn));
}

double patch_margin(const DatasetOptions& o) {
  return o.margin_m ? *o.margin_m : *std::max_element(o.scoring.taus.begin(), o.scoring.taus.end());
}

DatasetFiles pair_dataset_files(const std::string& prediction_dir, const std::string& truth_dir, const std::string& low_dir) {
  const auto predictions = point_files_by_stem(prediction_dir, "prediction folder");
  const auto truths = point_files_by_stem(truth_dir, "ground-truth folder");
  const auto lows = low_dir.empty() ? std::map<std::string, std::string>{} : point_files_by_stem(low_dir, "low-resolution folder");
  if (predictions.empty()) throw std::invalid_argument(fmt::format("{}: prediction folder {}: no point files", kPair, prediction_dir));
  DatasetFiles out;
  for (const auto& [stem, path] : predictions) {
    const auto t = truths.find(stem);
    if (t == truths.end())
      throw std::invalid_argument(fmt::format("{}: ground-truth folder {}: no ground truth named {} for {}", kPair, truth_dir, stem, path));
    ScanFiles f{stem, path, t->second, ""};
    if (!low_dir.empty()) {
      const auto l = lows.find(stem);
      if (l == lows.end())
        throw std::invalid_argument(
            fmt::format("{}: low-resolution folder {}: no low-resolution scan named {} for {}", kPair, low_dir, stem, path));
      f.low = l->second;
    }
    out.scans.push_back(std::move(f));
  }
  out.unpaired_truths = truths.size() - out.scans.size();
  return out;
}

json evaluate_scan_files(const ScanFiles& f, const DatasetOptions& a) {
  const EvaluationOptions& o = a.scoring;
  const auto prediction = lidar::read_cloud(f.prediction, a.read);
  const auto truth_file = lidar::read_point_file(f.truth, a.read);
  const auto truth_ring = lidar::assign_rings(truth_file, lidar::parse_ring_source(a.rings)).ring;
  const auto split = f.low.empty() ? split_by_parity(truth_ring, lidar::parse_keep_rings(a.keep), a.factor)
                                   : split_by_low(truth_file.points, truth_ring, lidar::read_cloud(f.low, a.read));
  json result;
  if (a.patches == 0) {
    result = to_json(evaluate_scan(prediction, truth_file.points, truth_ring, split, o));
  } else {
    const auto regions = patch_regions(prediction, truth_file.points, split, a.patches, a.patch_points, patch_margin(a), o.seed);
    std::vector<json> per_patch;
    for (const auto& r : regions) {
      auto j = to_json(evaluate_scan(prediction, truth_file.points, truth_ring, split, o, {&r.prediction_scored, &r.truth_scored}));
      j["centre"] = {r.centre.x(), r.centre.y(), r.centre.z()};
      j["radius_m"] = r.radius_m;
      per_patch.push_back(std::move(j));
    }
    const auto summary = summarize_scans(per_patch, a.bootstrap, o.seed);
    result = summary.mean;
    result["patches"] = per_patch;
    result["patches_ci95"] = summary.ci95;
  }
  result["name"] = f.name;
  result["files"] = {{"prediction", f.prediction}, {"truth", f.truth}, {"low", f.low.empty() ? json(nullptr) : json(f.low)}};
  result["points_in_files"] = {{"prediction", prediction.rows()}, {"truth", truth_file.points.rows()}};
  result["ring_split"] = split.method;
  return result;
}

json dataset_conventions(const DatasetOptions& a, bool from_low) {
  const std::string masking =
      a.patches == 0 ? std::string("nothing: whole scans")
                     : fmt::format("patch protocol: {} patches per scan of {} ground-truth points around seeded kept-ring "
                                   "centres; scored: points closer than R - {} m to the centre (R = patch radius), "
                                   "neighbours searched among all points",
                                   a.patches, a.patch_points, patch_margin(a));
  const std::string split_method =
      from_low ? "from the low-resolution input: a ground-truth ring is kept when at least half its points are in the input"
               : a.factor == 2
                     ? fmt::format("ring-id parity: the {} ring ids of the ground truth are kept (as pcdist decimate --keep {})", a.keep,
                                   a.keep)
                     : fmt::format("ring id mod {}: the ground truth's rings r with r mod {} = {} are kept (as pcdist decimate --keep {} "
                                   "--factor {})", a.factor, a.factor, a.keep == "even" ? 0 : 1, a.keep, a.factor);
  return conventions(a.scoring, split_method, masking);
}

json scoring_settings(const DatasetOptions& a) {
  json s = {{"keep", a.keep},
          {"rings", a.rings},
          {"tau", fmt::format("{}", fmt::join(a.scoring.taus, ","))},
          {"voxel", a.scoring.voxel_m},
          {"patches", a.patches},
          {"patch_points", a.patch_points},
          {"margin", a.margin_m ? json(*a.margin_m) : json(nullptr)},
          {"emd_points", a.scoring.emd_points},
          {"projections", a.scoring.swd_projections},
          {"seed", a.scoring.seed}};
  // settings added since journals were first written: present only when not the default, so older journals still match
  if (a.factor != 2) s["factor"] = a.factor;
  if (a.read.bin_fields != 4) s["fields"] = a.read.bin_fields;
  if (a.read.ring_field >= 0) s["ring_field"] = a.read.ring_field;
  if (a.read.range_image) s["range_image"] = a.read.range_image->beams.name;
  if (a.scoring.range_max_m > 0.0) s["range_max"] = a.scoring.range_max_m;
  return s;
}

std::vector<ScanFiles> shard_scans(const DatasetRun& run) {
  if (run.shard) validate_shard(*run.shard);
  std::vector<ScanFiles> out;
  for (std::size_t k = 0; k < run.scans.size(); ++k)
    if (!run.shard || run.shard->owns(k)) out.push_back(run.scans[k]);
  return out;
}

json journal_header(const DatasetRun& run) {
  std::vector<std::string> names;
  for (const auto& f : shard_scans(run)) names.push_back(f.name + " " + f.prediction + " " + f.truth + " " + f.low);
  return {{"header", run.header},
          {"settings", scoring_settings(run.options)},
          {"shard", run.shard ? run.shard->to_json() : json(nullptr)},
          {"scans", names}};
}

std::vector<json> evaluate_dataset_scans(const DatasetRun& run, ResultJournal* journal, const ScanScoredCallback& on_scan) {
  const auto files = shard_scans(run);
  std::vector<json> scans;
  for (std::size_t k = 0; k < files.size(); ++k) {
    if (journal && journal->finished().contains(files[k].name)) {
      scans.push_back(journal->finished().at(files[k].name));
      continue;
    }
    scans.push_back(evaluate_scan_files(files[k], run.options));
    if (journal) journal->append(scans.back());
    if (on_scan) on_scan(k + 1, files.size(), files[k], scans.back());
  }
  return scans;
}

json shard_result(const DatasetRun& run, const std::vector<json>& scans) {
  if (!run.shard) throw std::invalid_argument("pcdist::evaluate::shard_result: the run has no shard");
  return {{"kind", kEvaluateShardKind},
          {"shard", run.shard->to_json()},
          {"data_set_scans", run.scans.size()},
          {"header", run.header},
          {"settings", scoring_settings(run.options)},
          {"scans", scans}};
}

}  // namespace pcdist::evaluate

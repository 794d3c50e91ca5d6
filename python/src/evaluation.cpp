// pcdist._pcdist.evaluate_scan_files / evaluate_dataset / merge_shards: pcdist::evaluate's scoring of
// upsampled scans, one pair of files or a data set of them, sharded and merged as `pcdist evaluate` and
// `pcdist merge` do (python/pcdist/evaluation.py is the API). Results cross as JSON text.
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <pybind11/stl.h>

#include "binding.hpp"
#include "pcdist/evaluate/dataset_evaluation.hpp"
#include "pcdist/evaluate/dataset_report.hpp"
#include "pcdist/evaluate/shards.hpp"
#include "pcdist/provenance.hpp"

namespace pcdist::python {
namespace {

using nlohmann::json;

/// The data-set options from the Python keywords (pcdist.evaluation passes every one).
evaluate::DatasetOptions dataset_options(const std::vector<double>& taus, double voxel, int patches,
                                         long patch_points, std::optional<double> margin, long emd_points,
                                         int projections, std::uint64_t seed, int bootstrap, const std::string& rings,
                                         const std::string& keep) {
  evaluate::DatasetOptions o;
  o.scoring.taus = taus;
  o.scoring.voxel_m = voxel;
  o.scoring.emd_points = emd_points;
  o.scoring.swd_projections = projections;
  o.scoring.seed = seed;
  o.rings = rings;
  o.keep = keep;
  o.patches = patches;
  o.patch_points = patch_points;
  o.margin_m = margin;
  o.bootstrap = bootstrap;
  evaluate::validate_dataset_options(o);
  return o;
}

/// f(), with a file error (std::runtime_error: unreadable, malformed) raised as ValueError, as bad arrays are.
template <class F>
auto files_as_value_errors(F f) {
  try {
    return f();
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(e.what());
  }
}

}  // namespace

void register_evaluation(py::module_& m) {
  m.def(
      "evaluate_scan_files",
      [](const std::string& prediction, const std::string& truth, const std::string& low, const std::vector<double>& taus,
         double voxel, int patches, long patch_points, std::optional<double> margin, long emd_points, int projections,
         std::uint64_t seed, int bootstrap, const std::string& rings, const std::string& keep, const std::string& method) {
        const auto o = dataset_options(taus, voxel, patches, patch_points, margin, emd_points, projections, seed, bootstrap,
                                       rings, keep);
        json out;
        {
          py::gil_scoped_release release;
          const evaluate::ScanFiles files{std::filesystem::path(prediction).stem().string(), prediction, truth, low};
          out = files_as_value_errors([&] { return evaluate::evaluate_scan_files(files, o); });
        }
        if (!method.empty()) out["method"] = method;
        out["conventions"] = evaluate::dataset_conventions(o, !low.empty());
        out["provenance"] = provenance(seed);
        return out.dump();
      });
  m.def(
      "evaluate_dataset",
      [](const std::string& prediction_dir, const std::string& truth_dir, const std::string& low_dir,
         std::optional<std::pair<int, int>> shard, const std::vector<double>& taus, double voxel, int patches,
         long patch_points, std::optional<double> margin, long emd_points, int projections, std::uint64_t seed,
         int bootstrap, const std::string& rings, const std::string& keep, const std::string& method) {
        evaluate::DatasetRun run;
        run.options = dataset_options(taus, voxel, patches, patch_points, margin, emd_points, projections, seed, bootstrap,
                                      rings, keep);
        run.scans = files_as_value_errors([&] { return evaluate::pair_dataset_files(prediction_dir, truth_dir, low_dir).scans; });
        if (shard) run.shard = evaluate::Shard{shard->first, shard->second};
        if (run.shard) evaluate::validate_shard(*run.shard);
        const std::string name = method.empty() ? std::filesystem::path(prediction_dir).filename().string() : method;
        run.header = evaluate::dataset_header(name, prediction_dir, truth_dir, low_dir, bootstrap, seed,
                                              evaluate::dataset_conventions(run.options, !low_dir.empty()));
        json out;
        {
          py::gil_scoped_release release;
          const std::vector<json> scans = files_as_value_errors([&] { return evaluate::evaluate_dataset_scans(run); });
          out = run.shard ? evaluate::shard_result(run, scans) : evaluate::dataset_report(run.header, scans);
        }
        out["provenance"] = provenance(seed);
        return out.dump();
      });
  m.def("merge_evaluation_shards", [](const std::vector<std::string>& shards, const std::vector<std::string>& names) {
    std::vector<json> parsed;
    for (std::size_t i = 0; i < shards.size(); ++i) {
      parsed.push_back(json::parse(shards[i]));
      evaluate::check_evaluation_shard_keys(parsed.back(), names[i]);
    }
    evaluate::check_shard_partition(parsed, names);
    json out = evaluate::merge_evaluation_shards(parsed, names);
    out["provenance"] = provenance(parsed.front()["header"]["seed"].get<std::uint64_t>());
    return out.dump();
  });
}

}  // namespace pcdist::python

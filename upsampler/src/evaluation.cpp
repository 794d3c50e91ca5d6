#include "pcdist/upsampler/evaluation.hpp"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "pcdist/evaluate/precision_recall.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "pcdist/upsampler/baseline_losses.hpp"
#include "pcdist/metrics/metric_spec.hpp"
#include "pcdist/upsampler/input_normalizer.hpp"
#include "pcdist/upsampler/open_upsampler.hpp"
#include "pcdist/upsampler/ring_baseline_upsampler.hpp"
#include "pcdist/upsampler/runtime.hpp"

namespace pcdist::upsampler {

namespace {
struct LineRecall {
  double f = 0, dropped = 0, kept = 0;
};

/// F-score and the recalls of the target's kept rows (0 .. n_kept-1) and dropped rows at tau, brute force.
LineRecall fscore_and_line_recall(const Cloud& pred, const Cloud& target, Eigen::Index n_kept, double tau) {
  std::vector<double> p2t(static_cast<std::size_t>(pred.rows()), std::numeric_limits<double>::infinity());
  std::vector<double> t2p(static_cast<std::size_t>(target.rows()), std::numeric_limits<double>::infinity());
  for (Eigen::Index i = 0; i < pred.rows(); ++i)
    for (Eigen::Index j = 0; j < target.rows(); ++j) {
      const double d = (pred.row(i) - target.row(j)).cast<double>().squaredNorm();
      p2t[static_cast<std::size_t>(i)] = std::min(p2t[static_cast<std::size_t>(i)], d);
      t2p[static_cast<std::size_t>(j)] = std::min(t2p[static_cast<std::size_t>(j)], d);
    }
  std::vector<char> dropped(static_cast<std::size_t>(target.rows()), 0), kept(static_cast<std::size_t>(target.rows()), 1);
  for (Eigen::Index j = n_kept; j < target.rows(); ++j) dropped[static_cast<std::size_t>(j)] = 1, kept[static_cast<std::size_t>(j)] = 0;
  return {evaluate::precision_recall(p2t, t2p, tau).f, evaluate::fraction_within(t2p, tau, &dropped).value_or(0.0),
          evaluate::fraction_within(t2p, tau, &kept).value_or(0.0)};
}
}  // namespace

PatchScores score_patch(const Cloud& pred, const Cloud& target, const Eigen::Vector3d& centre, double scale,
                        const BeamLines* beams) {
  PatchScores s;
  // the reported metrics at their spec defaults (swd: 100 directions, seed 0)
  auto value = [&](const char* name) { return metrics::find_metric(name).evaluate(pred, target).value; };
  s.cd = value("cd");
  s.hd = value("hd");
  s.emd = value("emd");
  s.swd = value("swd");
  s.cd_m = s.cd * scale * scale;
  s.hd_m = s.hd * scale;
  s.emd_m = s.emd * scale;
  s.swd_m = s.swd * scale;
  const InputNormalizer normalizer{centre, scale};
  const auto lines = fscore_and_line_recall(normalizer.invert(pred), normalizer.invert(target), target.rows() / 2, 0.1);
  s.f_01 = lines.f, s.kept_recall_01 = lines.kept, s.dropped_recall_01 = lines.dropped;
  auto as_tensor = [](const Cloud& c) {
    return torch::from_blob(const_cast<float*>(c.data()), {1, c.rows(), 3}, torch::kFloat);
  };
  s.uniform = uniform_loss(as_tensor(pred)).item<double>();
  s.uniform_target = uniform_loss(as_tensor(target)).item<double>();
  if (beams) {
    const auto f = scanline_fidelity(normalizer.invert(pred), *beams);
    s.fidelity = f.mean;
    s.off_line = f.off_line;
    s.coverage = coverage(pred, target);
  }
  return s;
}

namespace {
nlohmann::json to_json(const PatchScores& s) {
  return {{"cd", s.cd},         {"hd", s.hd},         {"emd", s.emd},           {"swd", s.swd},
          {"cd_m2", s.cd_m},    {"hd_m", s.hd_m},     {"emd_m", s.emd_m},       {"swd_m", s.swd_m},
          {"fidelity", s.fidelity}, {"off_line", s.off_line}, {"coverage", s.coverage},
          {"f_0.1", s.f_01}, {"kept_recall_0.1", s.kept_recall_01}, {"dropped_recall_0.1", s.dropped_recall_01},
          {"uniform", s.uniform}, {"uniform_target", s.uniform_target}};
}

void dump(const std::string& dir, const std::string& name, const Cloud& metres) {
  std::filesystem::create_directories(dir);
  lidar::PointFile f;
  f.points = metres;
  lidar::write_point_file(std::filesystem::path(dir) / (name + ".xyz"), f);
}

InputNormalizer normalizer(const PatchPair& p) { return {p.centre, p.scale}; }
}  // namespace

nlohmann::json evaluate_model(const EvalOptions& o) {
  set_threads(o.threads);
  if (o.split != "val" && o.split != "train" && o.split != "all")
    throw std::invalid_argument(fmt::format("evaluate_model: split must be val, train or all, got '{}'", o.split));
  if (!o.baseline && o.model.empty()) throw std::invalid_argument("evaluate_model: model (MODEL.pt) is required unless baseline");
  lidar::RingUpsampleOptions duplicate;
  duplicate.method = lidar::UpsampleMethod::duplicate;
  const std::unique_ptr<ScanUpsampler> model =
      o.baseline ? std::make_unique<RingBaselineUpsampler>(duplicate) : open_upsampler(o.model);
  const UpsamplerInfo info = model->info();
  if (!o.baseline && !o.expect_config.empty() && info.config != o.expect_config)
    throw std::runtime_error(fmt::format("{}: model of configuration '{}', expected '{}'", o.model, info.config, o.expect_config));
  if (!info.upsamples_pairs)
    throw std::invalid_argument(fmt::format("evaluate_model: {} upsamples whole scans only, not the n-point patches it scores",
                                            info.name));
  const std::int64_t n = info.patch_points > 0 ? info.patch_points : o.baseline_points;
  const int per_scan = o.patches_per_scan > 0 ? o.patches_per_scan : info.val_patches_per_scan > 0 ? info.val_patches_per_scan : 8;
  const ScanSplit split = load_scans(o.data, o.split == "val"     ? SplitsToLoad::validation
                                             : o.split == "train" ? SplitsToLoad::train
                                                                  : SplitsToLoad::both);
  std::vector<ScanData> scans;
  if (o.split != "val") scans.insert(scans.end(), split.train.begin(), split.train.end());
  if (o.split != "train") scans.insert(scans.end(), split.val.begin(), split.val.end());
  const auto pairs = make_pairs(scans, n, per_scan, o.seed);
  std::vector<BeamLines> beams;
  for (const auto& s : scans) beams.push_back(beam_lines_from_scan(s.points, s.ring));

  nlohmann::json per_patch = nlohmann::json::array();
  PatchScores sum;
  torch::NoGradGuard no_grad;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto& p = pairs[i];
    const Cloud pred = model->upsample_pair(pairs, i);
    const auto s = score_patch(pred, p.target, p.centre, p.scale, &beams[static_cast<std::size_t>(p.scan)]);
    auto j = to_json(s);
    j["scan"] = scans[static_cast<std::size_t>(p.scan)].name;
    j["scale_m"] = p.scale;
    per_patch.push_back(j);
    sum.cd += s.cd, sum.hd += s.hd, sum.emd += s.emd, sum.swd += s.swd;
    sum.cd_m += s.cd_m, sum.hd_m += s.hd_m, sum.emd_m += s.emd_m, sum.swd_m += s.swd_m;
    sum.fidelity += s.fidelity, sum.off_line += s.off_line, sum.coverage += s.coverage;
    sum.f_01 += s.f_01, sum.kept_recall_01 += s.kept_recall_01, sum.dropped_recall_01 += s.dropped_recall_01;
    sum.uniform += s.uniform, sum.uniform_target += s.uniform_target;
    if (!o.dump_dir.empty() && static_cast<int>(i) == o.dump_patch) {
      dump(o.dump_dir, "input", p.input_points);
      dump(o.dump_dir, "output", normalizer(p).invert(pred));
      dump(o.dump_dir, "target", normalizer(p).invert(p.target));
    }
  }
  const double k = static_cast<double>(pairs.size());
  PatchScores mean{sum.cd / k,       sum.hd / k,       sum.emd / k,      sum.swd / k,      sum.cd_m / k,  sum.hd_m / k,
                   sum.emd_m / k,    sum.swd_m / k,    sum.fidelity / k, sum.off_line / k, sum.coverage / k,
                   sum.f_01 / k,     sum.kept_recall_01 / k, sum.dropped_recall_01 / k, sum.uniform / k, sum.uniform_target / k};
  // the ground truth's own fidelity (how well the fitted beams describe the real points)
  double gt_fidelity = 0;
  for (const auto& p : pairs)
    gt_fidelity += scanline_fidelity(normalizer(p).invert(p.target), beams[static_cast<std::size_t>(p.scan)]).mean;
  nlohmann::json out;
  out["model"] = info.name;
  out["loss"] = info.loss;
  out["config"] = info.config;
  out["epochs"] = info.epochs;
  out["data"] = o.data.describe();
  out["split"] = o.split;
  out["splits"] = {{"file_hash", split.splits_hash}, {"train", o.data.train_split}, {"validation", o.data.val_split}};
  out["scans"] = nlohmann::json::array();
  for (const auto& s : scans) out["scans"].push_back(s.name);
  out["patches"] = pairs.size();
  out["points_in"] = n;
  out["points_out"] = 2 * n;
  out["overall"] = to_json(mean);
  out["ground_truth_fidelity"] = gt_fidelity / k;
  out["per_patch"] = per_patch;
  out["definitions"] = {
      {"normalised", "patch coordinates (p - c) / scale_m, c and scale_m the centroid and radius of the patch's input "
                     "points (the target never enters); metres = normalised * scale_m"},
      {"cd", "mean_x min_y d^2 + mean_y min_x d^2, normalised patch (cd_m2: m^2)"},
      {"hd", "symmetric Hausdorff, not squared"},
      {"emd", "auction EMD, Euclidean, (1/n) sum d(x_i, y_phi(i))"},
      {"swd", "sliced W1, L = 100, seed 0"},
      {"fidelity", "mean over output points of min(1, angular distance to the nearest fitted beam cone / local beam "
                   "spacing): 0 on scan lines, 0.25 uniform, 0.5 half-way (lower is better)"},
      {"off_line", "fraction of output points more than 0.25 beam spacings from every scan line"},
      {"coverage", "fraction of target points with an output point within the target's median nearest-neighbour "
                   "spacing (higher is better)"},
      {"f_0.1", "F-score at 0.1 m (metres)"},
      {"kept_recall_0.1", "fraction of the target's kept-ring points with an output point within 0.1 m"},
      {"dropped_recall_0.1", "fraction of the target's dropped-ring points with an output point within 0.1 m"},
      {"uniform", "PU-GAN's uniform term of the output (normalised; uniform_target: of the target), lower = more uniform"}};
  return out;
}

}  // namespace pcdist::upsampler

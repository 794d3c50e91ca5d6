#include "pcdist/evaluate/scan_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "pcdist/evaluate/nearest_ring.hpp"
#include "pcdist/lidar/ring_fit.hpp"
#include "pcdist/metrics/auction_emd.hpp"
#include "pcdist/metrics/nearest_neighbors.hpp"
#include "pcdist/metrics/sliced_wasserstein.hpp"
#include "pcdist/metrics/subsample.hpp"
#include "pcdist/metrics/validation.hpp"

namespace pcdist::evaluate {
namespace {

constexpr const char* kFunction = "pcdist::evaluate::evaluate_scan";

bool is_scored(const std::vector<char>* select, Eigen::Index i) { return !select || (*select)[static_cast<std::size_t>(i)]; }

template <class T>
std::vector<T> scored_values(const std::vector<T>& v, const std::vector<char>* select) {
  if (!select) return v;
  std::vector<T> out;
  for (std::size_t i = 0; i < v.size(); ++i)
    if ((*select)[i]) out.push_back(v[i]);
  return out;
}

void validate(const Cloud& prediction, const Cloud& truth, const std::vector<int>& truth_ring, const RingSplit& split,
              const EvaluationOptions& o, const ScoredPoints& scored) {
  metrics::require_valid_cloud(prediction, kFunction, "prediction");
  metrics::require_valid_cloud(truth, kFunction, "truth");
  if (truth_ring.size() != static_cast<std::size_t>(truth.rows()))
    throw std::invalid_argument(fmt::format("{}: {} ring ids for {} ground-truth points", kFunction, truth_ring.size(), truth.rows()));
  if (split.point_dropped.size() != truth_ring.size())
    throw std::invalid_argument(fmt::format("{}: the ring split covers {} points, the ground truth has {}", kFunction,
                                            split.point_dropped.size(), truth.rows()));
  if (o.taus.empty()) throw std::invalid_argument(fmt::format("{}: no tau given", kFunction));
  for (double t : o.taus)
    if (!(t > 0.0) || !std::isfinite(t)) throw std::invalid_argument(fmt::format("{}: tau must be finite and > 0, got {}", kFunction, t));
  if (!(o.range_max_m >= 0.0) || !std::isfinite(o.range_max_m))
    throw std::invalid_argument(fmt::format("{}: range_max_m must be finite and >= 0, got {}", kFunction, o.range_max_m));
  if (o.emd_points < 0)
    throw std::invalid_argument(fmt::format("{}: emd_points must be >= 0 (0: full size), got {}", kFunction, o.emd_points));
  if (o.swd_projections < 1)
    throw std::invalid_argument(fmt::format("{}: swd_projections must be >= 1, got {}", kFunction, o.swd_projections));
  if (scored.prediction && scored.prediction->size() != static_cast<std::size_t>(prediction.rows()))
    throw std::invalid_argument(fmt::format("{}: prediction selection has the wrong size", kFunction));
  if (scored.truth && scored.truth->size() != static_cast<std::size_t>(truth.rows()))
    throw std::invalid_argument(fmt::format("{}: truth selection has the wrong size", kFunction));
}

}  // namespace

Cloud scored_rows(const Cloud& c, const std::vector<char>* select) {
  if (!select) return c;
  Eigen::Index n = 0;
  for (char s : *select) n += s ? 1 : 0;
  Cloud out(n, 3);
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < c.rows(); ++i)
    if ((*select)[static_cast<std::size_t>(i)]) out.row(k++) = c.row(i);
  return out;
}

Cloud equal_size_sample(const Cloud& cloud, Eigen::Index n, std::uint64_t seed) {
  return cloud.rows() > n ? metrics::subsample(cloud, n, seed) : cloud;
}

std::string tau_key(double tau) { return fmt::format("{}", tau); }

ScanEvaluation evaluate_scan(const Cloud& prediction, const Cloud& truth, const std::vector<int>& truth_ring,
                             const RingSplit& split, const EvaluationOptions& o, const ScoredPoints& scored) {
  validate(prediction, truth, truth_ring, split, o, scored);
  ScanEvaluation e;
  const auto nn = metrics::bidirectional_nearest_neighbors(prediction, truth);
  const auto& p2t = nn.x_to_y.squared_distance;
  const auto& t2p = nn.y_to_x.squared_distance;

  // distances
  double sum_p = 0.0, sum_t = 0.0, max_p = 0.0, max_t = 0.0;
  for (Eigen::Index i = 0; i < prediction.rows(); ++i)
    if (is_scored(scored.prediction, i)) ++e.prediction_points, sum_p += p2t[static_cast<std::size_t>(i)], max_p = std::max(max_p, p2t[static_cast<std::size_t>(i)]);
  for (Eigen::Index j = 0; j < truth.rows(); ++j)
    if (is_scored(scored.truth, j)) ++e.truth_points, sum_t += t2p[static_cast<std::size_t>(j)], max_t = std::max(max_t, t2p[static_cast<std::size_t>(j)]);
  if (e.prediction_points == 0 || e.truth_points == 0)
    throw std::invalid_argument(fmt::format("{}: no scored point in the prediction or the ground truth", kFunction));
  e.cd = sum_p / static_cast<double>(e.prediction_points) + sum_t / static_cast<double>(e.truth_points);
  e.hd = std::sqrt(std::max(max_p, max_t));

  const Cloud p_scored = scored_rows(prediction, scored.prediction);
  const Cloud t_scored = scored_rows(truth, scored.truth);
  e.emd_points = std::min(p_scored.rows(), t_scored.rows());
  if (o.emd_points > 0) e.emd_points = std::min(e.emd_points, o.emd_points);
  const auto emd = metrics::auction_emd(equal_size_sample(p_scored, e.emd_points, o.seed),
                                        equal_size_sample(t_scored, e.emd_points, o.seed));
  e.emd = emd.value;
  e.emd_gap_bound = emd.gap_bound;
  metrics::SlicedWassersteinOptions swd;
  swd.projections = o.swd_projections;
  swd.seed = o.seed;
  e.swd = metrics::sliced_wasserstein(p_scored, t_scored, swd).value;

  // F-score and ring recall
  std::vector<char> dropped_select(truth_ring.size()), kept_select(truth_ring.size());
  for (std::size_t j = 0; j < truth_ring.size(); ++j) {
    const bool s = is_scored(scored.truth, static_cast<Eigen::Index>(j));
    dropped_select[j] = s && split.point_dropped[j];
    kept_select[j] = s && !split.point_dropped[j];
    e.dropped_points += dropped_select[j] ? 1 : 0;
    e.kept_points += kept_select[j] ? 1 : 0;
  }
  e.taus = o.taus;
  for (double tau : o.taus) {
    e.fscore.push_back(precision_recall(p2t, t2p, tau, scored.prediction, scored.truth));
    e.dropped_recall.push_back(fraction_within(t2p, tau, &dropped_select));
    e.kept_recall.push_back(fraction_within(t2p, tau, &kept_select));
  }

  // rings: the prediction's points go to the nearest ground-truth line
  const auto fits = lidar::fit_ring_ids(truth, truth_ring, lidar::RingNumbering::by_id).fits;
  const auto prediction_ring = nearest_rings(prediction, fits);
  const auto rings = fits.size();
  e.truth_per_ring.assign(rings, 0);
  e.prediction_per_ring.assign(rings, 0);
  for (std::size_t j = 0; j < truth_ring.size(); ++j)
    if (is_scored(scored.truth, static_cast<Eigen::Index>(j))) ++e.truth_per_ring[static_cast<std::size_t>(truth_ring[j])];
  for (std::size_t i = 0; i < prediction_ring.size(); ++i)
    if (is_scored(scored.prediction, static_cast<Eigen::Index>(i))) ++e.prediction_per_ring[static_cast<std::size_t>(prediction_ring[i])];
  double kept_p = 0, kept_t = 0, dropped_p = 0, dropped_t = 0;
  for (std::size_t r = 0; r < rings; ++r) {
    const bool kept = r < split.ring_kept.size() && split.ring_kept[r];
    if (e.truth_per_ring[r] > 0) (kept ? e.kept_rings : e.dropped_rings) += 1;
    (kept ? kept_p : dropped_p) += static_cast<double>(e.prediction_per_ring[r]);
    (kept ? kept_t : dropped_t) += static_cast<double>(e.truth_per_ring[r]);
  }
  e.kept_ring_balance = kept_t > 0 ? kept_p / kept_t : 0.0;
  e.dropped_ring_balance = dropped_t > 0 ? dropped_p / dropped_t : 0.0;

  // range image
  lidar::RangeImageOptions image = o.range_image;
  image.height = std::max(image.height, static_cast<int>(rings));
  std::vector<char> row_dropped(rings);
  for (std::size_t r = 0; r < rings; ++r) row_dropped[r] = !(r < split.ring_kept.size() && split.ring_kept[r]);
  e.range = compare_range_images(p_scored, scored_values(prediction_ring, scored.prediction), t_scored,
                                 scored_values(truth_ring, scored.truth), row_dropped, image, o.range_max_m);
  e.voxel = voxel_overlap(prediction, truth, o.voxel_m, scored.prediction, scored.truth);

  // scan-line fidelity against the ground truth's beam cones
  std::optional<BeamLines> beams;
  try {
    beams = beam_lines_from_scan(truth, truth_ring);
  } catch (const std::runtime_error&) {  // fewer than 2 fittable rings: no fidelity
  }
  if (beams) {
    std::vector<Eigen::Index> rows_all, rows_dropped;
    for (std::size_t i = 0; i < prediction_ring.size(); ++i) {
      if (!is_scored(scored.prediction, static_cast<Eigen::Index>(i))) continue;
      rows_all.push_back(static_cast<Eigen::Index>(i));
      const auto r = static_cast<std::size_t>(prediction_ring[i]);
      if (!(r < split.ring_kept.size() && split.ring_kept[r])) rows_dropped.push_back(static_cast<Eigen::Index>(i));
    }
    const auto fidelity_of = [&](const std::vector<Eigen::Index>& rows) -> std::optional<FidelityResult> {
      if (rows.empty()) return std::nullopt;
      Cloud c(static_cast<Eigen::Index>(rows.size()), 3);
      for (std::size_t k = 0; k < rows.size(); ++k) c.row(static_cast<Eigen::Index>(k)) = prediction.row(rows[k]);
      return scanline_fidelity(c, *beams);
    };
    e.fidelity = fidelity_of(rows_all);
    e.dropped_fidelity = fidelity_of(rows_dropped);
  }
  return e;
}

namespace {
nlohmann::json fidelity_json(const std::optional<FidelityResult>& f) {
  if (!f) return nullptr;
  return {{"mean", f->mean}, {"off_line", f->off_line}};
}
}  // namespace

nlohmann::json to_json(const ScanEvaluation& e) {
  using nlohmann::json;
  auto optional = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  json fscore = json::object(), dropped = json::object(), kept = json::object();
  for (std::size_t k = 0; k < e.taus.size(); ++k) {
    const auto key = tau_key(e.taus[k]);
    fscore[key] = {{"precision", e.fscore[k].precision}, {"recall", e.fscore[k].recall}, {"f", e.fscore[k].f}};
    dropped[key] = optional(e.dropped_recall[k]);
    kept[key] = optional(e.kept_recall[k]);
  }
  json per_ring = json::array();
  for (std::size_t r = 0; r < e.truth_per_ring.size(); ++r) {
    if (e.truth_per_ring[r] == 0 && e.prediction_per_ring[r] == 0) continue;
    per_ring.push_back({{"ring", r}, {"truth", e.truth_per_ring[r]}, {"prediction", e.prediction_per_ring[r]}});
  }
  return {{"points", {{"prediction", e.prediction_points}, {"truth", e.truth_points}}},
          {"cd", e.cd},
          {"hd", e.hd},
          {"emd", e.emd},
          {"emd_points", e.emd_points},
          {"emd_gap_bound", e.emd_gap_bound},
          {"swd", e.swd},
          {"fscore", fscore},
          {"dropped_rings", {{"recall", dropped}, {"rings", e.dropped_rings}, {"points", e.dropped_points}}},
          {"kept_rings", {{"recall", kept}, {"rings", e.kept_rings}, {"points", e.kept_points}}},
          {"range_mae", e.range.mae_m},
          {"range_mae_all_pixels", e.range.all_pixels_mae_m},
          {"range_image",
           {{"height", e.range.height},
            {"width", e.range.width},
            {"cells_both", e.range.both},
            {"cells_truth_only", e.range.truth_only},
            {"cells_prediction_only", e.range.prediction_only},
            {"dropped_rows_mae", e.range.dropped_mae_m},
            {"dropped_rows_cells_both", e.range.dropped_both},
            {"dropped_rows_cells_truth_only", e.range.dropped_truth_only}}},
          {"voxel",
           {{"size_m", e.voxel.size_m},
            {"iou", e.voxel.iou},
            {"precision", e.voxel.precision},
            {"recall", e.voxel.recall},
            {"f1", e.voxel.f1},
            {"prediction_voxels", e.voxel.prediction_voxels},
            {"truth_voxels", e.voxel.truth_voxels},
            {"common_voxels", e.voxel.common_voxels}}},
          {"ring_balance", {{"kept", e.kept_ring_balance}, {"dropped", e.dropped_ring_balance}, {"per_ring", per_ring}}},
          {"scanline_fidelity", {{"all", fidelity_json(e.fidelity)}, {"dropped_rings", fidelity_json(e.dropped_fidelity)}}}};
}

nlohmann::json conventions(const EvaluationOptions& o, const std::string& split_method, const std::string& masking) {
  return {
      {"units", "metres, sensor frame; nothing is normalised (no quantity of the ground truth scales anything)"},
      {"cd", "squared: mean_p min_t d^2 + mean_t min_p d^2, m^2 (sum of the two means)"},
      {"hd", "symmetric Hausdorff max(max_p min_t d, max_t min_p d), not squared, m"},
      {"emd", fmt::format("auction EMD (1/n) sum d(p_i, t_phi(i)), Euclidean, relative gap 1e-3, on equal sizes n = "
                          "min(#prediction, #truth{}): a side with more than n points is subsampled uniformly to n "
                          "(metrics::subsample, seed {}; equal-size sides get the same rows, so a cloud against itself "
                          "or a copy corrupted in place stays paired)",
                          o.emd_points > 0 ? fmt::format(", {}", o.emd_points) : std::string(" (full size)"), o.seed)},
      {"swd", fmt::format("sliced W1 (p = 1), L = {} directions from seed {}, unequal sizes through quantile functions",
                          o.swd_projections, o.seed)},
      {"fscore", "precision = share of predicted points with a ground-truth point at distance < tau, recall = share of "
                 "ground-truth points with a predicted point at distance < tau, f = 2PR/(P+R)"},
      {"tau_m", o.taus},
      {"dropped_rings", "recall per tau on the ground-truth points of the rings the low-resolution input lacks"},
      {"kept_rings", "recall per tau on the ground-truth points of the rings the low-resolution input has"},
      {"ring_split", split_method},
      {"range_mae", fmt::format("mean |range_pred - range_truth| (range = ||p||, m) over the cells of a {} x {} range "
                                "image (rows = ground-truth rings, predicted points to the nearest fitted ring line; "
                                "columns = azimuth over the full circle) hit in both; nearest point per cell",
                                o.range_image.height, o.range_image.width)},
      {"range_mae_all_pixels",
       fmt::format("the field's convention (TULIP, ILN): mean |range_pred - range_truth| over all H x W pixels of the same "
                   "range image, an empty pixel counting as range 0{}; range_mae is ours, over the cells hit in both",
                   o.range_max_m > 0.0 ? fmt::format(", and a range beyond {} m as empty (max-range rule)", o.range_max_m)
                                       : std::string(", no max-range rule"))},
      {"voxel", fmt::format("occupied cells floor(p / {} m): iou, precision = common / predicted, recall = common / "
                            "ground truth, f1", o.voxel_m)},
      {"ring_balance", "points per ground-truth ring, prediction / ground truth, summed over the kept and the dropped "
                       "rings (1 is right; duplicating the input gives 2 and 0)"},
      {"scanline_fidelity", "mean over predicted points of min(1, |elevation residual to the nearest ground-truth beam "
                            "cone| / the local beam spacing) (0: on a scan line, 0.5: half-way between two), and off_line, "
                            "the share above 0.25; beams fitted to the ground truth; all: every scored predicted point, "
                            "dropped_rings: those nearest to a dropped ring's line"},
      {"masked", masking}};
}

}  // namespace pcdist::evaluate

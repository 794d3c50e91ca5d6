#include "pcdist/evaluate/calibration.hpp"

#include <algorithm>

#include "pcdist/lidar/ring_upsampling.hpp"
#include "pcdist/metrics/sinkhorn.hpp"
#include "pcdist/metrics/sliced_gromov_wasserstein.hpp"
#include "pcdist/perturb/scanline_corruptions.hpp"

namespace pcdist::evaluate {

std::vector<CalibrationCase> calibration_cases(const Cloud& truth, const std::vector<int>& truth_ring,
                                               lidar::KeepRings keep, std::uint64_t seed) {
  const auto kept = lidar::decimate_indices(truth_ring, keep);
  Cloud low(static_cast<Eigen::Index>(kept.size()), 3);
  std::vector<int> low_ring;
  for (std::size_t k = 0; k < kept.size(); ++k) {
    low.row(static_cast<Eigen::Index>(k)) = truth.row(kept[k]);
    low_ring.push_back(truth_ring[static_cast<std::size_t>(kept[k])]);
  }
  auto baseline = [&](lidar::UpsampleMethod m) {
    lidar::RingUpsampleOptions o;
    o.method = m;
    return lidar::upsample_rings(low, low_ring, o).points;
  };
  std::vector<CalibrationCase> cases;
  cases.push_back({"truth", "ground truth itself (every distance 0)", truth});
  cases.push_back({"duplicate", "the low-resolution input, each point twice", baseline(lidar::UpsampleMethod::duplicate)});
  cases.push_back({"midpoint", "the input + Cartesian midpoints between neighbouring kept rings", baseline(lidar::UpsampleMethod::midpoint)});
  cases.push_back({"interp", "the input + range interpolation between neighbouring kept rings", baseline(lidar::UpsampleMethod::interp)});
  for (const auto& [key, fraction] : std::vector<std::pair<std::string, double>>{{"jitter_0.25", 0.25}, {"jitter_0.5", 0.5}, {"jitter_1", 1.0}})
    cases.push_back({key, "ground truth, elevation jitter sigma = " + key.substr(7) + " beam spacing",
                     perturb::elevation_jitter(truth, truth_ring, fraction, seed).points});
  cases.push_back({"spread", "ground truth spread uniformly between the lines (elevation +- 1/2 spacing)",
                   perturb::spread_between_lines(truth, truth_ring, seed).points});
  cases.push_back({"ring_missing", "ground truth without one ring (the median-elevation ring)",
                   perturb::remove_ring(truth, truth_ring, perturb::median_elevation_ring(truth, truth_ring)).points});
  cases.push_back({"dropped_shifted", "ground truth, every dropped ring shifted by 1/2 spacing",
                   perturb::shift_rings(truth, truth_ring, keep, 0.5).points});
  return cases;
}

nlohmann::json calibrate_case(const Cloud& prediction, const Cloud& truth, const std::vector<int>& truth_ring,
                              const RingSplit& split, const CalibrationOptions& options, const ScoredPoints& scored) {
  auto j = to_json(evaluate_scan(prediction, truth, truth_ring, split, options.evaluation, scored));
  const Cloud p = scored_rows(prediction, scored.prediction), t = scored_rows(truth, scored.truth);
  const Eigen::Index n = std::min({p.rows(), t.rows(), options.ot_points});
  const std::uint64_t seed = options.evaluation.seed;
  const Cloud ps = equal_size_sample(p, n, seed + 2), ts = equal_size_sample(t, n, seed + 2);
  metrics::SinkhornOptions so;
  so.debiased = true;
  so.max_iterations = options.sinkhorn_max_iterations;
  const auto s = metrics::sinkhorn(ps, ts, so);
  const bool converged = s.status == metrics::Status::converged;
  j["sinkhorn_divergence"] = converged ? nlohmann::json(s.divergence) : nlohmann::json(nullptr);
  j["sinkhorn_epsilon"] = s.epsilon;
  j["sinkhorn_converged"] = converged;
  j["sinkhorn_marginal_error"] = s.marginal_error;
  metrics::SlicedGromovWassersteinOptions go;
  go.seed = seed;
  j["sgw"] = metrics::sliced_gromov_wasserstein(ps, ts, go).value;
  j["ot_points"] = n;
  return j;
}

}  // namespace pcdist::evaluate

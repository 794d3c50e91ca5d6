#include "pcdist/evaluate/patch_regions.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <fmt/format.h>

namespace pcdist::evaluate {

std::vector<PatchRegion> patch_regions(const Cloud& prediction, const Cloud& truth, const RingSplit& split, int count,
                                       Eigen::Index points, double margin_m, std::uint64_t seed) {
  constexpr const char* fn = "pcdist::evaluate::patch_regions";
  if (count < 1) throw std::invalid_argument(fmt::format("{}: count must be >= 1, got {}", fn, count));
  if (points < 1) throw std::invalid_argument(fmt::format("{}: points must be >= 1, got {}", fn, points));
  if (!(margin_m >= 0.0) || !std::isfinite(margin_m))
    throw std::invalid_argument(fmt::format("{}: margin must be finite and >= 0, got {}", fn, margin_m));
  if (split.point_dropped.size() != static_cast<std::size_t>(truth.rows()))
    throw std::invalid_argument(fmt::format("{}: the ring split does not match the ground truth", fn));
  std::vector<Eigen::Index> kept;
  for (Eigen::Index j = 0; j < truth.rows(); ++j)
    if (!split.point_dropped[static_cast<std::size_t>(j)]) kept.push_back(j);
  if (kept.empty()) throw std::invalid_argument(fmt::format("{}: no kept-ring point to centre a patch on", fn));
  const Eigen::Index n = std::min(points, truth.rows());
  std::vector<PatchRegion> out;
  std::vector<double> d(static_cast<std::size_t>(truth.rows()));
  for (int k = 0; k < count; ++k) {
    std::mt19937_64 rng(seed + static_cast<std::uint64_t>(k));
    PatchRegion p;
    p.centre_index = kept[static_cast<std::size_t>(rng() % kept.size())];
    p.centre = truth.row(p.centre_index).cast<double>().transpose();
    for (Eigen::Index j = 0; j < truth.rows(); ++j)
      d[static_cast<std::size_t>(j)] = (truth.row(j).cast<double>().transpose() - p.centre).norm();
    std::vector<double> sorted = d;
    std::nth_element(sorted.begin(), sorted.begin() + (n - 1), sorted.end());
    p.radius_m = sorted[static_cast<std::size_t>(n - 1)];
    p.scored_radius_m = p.radius_m - margin_m;
    if (!(p.scored_radius_m > 0.0))
      throw std::invalid_argument(fmt::format("{}: patch {} has radius {:.3f} m, not more than the margin {} m", fn, k,
                                              p.radius_m, margin_m));
    p.truth_scored.resize(d.size());
    for (std::size_t j = 0; j < d.size(); ++j) p.truth_scored[j] = d[j] < p.scored_radius_m;
    p.prediction_scored.resize(static_cast<std::size_t>(prediction.rows()));
    for (Eigen::Index i = 0; i < prediction.rows(); ++i)
      p.prediction_scored[static_cast<std::size_t>(i)] =
          (prediction.row(i).cast<double>().transpose() - p.centre).norm() < p.scored_radius_m;
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace pcdist::evaluate

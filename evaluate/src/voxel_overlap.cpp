#include "pcdist/evaluate/voxel_overlap.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <stdexcept>

#include <fmt/format.h>

namespace pcdist::evaluate {
namespace {

using Cell = std::array<long long, 3>;

std::vector<Cell> cells_of(const Cloud& c, double size, const std::vector<char>* select, const char* which) {
  if (select && select->size() != static_cast<std::size_t>(c.rows()))
    throw std::invalid_argument(fmt::format("voxel_overlap: {} selection flags for {} {} points", select->size(), c.rows(), which));
  std::vector<Cell> cells;
  cells.reserve(static_cast<std::size_t>(c.rows()));
  constexpr double limit = 1099511627776.0;  // 2^40
  for (Eigen::Index i = 0; i < c.rows(); ++i) {
    if (select && !(*select)[static_cast<std::size_t>(i)]) continue;
    Cell cell;
    for (int a = 0; a < 3; ++a) {
      const double v = std::floor(static_cast<double>(c(i, a)) / size);
      if (!(std::abs(v) < limit))
        throw std::invalid_argument(fmt::format("voxel_overlap: {} point {} is not finite or too far from the origin", which, i));
      cell[static_cast<std::size_t>(a)] = static_cast<long long>(v);
    }
    cells.push_back(cell);
  }
  if (cells.empty()) throw std::invalid_argument(fmt::format("voxel_overlap: no {} point is scored", which));
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  return cells;
}

}  // namespace

VoxelOverlap voxel_overlap(const Cloud& prediction, const Cloud& truth, double size_m,
                           const std::vector<char>* prediction_select, const std::vector<char>* truth_select) {
  if (!(size_m > 0.0) || !std::isfinite(size_m))
    throw std::invalid_argument(fmt::format("voxel_overlap: voxel size must be finite and > 0, got {}", size_m));
  const auto p = cells_of(prediction, size_m, prediction_select, "prediction");
  const auto t = cells_of(truth, size_m, truth_select, "ground-truth");
  std::vector<Cell> common;
  std::set_intersection(p.begin(), p.end(), t.begin(), t.end(), std::back_inserter(common));
  VoxelOverlap v;
  v.size_m = size_m;
  v.prediction_voxels = static_cast<long long>(p.size());
  v.truth_voxels = static_cast<long long>(t.size());
  v.common_voxels = static_cast<long long>(common.size());
  const double c = static_cast<double>(v.common_voxels);
  v.iou = c / static_cast<double>(v.prediction_voxels + v.truth_voxels - v.common_voxels);
  v.precision = c / static_cast<double>(v.prediction_voxels);
  v.recall = c / static_cast<double>(v.truth_voxels);
  v.f1 = v.precision + v.recall > 0.0 ? 2.0 * v.precision * v.recall / (v.precision + v.recall) : 0.0;
  return v;
}

}  // namespace pcdist::evaluate

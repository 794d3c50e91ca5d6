#pragma once
/// @file range_comparison.hpp
/// Range-image error of a prediction against the ground truth (TULIP, Yang et al. CVPR 2024; ILN, Kwon et
/// al. ECCV 2022): both clouds rasterised into the same H x W image (row = ground-truth ring, column =
/// azimuth bin, lidar::rasterize keeping the nearest point of a cell), MAE of the 3D range over the cells
/// hit in both, with the cells hit in only one of them counted; beside it, the field's all-pixel MAE (TULIP, ILN:
/// every pixel of the image, an empty pixel counting as range 0):
///   mae_both       = (1 / |B|) sum_{c in B} |r_p(c) - r_t(c)|,  B = cells hit in both images
///   mae_all_pixels = (1 / (H W)) sum_{all c} |r_p(c) - r_t(c)|,  r(c) = 0 where the cell is empty (or, with a
///                    max range M, where r(c) > M: TULIP's rule that farther returns are no return)

#include <optional>
#include <vector>

#include "pcdist/cloud.hpp"
#include "pcdist/lidar/range_image.hpp"

namespace pcdist::evaluate {

struct RangeComparison {
  double mae_m = 0.0;              ///< mean |range_pred - range_truth| over cells hit in both (0 when none)
  long long both = 0;              ///< cells hit in both images
  long long truth_only = 0;        ///< cells of the ground truth the prediction misses
  long long prediction_only = 0;   ///< cells only the prediction hits
  double dropped_mae_m = 0.0;      ///< the same MAE on the rows of dropped rings only
  long long dropped_both = 0, dropped_truth_only = 0;
  double all_pixels_mae_m = 0.0;   ///< mean |r_p - r_t| over all H x W cells, an empty cell = range 0
  int height = 0, width = 0;
};

/// @param prediction N by 3 with rows `prediction_row` (e.g. nearest_rings against the truth's fits)
/// @param truth M by 3 with rows `truth_row` (its ring ids)
/// @param row_dropped per row: true for a ring the low-resolution input lacks (empty: no dropped rows)
/// @param options image size and sector; height must exceed every row id (KITTI: 64 x 2048, full circle)
/// @param max_range_m > 0: ranges beyond it count as empty in mae_all_pixels; 0: no such rule
/// @throws std::invalid_argument as lidar::rasterize (sizes, row range, non-finite coordinates).
/// @note O(N + M + H W). Range = ||p||, from the sensor frame's origin.
RangeComparison compare_range_images(const Cloud& prediction, const std::vector<int>& prediction_row,
                                     const Cloud& truth, const std::vector<int>& truth_row,
                                     const std::vector<char>& row_dropped, const lidar::RangeImageOptions& options,
                                     double max_range_m = 0.0);

}  // namespace pcdist::evaluate

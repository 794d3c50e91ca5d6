#pragma once
/// @file range_comparison.hpp
/// Range-image error of a prediction against the ground truth (TULIP, Yang et al. CVPR 2024; ILN, Kwon et
/// al. ECCV 2022): both clouds rasterised into the same H x W image (row = ground-truth ring, column =
/// azimuth bin, lidar::rasterize keeping the nearest point of a cell), MAE of the 3D range over the cells
/// hit in both, with the cells hit in only one of them counted.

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
  int height = 0, width = 0;
};

/// @param prediction N by 3 with rows `prediction_row` (e.g. nearest_rings against the truth's fits)
/// @param truth M by 3 with rows `truth_row` (its ring ids)
/// @param row_dropped per row: true for a ring the low-resolution input lacks (empty: no dropped rows)
/// @param options image size and sector; height must exceed every row id (KITTI: 64 x 2048, full circle)
/// @throws std::invalid_argument as lidar::rasterize (sizes, row range, non-finite coordinates).
/// @note O(N + M + H W). Range = ||p||, from the sensor frame's origin.
RangeComparison compare_range_images(const Cloud& prediction, const std::vector<int>& prediction_row,
                                     const Cloud& truth, const std::vector<int>& truth_row,
                                     const std::vector<char>& row_dropped, const lidar::RangeImageOptions& options);

}  // namespace pcdist::evaluate

#pragma once
/// @file precision_recall.hpp
/// F-score at a distance threshold (Tanks and Temples, Knapitsch et al., SIGGRAPH 2017; the convention of
/// TULIP / ILN lidar upsampling): precision = the fraction of predicted points within tau of the ground
/// truth, recall = the fraction of ground-truth points within tau of the prediction, F = 2 P R / (P + R).

#include <optional>
#include <vector>

namespace pcdist::evaluate {

struct PrecisionRecall {
  double precision = 0.0;
  double recall = 0.0;
  double f = 0.0;  ///< 2 P R / (P + R); 0 when P + R = 0
};

/// The fraction of the selected entries of `squared_distance` that are < tau^2 (strictly: a point at
/// exactly tau does not count). `select` (same size) marks the entries that are scored; null: all.
/// @return nullopt when no entry is selected (the fraction is undefined).
/// @throws std::invalid_argument for tau <= 0 or non-finite, or a `select` of a different size.
/// @note O(n).
std::optional<double> fraction_within(const std::vector<double>& squared_distance, double tau,
                                      const std::vector<char>* select = nullptr);

/// Precision, recall and F at tau from the nearest-neighbour squared distances of both directions.
/// @param prediction_to_truth for each predicted point, min over ground-truth points of d^2
/// @param truth_to_prediction for each ground-truth point, min over predicted points of d^2
/// @param prediction_select, truth_select which points are scored (null: all; see patch masking)
/// @throws std::invalid_argument as fraction_within, and when a side has no scored point.
PrecisionRecall precision_recall(const std::vector<double>& prediction_to_truth,
                                 const std::vector<double>& truth_to_prediction, double tau,
                                 const std::vector<char>* prediction_select = nullptr,
                                 const std::vector<char>* truth_select = nullptr);

}  // namespace pcdist::evaluate

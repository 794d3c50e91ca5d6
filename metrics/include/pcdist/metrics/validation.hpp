#pragma once
/// @file validation.hpp
/// Input checks shared by all metrics. Each throws std::invalid_argument with a message
/// "<function>: <which input> <reason>", e.g. "pcdist::metrics::chamfer: cloud X is empty".

#include <string_view>
#include <vector>

#include "pcdist/cloud.hpp"

namespace pcdist::metrics {

/// Throws if `cloud` is empty or has a NaN/Inf coordinate (the message names the first bad row).
/// @param function  name of the calling metric, used as the message prefix
/// @param name      which argument ("X", "Y")
void require_valid_cloud(const Cloud& cloud, std::string_view function, std::string_view name);

/// require_valid_cloud on both clouds.
void require_valid_pair(const Cloud& x, const Cloud& y, std::string_view function);

/// require_valid_pair, and also #X == #Y (metrics defined through a bijection: EMD, SGW).
void require_equal_size_pair(const Cloud& x, const Cloud& y, std::string_view function);

/// Throws unless `value` is finite and > 0.
void require_positive(double value, std::string_view function, std::string_view name);

/// Throws unless each of x_weights, y_weights is empty or has one entry per point of X, Y.
void require_weight_counts(const std::vector<double>& x_weights, const std::vector<double>& y_weights, const Cloud& x,
                           const Cloud& y, std::string_view function);

/// `weights` / sum(weights): masses of the `rows` points of a cloud.
/// @throws std::invalid_argument "<function>: <name> ..." unless there are `rows` entries, each finite
///   and >= 0 (the message names the first bad index), with a positive sum
std::vector<double> normalized_weights(const std::vector<double>& weights, long rows, std::string_view function,
                                       std::string_view name);

}  // namespace pcdist::metrics

#pragma once
/// @file indices.hpp
/// Sensitivity indices of one metric's response curve (sensitivity/INDICES.md explains them).
///
/// Notation: levels l_0 = 0 < l_1 < ... < l_{K-1}; mu_k and s_k the mean and the sample standard
/// deviation (denominator R - 1; 0 for R = 1) of the metric over the R repeats at level k;
/// M = max_k mu_k.
///   normalized_k   nu_k = mu_k / M (all 0 if M = 0) — the paper's "normalized" curve.
///   gain_k         g_k = (mu_k - mu_0) / (M - mu_0): the curve with its level-0 baseline removed
///                  (equal to nu_k when mu_0 = 0, i.e. for every metric but the biased Sinkhorn cost).
///   first_response nu_1: normalised response at the first non-zero level (higher = reacts earlier).
///   first_gain     g_1.
///   half_max_level the smallest level at which g reaches 1/2, linear interpolation between the two
///                  bracketing levels: for the first k with g_k >= 1/2,
///                  l_{k-1} + (1/2 - g_{k-1}) / (g_k - g_{k-1}) (l_k - l_{k-1}) (lower = reacts earlier).
///   monotonicity   Spearman rank correlation between l_k and mu_k (ties get average ranks), reported
///                  only where the perturbation is expected to be monotone over the swept range.
///   snr_k          (mu_k - mu_0) / sqrt((s_0^2 + s_k^2) / 2): the change from level 0 in units of the
///                  pooled spread across repeats; snr_first = snr_1.
/// Undefined values (M = mu_0, a constant curve, zero spread, K < 2) are std::nullopt (JSON null).

#include <optional>
#include <vector>

namespace pcdist::sensitivity {

struct SensitivityIndices {
  std::optional<double> first_response;
  std::optional<double> first_gain;
  std::optional<double> half_max_level;
  std::optional<double> monotonicity;
  std::optional<double> snr_first;
  std::vector<std::optional<double>> snr;  ///< per level; snr[0] is always nullopt
};

/// nu_k = mu_k / max mu (all zeros when max mu <= 0).
std::vector<double> normalize_by_max(const std::vector<double>& mean);

/// Spearman rank correlation (Pearson correlation of average ranks); nullopt if either side is constant.
/// @throws std::invalid_argument if the sizes differ or are < 2
std::optional<double> spearman(const std::vector<double>& a, const std::vector<double>& b);

/// The indices above for one curve.
/// @param levels  K >= 2 ascending levels, levels[0] = 0
/// @param mean    K means; @param stddev K sample standard deviations
/// @param monotone_expected  whether to report monotonicity
/// @throws std::invalid_argument on size mismatch or K < 2
SensitivityIndices compute_indices(const std::vector<double>& levels, const std::vector<double>& mean,
                                   const std::vector<double>& stddev, bool monotone_expected);

}  // namespace pcdist::sensitivity

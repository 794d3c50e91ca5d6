#include "pcdist/sensitivity/indices.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace pcdist::sensitivity {
namespace {

std::vector<double> average_ranks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> rank(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    const double r = 0.5 * double(i + j);
    for (std::size_t k = i; k <= j; ++k) rank[order[k]] = r;
    i = j + 1;
  }
  return rank;
}

}  // namespace

std::vector<double> normalize_by_max(const std::vector<double>& mean) {
  const double top = mean.empty() ? 0.0 : *std::max_element(mean.begin(), mean.end());
  std::vector<double> out(mean.size(), 0.0);
  if (top > 0.0)
    for (std::size_t k = 0; k < mean.size(); ++k) out[k] = mean[k] / top;
  return out;
}

std::optional<double> spearman(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.size() < 2) throw std::invalid_argument("spearman: needs two series of equal size >= 2");
  const auto ra = average_ranks(a), rb = average_ranks(b);
  const double ma = std::accumulate(ra.begin(), ra.end(), 0.0) / double(ra.size());
  const double mb = std::accumulate(rb.begin(), rb.end(), 0.0) / double(rb.size());
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (std::size_t i = 0; i < ra.size(); ++i) {
    sab += (ra[i] - ma) * (rb[i] - mb);
    saa += (ra[i] - ma) * (ra[i] - ma);
    sbb += (rb[i] - mb) * (rb[i] - mb);
  }
  if (saa == 0.0 || sbb == 0.0) return std::nullopt;
  return sab / std::sqrt(saa * sbb);
}

SensitivityIndices compute_indices(const std::vector<double>& levels, const std::vector<double>& mean,
                                   const std::vector<double>& stddev, bool monotone_expected) {
  const std::size_t k_count = levels.size();
  if (k_count < 2 || mean.size() != k_count || stddev.size() != k_count) {
    throw std::invalid_argument("compute_indices: needs >= 2 levels and one mean and std per level");
  }
  SensitivityIndices out;
  const double top = *std::max_element(mean.begin(), mean.end());
  const auto nu = normalize_by_max(mean);
  if (top > 0.0) out.first_response = nu[1];
  const double rise = top - mean[0];
  if (rise > 0.0) {
    std::vector<double> gain(k_count);
    for (std::size_t k = 0; k < k_count; ++k) gain[k] = (mean[k] - mean[0]) / rise;
    out.first_gain = gain[1];
    for (std::size_t k = 1; k < k_count; ++k) {
      if (gain[k] >= 0.5) {
        const double t = (0.5 - gain[k - 1]) / (gain[k] - gain[k - 1]);
        out.half_max_level = levels[k - 1] + t * (levels[k] - levels[k - 1]);
        break;
      }
    }
  }
  if (monotone_expected) out.monotonicity = spearman(levels, mean);
  out.snr.assign(k_count, std::nullopt);
  for (std::size_t k = 1; k < k_count; ++k) {
    const double spread = std::sqrt(0.5 * (stddev[0] * stddev[0] + stddev[k] * stddev[k]));
    if (spread > 0.0) out.snr[k] = (mean[k] - mean[0]) / spread;
  }
  out.snr_first = out.snr[1];
  return out;
}

}  // namespace pcdist::sensitivity

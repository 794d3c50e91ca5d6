#include "pcdist/evaluate/range_comparison.hpp"

#include <cmath>

namespace pcdist::evaluate {

RangeComparison compare_range_images(const Cloud& prediction, const std::vector<int>& prediction_row,
                                     const Cloud& truth, const std::vector<int>& truth_row,
                                     const std::vector<char>& row_dropped, const lidar::RangeImageOptions& options,
                                     double max_range_m) {
  const auto p = lidar::rasterize(prediction, prediction_row, options);
  const auto t = lidar::rasterize(truth, truth_row, options);
  RangeComparison out;
  out.height = p.height;
  out.width = p.width;
  double sum = 0.0, dropped_sum = 0.0, all_sum = 0.0;
  const auto field_range = [max_range_m](const lidar::RangeImage& img, std::size_t cell) {
    const double r = img.index[cell] >= 0 ? static_cast<double>(img.range[cell]) : 0.0;
    return max_range_m > 0.0 && r > max_range_m ? 0.0 : r;
  };
  for (int row = 0; row < p.height; ++row) {
    const bool dropped = static_cast<std::size_t>(row) < row_dropped.size() && row_dropped[static_cast<std::size_t>(row)];
    for (int col = 0; col < p.width; ++col) {
      const bool hp = p.hit(row, col), ht = t.hit(row, col);
      const std::size_t cell = static_cast<std::size_t>(row) * static_cast<std::size_t>(p.width) + static_cast<std::size_t>(col);
      all_sum += std::abs(field_range(p, cell) - field_range(t, cell));
      if (hp && ht) {
        const double e = std::abs(static_cast<double>(p.range[cell]) - static_cast<double>(t.range[cell]));
        sum += e, ++out.both;
        if (dropped) dropped_sum += e, ++out.dropped_both;
      } else if (ht) {
        ++out.truth_only;
        if (dropped) ++out.dropped_truth_only;
      } else if (hp) {
        ++out.prediction_only;
      }
    }
  }
  out.mae_m = out.both > 0 ? sum / static_cast<double>(out.both) : 0.0;
  out.all_pixels_mae_m = all_sum / (static_cast<double>(p.height) * static_cast<double>(p.width));
  out.dropped_mae_m = out.dropped_both > 0 ? dropped_sum / static_cast<double>(out.dropped_both) : 0.0;
  return out;
}

}  // namespace pcdist::evaluate

// Range-image MAE on a hand-computed 2 x 4 image: ours over the cells hit in both, the field's over all pixels
// (an empty pixel = range 0), and the max-range rule.
#include "pcdist/evaluate/range_comparison.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace pcdist::evaluate {
namespace {

/// A point at range r, azimuth a, elevation 0.
Eigen::RowVector3f at(double r, double a) {
  return {static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)), 0.0f};
}

TEST(RangeComparison, BothHitAndAllPixelMaeOnAHandComputedImage) {
  // 2 x 4, full circle, clockwise columns (lidar::rasterize): azimuth 3pi/4 -> column 0, pi/4 -> 1, -pi/4 -> 2, -3pi/4 -> 3
  const double pi = std::numbers::pi;
  Cloud truth(3, 3), prediction(3, 3);
  truth << at(10, pi / 4), at(20, -pi / 4), at(5, 3 * pi / 4);           // cells (0,1) (0,2) (1,0)
  prediction << at(11, pi / 4), at(8, -3 * pi / 4), at(5.5, 3 * pi / 4);  // cells (0,1) (0,3) (1,0)
  const std::vector<int> truth_row{0, 0, 1}, prediction_row{0, 0, 1};
  const lidar::RangeImageOptions image{.height = 2, .width = 4};
  const auto c = compare_range_images(prediction, prediction_row, truth, truth_row, {}, image);
  EXPECT_EQ(c.both, 2);
  EXPECT_EQ(c.truth_only, 1);
  EXPECT_EQ(c.prediction_only, 1);
  EXPECT_NEAR(c.mae_m, (1.0 + 0.5) / 2, 1e-5);                   // over (0,1) and (1,0)
  EXPECT_NEAR(c.all_pixels_mae_m, (1.0 + 20 + 8 + 0.5) / 8, 1e-5);  // all 8 pixels, empty = 0
  // max range 15 m: the truth's 20 m return counts as no return
  const auto m = compare_range_images(prediction, prediction_row, truth, truth_row, {}, image, 15.0);
  EXPECT_NEAR(m.all_pixels_mae_m, (1.0 + 0 + 8 + 0.5) / 8, 1e-5);
  EXPECT_NEAR(m.mae_m, c.mae_m, 0.0);  // ours has no max-range rule
}

}  // namespace
}  // namespace pcdist::evaluate

// Sensitivity indices on hand-made curves (values worked out by hand in the comments).

#include <gtest/gtest.h>

#include <cmath>

#include "pcdist/sensitivity/indices.hpp"

namespace pcdist::testing {
namespace {

using sensitivity::compute_indices;

TEST(SensitivityIndices, HandMadeCurve) {
  const std::vector<double> levels = {0, 1, 2, 3, 4};
  const std::vector<double> mean = {0, 2, 3, 4, 8};  // max 8
  const std::vector<double> sd = {0, 1, 2, 1, 4};
  const auto i = compute_indices(levels, mean, sd, true);
  EXPECT_DOUBLE_EQ(*i.first_response, 0.25);  // 2 / 8
  EXPECT_DOUBLE_EQ(*i.first_gain, 0.25);      // baseline 0
  // gain 0, .25, .375, .5, 1: reaches 1/2 exactly at level 3
  EXPECT_DOUBLE_EQ(*i.half_max_level, 3.0);
  EXPECT_DOUBLE_EQ(*i.monotonicity, 1.0);
  // snr_1 = (2 - 0) / sqrt((0 + 1) / 2) = 2 sqrt(2)
  EXPECT_DOUBLE_EQ(*i.snr_first, 2.0 * std::sqrt(2.0));
  EXPECT_FALSE(i.snr[0].has_value());
  EXPECT_DOUBLE_EQ(*i.snr[4], 8.0 / std::sqrt(8.0));
}

TEST(SensitivityIndices, InterpolatedHalfMaxAndBaselineRemoved) {
  // baseline 1 (like the biased Sinkhorn cost): gain = (mean - 1) / (5 - 1) = 0, .125, .75, 1
  const auto i = compute_indices({0, 0.1, 0.2, 0.3}, {1, 1.5, 4, 5}, {0.1, 0.1, 0.1, 0.1}, true);
  EXPECT_DOUBLE_EQ(*i.first_response, 0.3);  // 1.5 / 5
  EXPECT_DOUBLE_EQ(*i.first_gain, 0.125);
  // crosses 1/2 between 0.1 (0.125) and 0.2 (0.75): 0.1 + (0.375 / 0.625) * 0.1 = 0.16
  EXPECT_NEAR(*i.half_max_level, 0.16, 1e-12);
  EXPECT_NEAR(*i.snr_first, 5.0, 1e-12);  // 0.5 / 0.1
}

TEST(SensitivityIndices, NonMonotoneAndDegenerateCurves) {
  // rotation-like: up and back down; Spearman not reported unless asked
  const std::vector<double> levels = {0, 90, 180, 270, 360}, mean = {0, 3, 4, 3, 0}, sd(5, 0.0);
  const auto r = compute_indices(levels, mean, sd, false);
  EXPECT_FALSE(r.monotonicity.has_value());
  EXPECT_FALSE(r.snr_first.has_value());  // zero spread: undefined, not infinite
  EXPECT_DOUBLE_EQ(*r.first_response, 0.75);
  const auto spearman_value = sensitivity::spearman(levels, mean);
  EXPECT_NEAR(*spearman_value, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(*sensitivity::spearman({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0);
  EXPECT_DOUBLE_EQ(*sensitivity::spearman({1, 2, 3}, {1, 1, 2}), std::sqrt(0.75));  // ties: ranks .5 .5 2
  // flat zero curve: nothing defined
  const auto flat = compute_indices({0, 1, 2}, {0, 0, 0}, {0, 0, 0}, true);
  EXPECT_FALSE(flat.first_response || flat.first_gain || flat.half_max_level || flat.monotonicity);
  EXPECT_THROW(compute_indices({0}, {0}, {0}, true), std::invalid_argument);
  EXPECT_THROW(compute_indices({0, 1}, {0}, {0, 0}, true), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::testing

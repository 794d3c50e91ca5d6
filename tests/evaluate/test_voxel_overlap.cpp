#include "pcdist/evaluate/voxel_overlap.hpp"

#include <gtest/gtest.h>

namespace pcdist::evaluate {
namespace {

TEST(VoxelOverlap, HandCountedCells) {
  // 0.1 m cells. Prediction: (0.05,0.05,0.05) and (0.06,0.01,0.09) share cell (0,0,0); (-0.01,0,0) is cell
  // (-1,0,0); (0.25,0,0) is (2,0,0). Truth: (0.01,0.01,0.01) -> (0,0,0); (0.21,0.05,0) -> (2,0,0);
  // (1,1,1)+eps -> (10,10,10). Prediction cells 3, truth cells 3, common 2.
  Cloud p(4, 3), t(3, 3);
  p << 0.05f, 0.05f, 0.05f, 0.06f, 0.01f, 0.09f, -0.01f, 0.0f, 0.0f, 0.25f, 0.0f, 0.0f;
  t << 0.01f, 0.01f, 0.01f, 0.21f, 0.05f, 0.0f, 1.01f, 1.01f, 1.01f;
  const auto v = voxel_overlap(p, t, 0.1);
  EXPECT_EQ(v.prediction_voxels, 3);
  EXPECT_EQ(v.truth_voxels, 3);
  EXPECT_EQ(v.common_voxels, 2);
  EXPECT_DOUBLE_EQ(v.iou, 2.0 / 4.0);
  EXPECT_DOUBLE_EQ(v.precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(v.recall, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(v.f1, 2.0 / 3.0);
}

TEST(VoxelOverlap, SelectionAndIdentity) {
  Cloud p(2, 3);
  p << 0.0f, 0.0f, 0.0f, 5.0f, 5.0f, 5.0f;
  const std::vector<char> first{1, 0};
  const auto same = voxel_overlap(p, p, 0.1);
  EXPECT_DOUBLE_EQ(same.iou, 1.0);
  const auto v = voxel_overlap(p, p, 0.1, &first, nullptr);
  EXPECT_EQ(v.prediction_voxels, 1);
  EXPECT_DOUBLE_EQ(v.precision, 1.0);
  EXPECT_DOUBLE_EQ(v.recall, 0.5);
}

TEST(VoxelOverlap, BadInput) {
  Cloud p(1, 3);
  p << 0.0f, 0.0f, 0.0f;
  const std::vector<char> none{0};
  EXPECT_THROW(voxel_overlap(p, p, 0.0), std::invalid_argument);
  EXPECT_THROW(voxel_overlap(p, p, 0.1, &none), std::invalid_argument);
  Cloud far(1, 3);
  far << 1e30f, 0.0f, 0.0f;
  EXPECT_THROW(voxel_overlap(far, p, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::evaluate

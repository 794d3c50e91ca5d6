// Dataset: fixed split by scan, aligned pairs normalised by their input alone (no target leak), KITTI folder
// (skipped when absent).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>

#include "pcdist/lidar/decimation.hpp"
#include "pcdist/upsampler/dataset.hpp"

namespace pcdist::upsampler {
namespace {

TEST(Dataset, SimulatedSplitAndPairs) {
  const auto split = load_scans(parse_data_spec("sim:3"));
  ASSERT_EQ(split.train.size(), 1u);
  ASSERT_EQ(split.val.size(), 2u);
  EXPECT_EQ(split.train[0].name, "sim-1");
  EXPECT_EQ(split.val[1].name, "sim-3");
  const auto pairs = make_pairs(split.train, 64, 4, 1);
  ASSERT_EQ(pairs.size(), 4u);
  for (const auto& p : pairs) {
    EXPECT_EQ(p.input.rows(), 64);
    EXPECT_EQ(p.input_points.rows(), 64);
    EXPECT_EQ(p.target.rows(), 128);
    EXPECT_EQ(p.target.topRows(64), p.input);  // aligned: the low patch is the target's kept part
    // normalised by the input alone: centroid and radius of the input points (naive loops)
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (Eigen::Index r = 0; r < 64; ++r) mean += p.input_points.row(r).cast<double>().transpose() / 64.0;
    double radius = 0;
    for (Eigen::Index r = 0; r < 64; ++r)
      radius = std::max(radius, (p.input_points.row(r).cast<double>().transpose() - mean).norm());
    EXPECT_NEAR((p.centre - mean).norm(), 0.0, 1e-9);
    EXPECT_NEAR(p.scale, radius, 1e-9);
    double worst = 0;
    for (Eigen::Index r = 0; r < 64; ++r)
      worst = std::max(worst, (p.input.row(r).cast<double>().transpose() -
                               (p.input_points.row(r).cast<double>().transpose() - mean) / radius).norm());
    EXPECT_LT(worst, 1e-6);
    EXPECT_NEAR(p.input.rowwise().norm().maxCoeff(), 1.0, 1e-6);
    // the target's centroid is elsewhere: it was not used
    EXPECT_GT(p.target.cast<double>().colwise().mean().norm(), 1e-3);
  }
  const auto again = make_pairs(split.train, 64, 4, 1);
  EXPECT_EQ(again[2].input, pairs[2].input);  // seeded
}

// No leak: moving the target-only (dropped-ring) points of a scan leaves every network input and its
// normaliser bit-identical, while the targets change. (With the old full-patch normalisation the inputs moved.)
TEST(Dataset, TargetPointsDoNotReachTheInput) {
  const auto scans = load_scans(parse_data_spec("sim:3")).val;
  auto moved = scans;
  for (auto& scan : moved)
    for (Eigen::Index i = 0; i < scan.points.rows(); ++i)
      if (!lidar::is_kept(scan.ring[static_cast<std::size_t>(i)], lidar::KeepRings::even))
        scan.points.row(i) = scan.points.row(i) * 1.02f + Eigen::RowVector3f(0.3f, -0.2f, 0.5f);
  const auto before = make_pairs(scans, 64, 3, 7), after = make_pairs(moved, 64, 3, 7);
  ASSERT_EQ(before.size(), after.size());
  for (std::size_t i = 0; i < before.size(); ++i) {
    const auto &a = before[i], &b = after[i];
    ASSERT_EQ(a.input.rows(), b.input.rows());
    // the bytes training and evaluation copy into the network's input tensor
    EXPECT_EQ(std::memcmp(a.input.data(), b.input.data(), sizeof(float) * static_cast<std::size_t>(a.input.size())), 0);
    EXPECT_EQ(std::memcmp(a.centre.data(), b.centre.data(), sizeof(double) * 3), 0);
    EXPECT_EQ(std::memcmp(&a.scale, &b.scale, sizeof(double)), 0);
    EXPECT_EQ(a.input_points, b.input_points);
    EXPECT_GT((a.target.bottomRows(64) - b.target.bottomRows(64)).cwiseAbs().maxCoeff(), 1e-2f);  // targets did change
  }
}

TEST(Dataset, KittiFolderSplit) {
  const std::filesystem::path dir = std::filesystem::path(PCDIST_SOURCE_DIR) / "../../shared/data/kitti";
  const std::filesystem::path alt = "/work/shared/data/kitti";
  const auto use = std::filesystem::exists(dir / "000000.bin") ? dir : alt;
  if (!std::filesystem::exists(use / "000007.bin")) GTEST_SKIP() << "KITTI sample scans not found at " << use;
  const auto split = load_scans(parse_data_spec("kitti:" + use.string()));
  ASSERT_EQ(split.train.size(), 6u);
  ASSERT_EQ(split.val.size(), 2u);
  EXPECT_EQ(split.val[0].name, "000006.bin");
  EXPECT_EQ(make_pairs(split.val, 128, 2, 0).size(), 4u);
}

TEST(Dataset, BadSpecs) {
  EXPECT_THROW(parse_data_spec("waymo"), std::invalid_argument);
  EXPECT_THROW(load_scans(parse_data_spec("kitti:/nonexistent/folder")), std::runtime_error);
}

}  // namespace
}  // namespace pcdist::upsampler

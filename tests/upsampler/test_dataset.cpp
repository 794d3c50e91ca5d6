// Dataset: fixed split by scan, aligned normalised pairs, KITTI folder (skipped when absent).
#include <gtest/gtest.h>

#include <filesystem>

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
    EXPECT_EQ(p.target.rows(), 128);
    EXPECT_TRUE(p.target.topRows(64).isApprox(p.input));  // aligned: the low patch is the target's kept part
    EXPECT_LE(p.target.rowwise().norm().maxCoeff(), 1.0f + 1e-5f);
    EXPECT_NEAR(p.target.cast<double>().colwise().mean().norm(), 0.0, 1e-5);
  }
  const auto again = make_pairs(split.train, 64, 4, 1);
  EXPECT_EQ(again[2].input, pairs[2].input);  // seeded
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

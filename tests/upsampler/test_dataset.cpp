// Dataset: named splits by scan (the splits file; new files move nothing), aligned pairs normalised by their input alone (no target leak), KITTI folder
// (skipped when absent).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "pcdist/lidar/decimation.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/ring_upsampling.hpp"
#include "pcdist/upsampler/dataset.hpp"
#include "pcdist/upsampler/input_normalizer.hpp"
#include "support/kitti.hpp"
#include "support/message_of.hpp"
#include "support/run_cli.hpp"

namespace pcdist::upsampler {
namespace {

TEST(Dataset, MixedKittiAndSimulatedSpec) {
  const auto spec = parse_data_spec("kitti:/data/k+sim:6");
  EXPECT_TRUE(spec.kitti);
  EXPECT_EQ(spec.dir, "/data/k");
  EXPECT_EQ(spec.sim_scans, 6);
  EXPECT_EQ(spec.describe(), "kitti:/data/k+sim:6");
  EXPECT_EQ(parse_data_spec("kitti:/data/k").describe(), "kitti:/data/k");
  EXPECT_EQ(parse_data_spec("kitti:/data/k").sim_scans, 0);
  EXPECT_EQ(parse_data_spec("kitti:/a+b").dir, "/a+b");  // a '+' that is not '+sim' stays in the folder name
  EXPECT_EQ(parse_data_spec("sim:5").describe(), "sim:5");
}

// Every kept point's partner is the interp baseline's new point made from it (lidar::upsample_rings'
// source map, searched here by brute force), or the point itself where the baseline makes none.
TEST(Dataset, InterpPartnersAreTheBaselinesNewPoints) {
  auto scan = load_scans(parse_data_spec("sim:1")).train[0];
  ASSERT_EQ(scan.partner.rows(), scan.points.rows());
  const auto kept = lidar::decimate_indices(scan.ring, lidar::KeepRings::even);
  Cloud low(static_cast<Eigen::Index>(kept.size()), 3);
  std::vector<int> ring;
  for (std::size_t i = 0; i < kept.size(); ++i) low.row(static_cast<Eigen::Index>(i)) = scan.points.row(kept[i]), ring.push_back(scan.ring[static_cast<std::size_t>(kept[i])]);
  const auto up = lidar::upsample_rings(low, ring, {});
  std::vector<Eigen::Index> made(kept.size(), -1);
  for (Eigen::Index k = low.rows(); k < up.points.rows(); ++k) made[static_cast<std::size_t>(up.source[static_cast<std::size_t>(k)])] = k;
  int with_partner = 0, self = 0;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const auto p = scan.partner.row(kept[i]);
    if (made[i] >= 0) {
      EXPECT_EQ(p, up.points.row(made[i]));
      ++with_partner;
    } else {
      EXPECT_EQ(p, scan.points.row(kept[i]));
      ++self;  // the lowest kept ring, gaps
    }
  }
  EXPECT_GT(with_partner, static_cast<int>(kept.size()) / 2);
  EXPECT_GT(self, 0);
  // the pairs carry the partners of their input points, normalised like the input
  const auto pairs = make_pairs({scan}, 64, 2, 5);
  for (const auto& pair : pairs) {
    ASSERT_EQ(pair.partner.rows(), 64);
    const InputNormalizer n{pair.centre, pair.scale};
    for (Eigen::Index j = 0; j < 64; ++j) {
      // find the scan row of this input point, then compare its partner
      Eigen::Index row = -1;
      for (Eigen::Index r = 0; r < scan.points.rows() && row < 0; ++r)
        if (scan.points.row(r) == pair.input_points.row(j)) row = r;
      ASSERT_GE(row, 0);
      EXPECT_LT((n.invert(pair.partner.row(j)) - scan.partner.row(row)).norm(), 1e-4f * pair.scale + 1e-5f);
    }
  }
}

// augment_pair: a rotation about z by 90 degrees maps (1, 0, z) to (0, 1, z); the mirror negates y after it;
// distances within the pair are unchanged.
TEST(Dataset, AugmentationIsARigidHorizontalMotion) {
  PatchPair p;
  p.input = Cloud(2, 3);
  p.input << 1, 0, 0.5, 0, 2, -1;
  p.target = p.input;
  p.partner = p.input;
  PatchPair r = p;
  augment_pair(r, std::numbers::pi / 2, false);
  EXPECT_NEAR(r.input(0, 0), 0.0f, 1e-6f);
  EXPECT_NEAR(r.input(0, 1), 1.0f, 1e-6f);
  EXPECT_EQ(r.input(0, 2), 0.5f);
  EXPECT_NEAR(r.input(1, 0), -2.0f, 1e-6f);
  EXPECT_NEAR(r.input(1, 1), 0.0f, 1e-6f);
  PatchPair m = p;
  augment_pair(m, std::numbers::pi / 2, true);
  EXPECT_NEAR(m.target(0, 1), -1.0f, 1e-6f);
  EXPECT_NEAR(m.partner(1, 0), -2.0f, 1e-6f);
  PatchPair any = p;
  augment_pair(any, 0.7, true);
  EXPECT_NEAR((any.input.row(0) - any.input.row(1)).norm(), (p.input.row(0) - p.input.row(1)).norm(), 1e-5f);
}

TEST(Dataset, SimulatedSplitAndPairs) {
  // sim:1: the first street of each split, by seed (data/splits.json: hdl64 train 1-24, validation 25-32)
  const auto split = load_scans(parse_data_spec("sim:1"));
  ASSERT_EQ(split.train.size(), 1u);
  ASSERT_EQ(split.val.size(), 1u);
  EXPECT_EQ(split.train[0].name, "sim-1");
  EXPECT_EQ(split.val[0].name, "sim-25");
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
TEST(Dataset, LoadsOnlyTheSplitAsked) {
  const auto spec = parse_data_spec("sim:1");
  const auto both = load_scans(spec);
  const auto val = load_scans(spec, SplitsToLoad::validation);
  const auto train = load_scans(spec, SplitsToLoad::train);
  EXPECT_TRUE(val.train.empty());
  EXPECT_TRUE(train.val.empty());
  ASSERT_EQ(val.val.size(), both.val.size());
  ASSERT_EQ(train.train.size(), both.train.size());
  EXPECT_EQ(val.val.front().name, both.val.front().name);
  EXPECT_TRUE(val.val.front().points.isApprox(both.val.front().points, 0.0)) << "the same scan, simulated alone";
  EXPECT_EQ(train.train.front().name, both.train.front().name);
}

TEST(Dataset, TargetPointsDoNotReachTheInput) {
  const auto scans = load_scans(parse_data_spec("sim:1")).val;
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
  PCDIST_REQUIRE_KITTI("000000.bin", "000001.bin", "000002.bin", "000003.bin", "000004.bin", "000005.bin",
                       "000006.bin", "000007.bin");
  const auto use = pcdist::testing::kitti_dir();
  const auto split = load_scans(parse_data_spec("kitti:" + use.string()));  // data/splits.json
  ASSERT_EQ(split.train.size(), 5u);
  ASSERT_EQ(split.val.size(), 1u);
  EXPECT_EQ(split.train[0].name, "000000.bin");
  EXPECT_EQ(split.val[0].name, "000005.bin");
  EXPECT_EQ(make_pairs(split.val, 128, 2, 0).size(), 2u);
}

/// A tiny scan in KITTI's firing order: `rings` rings of 48 points each, top ring first, azimuth growing
/// from +x; ranges depend on `seed` so that the files differ.
lidar::PointFile tiny_firing_order_scan(int rings, int seed) {
  lidar::PointFile f;
  f.points.resize(static_cast<Eigen::Index>(rings) * 48, 3);
  for (int r = 0; r < rings; ++r)
    for (int k = 0; k < 48; ++k) {
      const double az = 0.05 + 6.0 * k / 48.0, el = 0.05 - 0.02 * r, range = 8.0 + seed + 0.1 * k;
      f.points.row(r * 48 + k) << static_cast<float>(range * std::cos(el) * std::cos(az)),
          static_cast<float>(range * std::cos(el) * std::sin(az)), static_cast<float>(range * std::sin(el));
    }
  return f;
}

std::vector<std::string> names_of(const std::vector<ScanData>& scans) {
  std::vector<std::string> out;
  for (const auto& s : scans) out.push_back(s.name);
  return out;
}

// The splits file, not the folder's contents or order, decides which scan trains and which validates: a
// new file, even one that sorts first or last, moves nothing.
TEST(Dataset, NamedSplitsIgnoreNewFiles) {
  const pcdist::testing::ScratchDir dir("pcdist_named_splits");
  const auto kitti = dir.path / "kitti";
  std::filesystem::create_directories(kitti);
  for (int i = 0; i < 3; ++i) lidar::write_point_file(kitti / fmt::format("00000{}.bin", i), tiny_firing_order_scan(4, i));
  std::ofstream(dir.file("splits.json")) << R"({"kitti": {"train": ["000000", "000002"], "validation": ["000001"]}})";
  auto spec = parse_data_spec("kitti:" + kitti.string());
  spec.splits = dir.file("splits.json");
  const auto before = load_scans(spec);
  EXPECT_EQ(names_of(before.train), (std::vector<std::string>{"000000.bin", "000002.bin"}));
  EXPECT_EQ(names_of(before.val), (std::vector<std::string>{"000001.bin"}));
  EXPECT_EQ(before.splits_hash.rfind("fnv1a64:", 0), 0u) << before.splits_hash;
  lidar::write_point_file(kitti / "0.bin", tiny_firing_order_scan(4, 7));       // sorts before every scan
  lidar::write_point_file(kitti / "000003.bin", tiny_firing_order_scan(4, 8));  // sorts after every scan
  const auto after = load_scans(spec);
  EXPECT_EQ(names_of(after.train), names_of(before.train));
  EXPECT_EQ(names_of(after.val), names_of(before.val));
  EXPECT_EQ(after.train[1].points, before.train[1].points);
  EXPECT_EQ(after.splits_hash, before.splits_hash);
  // the test split is another list of the same file: scoring it touches neither
  spec.val_split = "test";
  EXPECT_NE(pcdist::testing::message_of([&] { (void)load_scans(spec); }).find("split 'test' has no scans"), std::string::npos);
}

TEST(Dataset, NamedSplitErrorsSayWhich) {
  const pcdist::testing::ScratchDir dir("pcdist_named_split_errors");
  const auto kitti = dir.path / "kitti";
  std::filesystem::create_directories(kitti);
  lidar::write_point_file(kitti / "a.bin", tiny_firing_order_scan(4, 0));
  std::ofstream(dir.file("splits.json")) << R"({"kitti": {"train": ["a"], "validation": ["b"]}})";
  auto spec = parse_data_spec("kitti:" + kitti.string());
  spec.splits = dir.file("splits.json");
  EXPECT_NE(pcdist::testing::message_of([&] { (void)load_scans(spec); }).find("split 'validation' lists b, which is not there"),
            std::string::npos);
  spec.val_split = "val";
  EXPECT_NE(pcdist::testing::message_of<std::invalid_argument>([&] { (void)load_scans(spec); }).find("load_scans: unknown split 'val'"),
            std::string::npos);
  spec.val_split = "train";
  EXPECT_NE(pcdist::testing::message_of<std::invalid_argument>([&] { (void)load_scans(spec); }).find("both 'train'"), std::string::npos);
}

TEST(Dataset, BadSpecs) {
  EXPECT_THROW(parse_data_spec("waymo"), std::invalid_argument);
  EXPECT_THROW(load_scans(parse_data_spec("kitti:/nonexistent/folder")), std::runtime_error);
}

}  // namespace
}  // namespace pcdist::upsampler

// pcdist::evaluate on real KITTI pairs against scipy / numpy (tests/reference/generate_evaluate_fixtures.py).

#include <fstream>
#include <map>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "pcdist/evaluate/scan_evaluation.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/rings.hpp"
#include "support/kitti.hpp"

namespace pcdist::evaluate {
namespace {

nlohmann::json fixture() {
  std::ifstream in(std::filesystem::path(PCDIST_SOURCE_DIR) / "tests/reference/evaluate/evaluate_kitti.json");
  return nlohmann::json::parse(in);
}

TEST(EvaluateFixtures, KittiPairsAgreeWithScipy) {
  const auto gt_path = testing::kitti_scan("000006.bin"), next_path = testing::kitti_scan("000007.bin");
  PCDIST_REQUIRE_KITTI("000006.bin", "000007.bin");
  const auto f = fixture();
  const Cloud gt = lidar::read_cloud(gt_path);
  const auto ring = lidar::rings_from_firing_order(gt).ring;
  const auto split = split_by_parity(ring, lidar::KeepRings::even);
  ASSERT_EQ(gt.rows(), f["truth_points"].get<Eigen::Index>());
  ASSERT_EQ(split.dropped_points, f["dropped_points"].get<Eigen::Index>());
  Cloud shifted = gt, even(split.kept_points, 3);
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < gt.rows(); ++i) {
    if (split.point_dropped[static_cast<std::size_t>(i)]) shifted(i, 0) = static_cast<float>(static_cast<double>(gt(i, 0)) + 0.07);
    else even.row(k++) = gt.row(i);
  }
  const std::map<std::string, Cloud> preds{{"000007_vs_000006", lidar::read_cloud(next_path)}, {"shifted_000006", shifted}, {"even_000006", even}};
  for (const auto& [name, pred] : preds) {
    SCOPED_TRACE(name);
    const auto& ref = f["pairs"][name];
    const auto e = evaluate_scan(pred, gt, ring, split);
    const auto j = to_json(e);
    EXPECT_NEAR(e.cd, ref["cd"].get<double>(), 1e-9 * ref["cd"].get<double>());
    EXPECT_NEAR(e.hd, ref["hd"].get<double>(), 1e-9 * ref["hd"].get<double>());
    // counts of points within tau: the same up to one point at the boundary (float rounding of d vs d^2)
    const double one_pred = 1.0 / static_cast<double>(pred.rows()), one_truth = 1.0 / static_cast<double>(gt.rows());
    for (const std::string tau : {"0.05", "0.1", "0.2"}) {
      EXPECT_NEAR(j["fscore"][tau]["precision"].get<double>(), ref["fscore"][tau]["precision"].get<double>(), one_pred) << tau;
      EXPECT_NEAR(j["fscore"][tau]["recall"].get<double>(), ref["fscore"][tau]["recall"].get<double>(), one_truth) << tau;
      EXPECT_NEAR(j["dropped_rings"]["recall"][tau].get<double>(), ref["dropped_rings"][tau].get<double>(), 2 * one_truth) << tau;
      EXPECT_NEAR(j["kept_rings"]["recall"][tau].get<double>(), ref["kept_rings"][tau].get<double>(), 2 * one_truth) << tau;
    }
    for (const char* key : {"iou", "precision", "recall", "f1"})
      EXPECT_NEAR(j["voxel"][key].get<double>(), ref["voxel"][key].get<double>(), 1e-12) << key;
  }
}

}  // namespace
}  // namespace pcdist::evaluate

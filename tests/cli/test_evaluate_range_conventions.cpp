// `pcdist evaluate`: the all-pixel range MAE (TULIP/ILN) beside the both-hit one on a hand-counted case, the
// conventions naming which is which, --range-max, and the ring split of --factor 4.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "pcdist/lidar/range_projection.hpp"
#include "support/run_cli.hpp"

namespace pcdist::testing {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

/// 8 rings of 100 points on a wall 10 m away (horizontal range), 40 deg wide, ring b at -1 - 1.5 b deg, firing
/// order; 5 floats x y z intensity ring. `rings` = how many of the rings are written (the first ones).
void write_wall(const std::string& path, int rings) {
  std::ofstream out(path, std::ios::binary);
  for (int b = 0; b < rings; ++b)
    for (int s = 0; s < 100; ++s) {
      const double az = (-20.0 + 0.4 * s + 0.05 * b) * kDeg, e = (-1.0 - 1.5 * b) * kDeg;
      const float rec[5] = {static_cast<float>(10 * std::cos(az)), static_cast<float>(10 * std::sin(az)),
                            static_cast<float>(10 * std::tan(e)), 30.0f, static_cast<float>(b)};
      out.write(reinterpret_cast<const char*>(rec), sizeof rec);
    }
}

class EvaluateRangeConventions : public ::testing::Test {
 protected:
  ScratchDir dir{"pcdist_eval_range"};
  std::string gt = dir.file("gt.bin"), pred = dir.file("pred.bin");
  void SetUp() override {
    write_wall(gt, 8);
    write_wall(pred, 7);  // ring 7 missing
  }
  nlohmann::json evaluate(const std::string& extra) {
    const CliRun run = run_cli("evaluate '" + pred + "' '" + gt + "' --fields 5 --format json --emd-points 128 " + extra);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return nlohmann::json::parse(run.out);
  }
};

// Every predicted point is a ground-truth point in its own cell of the 64 x 2048 image (100 points over 40 deg,
// 227 columns): both-hit MAE 0; all-pixel MAE = the 100 missing returns of ring 7 (range 10 / cos 11.5 deg each)
// over 64 x 2048 pixels.
TEST_F(EvaluateRangeConventions, AllPixelMaeCountsTheMissedReturnsWithRangeZero) {
  const auto j = evaluate("");
  EXPECT_NEAR(j["range_mae"].get<double>(), 0.0, 1e-6);
  EXPECT_EQ(j["range_image"]["cells_truth_only"].get<int>(), 100);
  const double expected = 100 * 10 / std::cos(11.5 * kDeg) / (64.0 * 2048.0);
  EXPECT_NEAR(j["range_mae_all_pixels"].get<double>(), expected, 1e-6);
  const std::string ours = j["conventions"]["range_mae"], field = j["conventions"]["range_mae_all_pixels"];
  EXPECT_NE(ours.find("hit in both"), std::string::npos) << ours;
  EXPECT_NE(field.find("TULIP"), std::string::npos) << field;
  EXPECT_NE(field.find("no max-range rule"), std::string::npos) << field;
  // ranges are about 10.2 m: with a 10 m max range every pixel is empty on both sides
  const auto m = evaluate("--range-max 10");
  EXPECT_NEAR(m["range_mae_all_pixels"].get<double>(), 0.0, 1e-9);
  EXPECT_NE(m["conventions"]["range_mae_all_pixels"].get<std::string>().find("beyond 10 m"), std::string::npos);
  const CliRun bad = run_cli("evaluate '" + pred + "' '" + gt + "' --fields 5 --range-max -1");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--range-max"), std::string::npos) << bad.err;
}

TEST_F(EvaluateRangeConventions, FactorFourSplitsRingsZeroModFour) {
  const auto j = evaluate("--factor 4");
  EXPECT_EQ(j["kept_rings"]["rings"].get<int>(), 2);     // 0, 4
  EXPECT_EQ(j["dropped_rings"]["rings"].get<int>(), 6);  // 1 2 3 5 6 7
  EXPECT_EQ(j["dropped_rings"]["points"].get<int>(), 600);
  EXPECT_NE(j["conventions"]["ring_split"].get<std::string>().find("mod 4"), std::string::npos);
  const CliRun bad = run_cli("evaluate '" + pred + "' '" + gt + "' --fields 5 --factor 3");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--factor must be 2, 4 or 8"), std::string::npos) << bad.err;
}

// Range images in, scored on their own 4 x 8 grid (--range-image): the prediction lacks pixel (1, 3), 8.5 m, so the
// all-pixel MAE is 8.5 / 32 and the both-hit MAE 0 (the other 31 pixels become the same points on both sides).
TEST_F(EvaluateRangeConventions, RangeImageInputsAreScoredOnTheirOwnGrid) {
  const std::string table = dir.file("t.json"), gt_img = dir.file("gt.npy"), pred_img = dir.file("pred.npy");
  std::ofstream(table) << R"({"elevations_deg": [6, 2, -2, -6], "width": 8})";
  lidar::ProjectedImage img{.height = 4, .width = 8, .range = std::vector<float>(32)};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 8; ++c) img.range[static_cast<std::size_t>(8 * r + c)] = 5.0f + static_cast<float>(c) + 0.5f * static_cast<float>(r);
  lidar::write_range_image(gt_img, img);
  img.range[8 * 1 + 3] = 0.0f;
  lidar::write_range_image(pred_img, img);
  const CliRun run = run_cli("evaluate '" + pred_img + "' '" + gt_img + "' --range-image '" + table + "' --format json --emd-points 32");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["range_image"]["height"].get<int>(), 4);
  EXPECT_EQ(j["range_image"]["width"].get<int>(), 8);
  EXPECT_EQ(j["range_image"]["cells_both"].get<int>(), 31);
  EXPECT_EQ(j["range_mae"].get<double>(), 0.0);
  EXPECT_NEAR(j["range_mae_all_pixels"].get<double>(), 8.5 / 32, 1e-6);
}

}  // namespace
}  // namespace pcdist::testing

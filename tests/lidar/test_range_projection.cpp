// Range-image projection: a hand-computed 4 x 8 image, columns at the seams, the round trip with counted
// collisions, .npy range images read and written, JSON beam tables and their errors.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "pcdist/lidar/range_projection.hpp"
#include "test_point_file_support.hpp"

namespace pcdist::lidar {
namespace {

using testing::error_of;
using testing::expect_contains;

/// 4 beams at +30, 0, -30, -60 deg, 8 columns (45 deg each), counterclockwise.
RangeProjection tiny() {
  return range_projection_from_json(R"({"elevations_deg": [30, 0, -30, -60], "width": 8})", "tiny.json");
}

TEST(RangeProjection, HandComputedFourByEightImageToPointsAndBack) {
  const auto p = tiny();
  std::vector<float> image(32, 0.0f);
  image[1 * 8 + 4] = 2.0f;   // elevation 0, column 4: azimuth +22.5 deg
  image[0 * 8 + 7] = 4.0f;   // elevation 30, column 7: azimuth +157.5 deg
  image[3 * 8 + 0] = 1.0f;   // elevation -60, column 0: azimuth -157.5 deg
  image[2 * 8 + 2] = -1.0f;  // negative: no return
  const PointFile f = points_from_range_image(image, 4, 8, p);
  ASSERT_EQ(f.points.rows(), 3);  // row-major order: (0,7), (1,4), (3,0)
  const double c22 = 0.92387953251128674, s22 = 0.38268343236508978, c30 = 0.86602540378443865;
  const double expect[3][4] = {{-4 * c30 * c22, 4 * c30 * s22, 2.0, 0},
                               {2 * c22, 2 * s22, 0.0, 1},
                               {-0.5 * c22, -0.5 * s22, -c30, 3}};
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(f.points(i, k), expect[i][k], 1e-6) << i << " " << k;
    EXPECT_EQ(f.extras(i, 0), expect[i][3]);
  }
  EXPECT_EQ(f.extra_names, std::vector<std::string>{"ring"});
  const auto back = project_to_range_image(f.points, p);
  EXPECT_EQ(back.collisions, 0);
  EXPECT_EQ(back.hits(), 3);
  image[2 * 8 + 2] = 0.0f;
  for (std::size_t i = 0; i < image.size(); ++i) EXPECT_NEAR(back.range[i], image[i], 1e-6) << i;
}

TEST(RangeProjection, ColumnsFromTheForwardAxisInBothDirections) {
  auto p = tiny();
  EXPECT_EQ(projection_column(p, 0.0), 4);     // forward: the left edge of column W/2
  EXPECT_EQ(projection_column(p, 0.01), 4);
  EXPECT_EQ(projection_column(p, -0.01), 3);
  EXPECT_EQ(projection_column(p, std::numbers::pi), 0);  // the rear seam
  EXPECT_EQ(projection_column(p, -std::numbers::pi + 1e-9), 0);
  EXPECT_EQ(projection_column(p, std::numbers::pi / 2 + 0.01), 6);  // left (+y)
  EXPECT_NEAR(column_azimuth(p, 6), 112.5 * std::numbers::pi / 180, 1e-12);
  p.azimuth = AzimuthDirection::clockwise;
  EXPECT_EQ(projection_column(p, 0.01), 3);
  EXPECT_EQ(projection_column(p, -0.01), 4);
  EXPECT_EQ(projection_column(p, std::numbers::pi / 2 + 0.01), 1);
  EXPECT_NEAR(column_azimuth(p, 1), 112.5 * std::numbers::pi / 180, 1e-12);
}

TEST(RangeProjection, KittiPresetIsTulipsSixtyFourByTenTwentyFour) {
  const auto p = range_projection_by_name("kitti");
  EXPECT_EQ(p.height(), 64);
  EXPECT_EQ(p.width(), 1024);
  EXPECT_NEAR(p.beams.elevation_rad.front() * 180 / std::numbers::pi, 2.0, 1e-12);
  EXPECT_NEAR(p.beams.elevation_rad.back() * 180 / std::numbers::pi, -24.8, 1e-12);
  EXPECT_EQ(range_projection("hdl64").width(), 2048);
  expect_contains(error_of<std::invalid_argument>([] { (void)range_projection("vlp16"); }),
                  {"unknown name 'vlp16'", "kitti", ".json"});
}

TEST(RangeProjection, RoundTripLosesExactlyTheCollidingPoints) {
  // 300 points at the centres of 300 distinct cells of the KITTI image; every third cell gets a second,
  // farther point inside it (0.2 column and 0.1 beam spacing off the centre): 100 collisions by construction.
  const auto p = range_projection_by_name("kitti");
  const double dA = 2 * std::numbers::pi / 1024, dE = 26.8 / 63 * std::numbers::pi / 180;
  Cloud c(400, 3);
  Eigen::Index n = 0;
  std::set<std::pair<int, int>> cells;
  for (int k = 0; k < 300; ++k) {
    const int row = (k * 7) % 64, col = (k * 37) % 1024;
    cells.insert({row, col});
    const double r = 3.0 + 0.25 * (k % 50);
    for (int copy = 0; copy < (k % 3 == 0 ? 2 : 1); ++copy) {
      const double a = (col + 0.5 - 512 + 0.2 * copy) * dA, e = p.beams.elevation_rad[static_cast<std::size_t>(row)] + 0.1 * copy * dE;
      const double range = r * (1 + 0.5 * copy);
      c.row(n++) << static_cast<float>(range * std::cos(e) * std::cos(a)), static_cast<float>(range * std::cos(e) * std::sin(a)),
          static_cast<float>(range * std::sin(e));
    }
  }
  ASSERT_EQ(n, 400);
  ASSERT_EQ(cells.size(), 300u);
  const auto img = project_to_range_image(c, p);
  EXPECT_EQ(img.collisions, 100);
  EXPECT_EQ(img.outside + img.beyond_range, 0);
  EXPECT_EQ(img.hits(), 300);
  const PointFile back = points_from_range_image(img.range, img.height, img.width, p);
  ASSERT_EQ(back.points.rows(), 300);
  // the kept (nearer) point of each cell is the first one, at the cell's centre: it comes back within float rounding
  Eigen::Index matched = 0;
  for (Eigen::Index i = 0; i < back.points.rows(); ++i)
    for (Eigen::Index j = 0; j < c.rows(); ++j)
      if ((back.points.row(i) - c.row(j)).norm() < 1e-4f) { ++matched; break; }
  EXPECT_EQ(matched, 300);
}

TEST(RangeProjection, OutsideTheBeamsAndBeyondTheRangeAreNotWritten) {
  const auto p = tiny();  // beams 30 .. -60 deg, half spacings 15 deg: kept elevations [-75, 45]
  Cloud c(4, 3);
  c << 1, 0, 1.2f,        // 50 deg: above the top margin
      1, 0, 0,            // kept
      200, 0, 0,          // 200 m > 120 m
      0, 0, 0;            // range 0
  const auto img = project_to_range_image(c, p);
  EXPECT_EQ(img.outside, 1);
  EXPECT_EQ(img.beyond_range, 2);
  EXPECT_EQ(img.hits(), 1);
}

TEST(RangeProjection, NpyRangeImagesReadWhenDeclaredAndAreRefusedOtherwise) {
  testing::TempDir dir;
  const auto p = std::make_shared<const RangeProjection>(tiny());
  ProjectedImage img{.height = 4, .width = 8, .range = std::vector<float>(32, 0.0f)};
  img.range[1 * 8 + 4] = 2.0f;
  img.range[3 * 8 + 0] = 1.0f;
  write_range_image(dir / "s.npy", img);
  ReadOptions o;
  o.range_image = p;
  const PointFile f = read_point_file(dir / "s.npy", o);
  ASSERT_EQ(f.points.rows(), 2);
  EXPECT_NEAR(f.points(0, 0), 2 * 0.92387953f, 1e-6f);
  EXPECT_EQ(f.extras(1, 0), 3.0f);
  // undeclared, 8 columns is a point layout (x y z + 5 extras): 4 points
  EXPECT_EQ(read_point_file(dir / "s.npy").points.rows(), 4);
  // a wrong shape for the declared projection
  o.range_image = std::make_shared<const RangeProjection>(range_projection_by_name("kitti"));
  expect_contains(error_of([&] { (void)read_point_file(dir / "s.npy", o); }),
                  {"s.npy", "shape (4, 8) is not the range image of kitti (64, 1024)"});
  // a 64 x 1024 image, not declared: refused, naming the file and the way to declare it
  ProjectedImage wide{.height = 64, .width = 1024, .range = std::vector<float>(64 * 1024, 5.0f)};
  write_range_image(dir / "w.npy", wide);
  expect_contains(error_of([&] { (void)read_point_file(dir / "w.npy"); }), {"w.npy", "(64, 1024)", "range image", "--range-image"});
  EXPECT_EQ(read_point_file(dir / "w.npy", o).points.rows(), 64 * 1024);
  // all empty: no return
  ProjectedImage empty{.height = 4, .width = 8, .range = std::vector<float>(32, 0.0f)};
  write_range_image(dir / "e.npy", empty);
  o.range_image = p;
  expect_contains(error_of([&] { (void)read_point_file(dir / "e.npy", o); }), {"e.npy", "no return"});
}

TEST(RangeProjection, JsonBeamTableErrorsNameTheFileAndTheReason) {
  auto bad = [](const char* text) { return error_of<std::invalid_argument>([&] { (void)range_projection_from_json(text, "b.json"); }); };
  expect_contains(bad("[1, 2]"), {"b.json", "JSON object"});
  expect_contains(bad("{\"width\": 8}"), {"b.json", "elevations_deg"});
  expect_contains(bad("{\"elevations_deg\": [0, 1]}"), {"b.json", "strictly descending"});
  expect_contains(bad("{\"elevations_deg\": [0, -1], \"width\": 0}"), {"b.json", "columns must be > 0"});
  expect_contains(bad("{\"elevations_deg\": [0, -1], \"azimuth\": \"left\"}"), {"b.json", "azimuth"});
  expect_contains(bad("{\"elevations_deg\": [0, -1], \"height\": 2}"), {"b.json", "unknown key 'height'"});
  expect_contains(bad("{\"elevations_deg\": [0, \"x\"]}"), {"b.json", "non-number"});
  expect_contains(bad("{"), {"b.json", "not JSON"});
  const auto p = range_projection_from_json(R"({"elevations_deg": [1, -1], "azimuth": "clockwise", "max_range_m": 50})", "ok.json");
  EXPECT_EQ(p.width(), 1024);
  EXPECT_EQ(p.azimuth, AzimuthDirection::clockwise);
  EXPECT_EQ(p.beams.max_range_m, 50.0);
  EXPECT_EQ(p.beams.name, "ok.json");
  expect_contains(error_of([] { (void)range_projection("/nonexistent/t.json"); }), {"/nonexistent/t.json", "cannot open"});
}

}  // namespace
}  // namespace pcdist::lidar

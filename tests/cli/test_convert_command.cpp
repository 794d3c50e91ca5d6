// `pcdist convert` and `--range-image`: points at known cell centres to a range image and back, the stderr counts,
// undeclared and mis-declared range images refused with exit 2.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <numbers>

#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/range_projection.hpp"
#include "support/run_cli.hpp"

namespace pcdist::testing {
namespace {

class ConvertCommand : public ::testing::Test {
 protected:
  ScratchDir dir{"pcdist_convert"};
  std::string table = dir.file("tiny.json");
  std::string points = dir.file("p.xyz");
  void SetUp() override {
    std::ofstream(table) << R"({"elevations_deg": [30, 0, -30, -60], "width": 8})";
    // three points at cell centres (hand values): (row 1, col 4) 2 m, (row 0, col 7) 4 m, (row 3, col 0) 1 m,
    // and a fourth, farther point in the cell of the first (it collides and is not kept)
    const double c22 = 0.92387953251128674, s22 = 0.38268343236508978, c30 = 0.86602540378443865;
    std::ofstream out(points);
    out.precision(9);
    out << 2 * c22 << " " << 2 * s22 << " 0\n"
        << -4 * c30 * c22 << " " << 4 * c30 * s22 << " 2\n"
        << -0.5 * c22 << " " << -0.5 * s22 << " " << -c30 << "\n"
        << 3 * c22 << " " << 3 * s22 << " 0\n";
  }
  void expect_bad(const std::string& args, const std::string& needle) {
    const CliRun run = run_cli(args);
    EXPECT_EQ(run.exit_code, 2) << args << "\nstderr: " << run.err;
    EXPECT_NE(run.err.find(needle), std::string::npos) << args << "\nstderr: " << run.err;
  }
};

TEST_F(ConvertCommand, PointsToARangeImageAndBack) {
  const std::string image = dir.file("img.npy"), back = dir.file("back.xyz");
  const CliRun to = run_cli("convert '" + points + "' '" + image + "' --to-range-image '" + table + "'");
  ASSERT_EQ(to.exit_code, 0) << to.err;
  EXPECT_NE(to.err.find("4 points -> 4 x 8 range image"), std::string::npos) << to.err;
  EXPECT_NE(to.err.find("3 pixels hit, 1 points in an occupied pixel"), std::string::npos) << to.err;
  lidar::ReadOptions o;
  o.range_image = std::make_shared<const lidar::RangeProjection>(lidar::range_projection(table));
  const auto img = lidar::read_point_file(image, o);
  ASSERT_EQ(img.points.rows(), 3);
  const CliRun from = run_cli("convert '" + image + "' '" + back + "' --range-image '" + table + "'");
  ASSERT_EQ(from.exit_code, 0) << from.err;
  const auto b = lidar::read_point_file(back);
  const auto p = lidar::read_point_file(points);
  ASSERT_EQ(b.points.rows(), 3);
  EXPECT_EQ(b.extra_names, std::vector<std::string>{"ring"});
  // row-major order: (0,7) = input point 1, (1,4) = point 0, (3,0) = point 2
  const int source[3] = {1, 0, 2};
  const float ring[3] = {0, 1, 3};
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT((b.points.row(i) - p.points.row(source[i])).norm(), 1e-5f) << i;
    EXPECT_EQ(b.extras(i, 0), ring[i]);
  }
}

TEST_F(ConvertCommand, RangeImagesMustBeDeclaredAndMatchTheProjection) {
  const std::string image = dir.file("kitti.npy");
  ASSERT_EQ(run_cli("convert '" + points + "' '" + image + "' --to-range-image kitti").exit_code, 0);
  // a 64 x 1024 .npy read as points: refused, naming the file and the flag
  expect_bad("convert '" + image + "' '" + dir.file("x.xyz") + "'", "kitti.npy");
  expect_bad("info '" + image + "'", "--range-image");
  expect_bad("convert '" + image + "' '" + dir.file("x.xyz") + "' --range-image '" + table + "'",
             "shape (64, 1024) is not the range image of");
  expect_bad("convert '" + points + "' '" + dir.file("x.npy") + "' --to-range-image vlp16", "unknown name 'vlp16'");
  expect_bad("convert '" + points + "' '" + dir.file("x.xyz") + "' --to-range-image kitti", "is not .npy");
  std::ofstream(dir.file("bad.json")) << R"({"elevations_deg": [0, 5]})";
  expect_bad("convert '" + points + "' '" + image + "' --to-range-image '" + dir.file("bad.json") + "'", "strictly descending");
  // declared, it reads: every point of the image comes back
  const CliRun ok = run_cli("convert '" + image + "' '" + dir.file("k.xyz") + "' --range-image kitti");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

}  // namespace
}  // namespace pcdist::testing

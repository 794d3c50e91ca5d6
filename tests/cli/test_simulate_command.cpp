// `pcdist simulate`: output files in every writable format, determinism, and the bad-input paths (exit 2).

#include <gtest/gtest.h>

#include <algorithm>

#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/simulator.hpp"
#include "support/run_cli.hpp"

namespace pcdist::testing {
namespace {

class SimulateCommand : public ::testing::Test {
 protected:
  ScratchDir dir{"pcdist_simulate"};
  void expect_bad(const std::string& args, const std::string& needle) {
    const CliRun run = run_cli("simulate " + args);
    EXPECT_EQ(run.exit_code, 2) << args << "\nstderr: " << run.err;
    EXPECT_NE(run.err.find(needle), std::string::npos) << args << "\nstderr: " << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << "one line expected: " << run.err;
  }
};

TEST_F(SimulateCommand, BinIsKittiLikeAndPlyCarriesRingAndColumn) {
  const std::string bin = dir.file("s.bin"), ply = dir.file("s.ply");
  CliRun run = run_cli("simulate --sensor hdl64 --seed 4 --out '" + bin + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("no-returns"), std::string::npos);
  run = run_cli("simulate --seed 4 --out '" + ply + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const lidar::PointFile b = lidar::read_point_file(bin), p = lidar::read_point_file(ply);
  const lidar::Scan direct = lidar::simulate_street(lidar::hdl64_sensor(), 4);
  ASSERT_EQ(b.points.rows(), direct.points.rows());
  EXPECT_EQ(b.extra_names, std::vector<std::string>{"reflectance"});  // 4 floats, as KITTI
  ASSERT_EQ(p.points.rows(), direct.points.rows());
  EXPECT_TRUE(p.points == b.points);
  ASSERT_EQ(p.extra_names, (std::vector<std::string>{"intensity", "ring", "column"}));
  EXPECT_EQ(p.extras(0, 1), static_cast<float>(direct.ring[0]));
  EXPECT_EQ(p.extras(100, 2), static_cast<float>(direct.column[100]));
}

TEST_F(SimulateCommand, WaymoAndCrop) {
  const std::string xyz = dir.file("w.xyz"), crop = dir.file("c.ply");
  ASSERT_EQ(run_cli("simulate --sensor waymo64 --seed 2 --out '" + xyz + "'").exit_code, 0);
  EXPECT_LE(lidar::read_cloud(xyz).rowwise().norm().maxCoeff(), 75.01f);
  ASSERT_EQ(run_cli("simulate --seed 2 --crop-kitti --out '" + crop + "'").exit_code, 0);
  const Cloud c = lidar::read_cloud(crop);
  EXPECT_GT(c.rows(), 5000);
  EXPECT_GT(c.col(0).minCoeff(), 0.0f);
}

TEST_F(SimulateCommand, BadInput) {
  expect_bad("--sensor vlp16 --out '" + dir.file("a.bin") + "'", "unknown sensor 'vlp16'");
  expect_bad("--out '" + dir.file("nodir/a.bin") + "'", "cannot open for writing");
  expect_bad("--out '" + dir.file("a.pcd") + "'", "cannot write pcd files");
  expect_bad("--out '" + dir.file("a.las") + "'", "unknown point-file extension");
  expect_bad("--seed 3", "--out FILE is required");
}

}  // namespace
}  // namespace pcdist::testing

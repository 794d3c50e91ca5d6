// `pcdist partition`: a scan cut along the patches of its low-resolution scan; each point in the patch of its
// nearest low point (brute force), ring ids carried over; errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>
#include <set>
#include <string>

#include "pcdist/lidar/patch_partition.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "support/run_cli.hpp"

namespace pcdist::testing {
namespace {

class PartitionCommand : public ::testing::Test {
 protected:
  ScratchDir dir{"pcdist_partition"};
  std::string scan = dir.file("scan.ply"), low = dir.file("low.ply");
  void SetUp() override {
    ASSERT_EQ(run_cli("simulate --seed 4 --crop-kitti --out '" + scan + "'").exit_code, 0);
    ASSERT_EQ(run_cli("decimate '" + scan + "' '" + low + "'").exit_code, 0);
  }
};

TEST_F(PartitionCommand, EveryPointGoesToThePatchOfItsNearestLowPoint) {
  const auto l = lidar::read_point_file(low), s = lidar::read_point_file(scan);
  const auto p = lidar::partition_patches(l.points, 1024, 1024);
  auto patch_of_nearest_low = [&](const auto& point) {  // the patch of the nearest low point, by brute force
    Eigen::Index best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < l.points.rows(); ++j) {
      const double d = (point.template cast<double>() - l.points.row(j).template cast<double>()).squaredNorm();
      if (d < best_d) best_d = d, best = j;
    }
    return p.patch_of[static_cast<std::size_t>(best)];
  };
  const auto r = run_cli("partition '" + low + "' '" + scan + "' --points 1024 --rings column --out '" + dir.file("gt") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::set<std::tuple<float, float, float, float>> written;
  Eigen::Index total = 0;
  for (std::size_t k = 0; k < p.patches.size(); ++k) {
    const auto f = lidar::read_point_file(dir.file("gt/scan_" + std::to_string(k) + ".ply"));
    ASSERT_EQ(f.extra_names, std::vector<std::string>{"ring"});
    total += f.points.rows();
    for (Eigen::Index i = 0; i < f.points.rows(); ++i) {
      EXPECT_EQ(patch_of_nearest_low(f.points.row(i)), static_cast<int>(k));  // brute force
      written.emplace(f.points(i, 0), f.points(i, 1), f.points(i, 2), f.extras(i, 0));
    }
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("gt/scan_" + std::to_string(p.patches.size()) + ".ply")));
  EXPECT_EQ(static_cast<std::size_t>(total), written.size());  // no point twice
  // every written point is a point of the scan with its own ring id, and the ones left out are those whose
  // nearest low point is in no patch
  const int ring_col = 1;  // the simulated scan's extras: intensity, ring
  ASSERT_EQ(s.extra_names[ring_col], "ring");
  Eigen::Index found = 0;
  for (Eigen::Index i = 0; i < s.points.rows(); ++i)
    found += written.count({s.points(i, 0), s.points(i, 1), s.points(i, 2), s.extras(i, ring_col)});
  EXPECT_EQ(found, total);
  // and none is missing: the scan's points whose brute-force nearest low point is in a patch, counted
  Eigen::Index in_a_patch = 0;
  for (Eigen::Index i = 0; i < s.points.rows(); ++i) in_a_patch += patch_of_nearest_low(s.points.row(i)) >= 0;
  EXPECT_EQ(total, in_a_patch);
  EXPECT_LT(total, s.points.rows());
  // LOW cut along its own partition: exactly its patches
  const auto r2 = run_cli("partition '" + low + "' '" + low + "' --points 1024 --out '" + dir.file("low") + "'");
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  for (std::size_t k = 0; k < p.patches.size(); ++k)
    EXPECT_EQ(lidar::read_point_file(dir.file("low/low_" + std::to_string(k) + ".ply")).points.rows(), 1024);
}

TEST_F(PartitionCommand, Errors) {
  auto bad = [&](const std::string& args, const std::string& needle) {
    const auto r = run_cli("partition " + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << "\n" << r.err;
  };
  bad("'" + low + "' '" + scan + "' --points 0 --out '" + dir.file("o") + "'", "--points must be >= 1");
  bad("'" + low + "' '" + scan + "' --points 100000000 --out '" + dir.file("o") + "'", "needs at least");
  bad("'" + dir.file("absent.ply") + "' '" + scan + "' --out '" + dir.file("o") + "'", "absent.ply");
  bad("'" + low + "' '" + scan + "' --rings sideways --out '" + dir.file("o") + "'", "sideways");
}

}  // namespace
}  // namespace pcdist::testing

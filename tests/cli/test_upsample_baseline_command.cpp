// `pcdist upsample baseline`: every method on a decimated simulated scan writes the points the library
// computes (duplicate: exactly 2N), with the ring column; bad options and a missing file exit 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/ring_upsampling.hpp"
#include "pcdist/lidar/rings.hpp"
#include "support/run_cli.hpp"

namespace pcdist::testing {
namespace {

class UpsampleBaselineCommand : public ::testing::Test {
 protected:
  static inline ScratchDir* dir = nullptr;
  static std::string file(const std::string& name) { return dir->file(name); }
  static std::string quoted(const std::string& name) {
    std::string q = "'";
    q += file(name);
    q += '\'';
    return q;
  }
  static void SetUpTestSuite() {
    dir = new ScratchDir("pcdist_upsample_baseline_cli");
    const auto s = run_cli("simulate --seed 3 --crop-kitti --out " + quoted("scan.bin"));
    ASSERT_EQ(s.exit_code, 0) << s.err;
    for (const char* low : {"low.ply", "low.bin"}) {
      const auto d = run_cli("decimate " + quoted("scan.bin") + " " + quoted(low));
      ASSERT_EQ(d.exit_code, 0) << d.err;
    }
  }
  static void TearDownTestSuite() { delete dir; }
  void expect_bad(const std::string& args, const std::string& needle) {
    const CliRun run = run_cli("upsample baseline " + args);
    EXPECT_EQ(run.exit_code, 2) << args << "\nstderr: " << run.err;
    EXPECT_NE(run.err.find(needle), std::string::npos) << args << "\nstderr: " << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  }
};

TEST_F(UpsampleBaselineCommand, EveryMethodWritesTheLibrarysPointsAndRings) {
  const auto low = lidar::read_point_file(file("low.ply"));
  const auto rings = lidar::rings_from_column(low.extras, low.extra_names);
  ASSERT_GT(rings.rings, 10);
  const Eigen::Index n = low.points.rows();
  for (const std::string method : {"duplicate", "interp", "midpoint"}) {
    const std::string out = "up_" + method + ".ply";
    const CliRun run = run_cli("upsample baseline --method " + method + " " + quoted("low.ply") + " " + quoted(out));
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.err.find(std::to_string(n) + " -> "), std::string::npos) << run.err;
    const auto up = lidar::read_point_file(file(out));
    lidar::RingUpsampleOptions o;
    o.method = lidar::parse_upsample_method(method);
    const auto expected = lidar::upsample_rings(low.points, rings.ring, o);
    ASSERT_EQ(up.points.rows(), expected.points.rows()) << method;
    EXPECT_TRUE(up.points == expected.points) << method;
    EXPECT_EQ(lidar::rings_from_column(up.extras, up.extra_names).ring, expected.ring) << method;
    if (method == "duplicate") EXPECT_EQ(up.points.rows(), 2 * n);
    else EXPECT_GT(up.points.rows(), n + n / 2) << method;  // all rings but the lowest add ~ one point per point
    EXPECT_NE(std::find(up.extra_names.begin(), up.extra_names.end(), "reflectance"), up.extra_names.end());
  }
}

// `pcdist decimate` writes KITTI .bin (4 floats, rings from firing order): read without flags. A 5-float
// .bin (x y z intensity ring, nuScenes-like) is read with --fields 5 and its ring column used.
TEST_F(UpsampleBaselineCommand, BinInputWithAndWithoutItsRingColumn) {
  const CliRun plain = run_cli("upsample baseline --method duplicate " + quoted("low.bin") + " " + quoted("up4.bin"));
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(lidar::read_point_file(file("up4.bin")).points.rows(), 2 * lidar::read_point_file(file("low.bin")).points.rows());
  lidar::WriteOptions five_out;
  five_out.bin_fields = 5;
  lidar::write_point_file(file("low5.bin"), lidar::read_point_file(file("low.ply")), five_out);
  const CliRun run = run_cli("upsample baseline --method duplicate --fields 5 " + quoted("low5.bin") + " " + quoted("up.bin"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  lidar::ReadOptions five;
  five.bin_fields = 5;
  const auto low = lidar::read_point_file(file("low5.bin"), five);
  const auto up = lidar::read_point_file(file("up.bin"), five);
  EXPECT_EQ(up.points.rows(), 2 * low.points.rows());
  EXPECT_EQ(up.extra_names, low.extra_names);
  const auto interp = run_cli("upsample baseline --method interp --beams hdl64 --fields 5 " + quoted("low5.bin") + " " + quoted("up.xyz"));
  EXPECT_EQ(interp.exit_code, 0) << interp.err;
}

TEST_F(UpsampleBaselineCommand, BadInputExitsTwoWithOneLine) {
  const std::string io = quoted("low.ply") + " " + quoted("o.ply");
  expect_bad("--method bicubic " + io, "--method");
  expect_bad("--method interp " + quoted("none.ply") + " " + quoted("o.ply"), "none.ply");
  expect_bad("--method interp --beams vlp16 " + io, "--beams must be none, hdl64, waymo64 or hdl32, got 'vlp16'");
  expect_bad("--method interp --depth-tolerance 1.5 " + io, "--depth-tolerance");
  expect_bad("--method interp --azimuth-window 0 " + io, "--azimuth-window");
  expect_bad("--method interp --rings sideways " + io, "ring source");
  expect_bad("--method interp " + quoted("low.ply") + " " + quoted("o.las"), "unknown point-file extension");
  // the raw scan's firing-order ids are consecutive, not the original beam ids of a decimated scan
  expect_bad("--method interp --beams hdl64 " + quoted("scan.bin") + " " + quoted("o.ply"), "original beam ids");
  const CliRun run = run_cli("upsample baseline " + io);  // --method is required
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--method"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace pcdist::testing

// --fields and --ring-field through every command that reads points: a 5-float nuScenes-like .bin (x y z intensity
// ring) decimated, upsampled and evaluated with --fields 5; read as 4 floats it is refused (size) or warned about.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "pcdist/lidar/point_file.hpp"
#include "support/run_cli.hpp"

namespace pcdist::testing {
namespace {

/// 8 rings of `per_ring` points on a wall 10 m away, firing order, ring ids 0..7 in field 4, intensity in field 3.
void write_nuscenes(const std::string& path, int per_ring) {
  std::ofstream out(path, std::ios::binary);
  const double deg = std::numbers::pi / 180;
  for (int b = 0; b < 8; ++b)
    for (int s = 0; s < per_ring; ++s) {
      const double az = (-20.0 + 40.0 * s / per_ring + 0.05 * b) * deg, e = (-1.0 - 1.5 * b) * deg, r = 10.0;
      const float rec[5] = {static_cast<float>(r * std::cos(az)), static_cast<float>(r * std::sin(az)),
                            static_cast<float>(r * std::tan(e)), static_cast<float>(17 + 3 * b), static_cast<float>(b)};
      out.write(reinterpret_cast<const char*>(rec), sizeof rec);
    }
}

class PointFields : public ::testing::Test {
 protected:
  ScratchDir dir{"pcdist_fields"};
  std::string gt = dir.file("gt.bin");
  void SetUp() override { write_nuscenes(gt, 100); }  // 800 points: 16000 bytes, also a multiple of 16
};

TEST_F(PointFields, FiveFieldScanThroughDecimateUpsampleAndEvaluate) {
  const std::string low = dir.file("low.bin"), up = dir.file("up.bin");
  const CliRun d = run_cli("decimate '" + gt + "' '" + low + "' --fields 5");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  EXPECT_EQ(d.err.find("warning"), std::string::npos) << d.err;
  lidar::ReadOptions five;
  five.bin_fields = 5;
  const auto l = lidar::read_point_file(low, five);
  ASSERT_EQ(l.points.rows(), 400);  // rings 0 2 4 6, ids kept in the ring field
  for (Eigen::Index i = 0; i < l.points.rows(); ++i) EXPECT_EQ(static_cast<int>(l.extras(i, 1)) % 2, 0);
  const CliRun u = run_cli("upsample baseline --method interp '" + low + "' '" + up + "' --fields 5 --ring-field 4");
  ASSERT_EQ(u.exit_code, 0) << u.err;
  // the low scan scored against the ground truth: its points are ground-truth points, so every kept-ring point is
  // recalled and the dropped rings (1 3 5 7, 400 points) are what is missing
  const CliRun e = run_cli("evaluate '" + low + "' '" + gt + "' --fields 5 --ring-field 4 --format json --emd-points 256");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const auto j = nlohmann::json::parse(e.out);
  EXPECT_EQ(j["dropped_rings"]["points"].get<int>(), 400);
  EXPECT_EQ(j["kept_rings"]["points"].get<int>(), 400);
  EXPECT_EQ(j["kept_rings"]["recall"]["0.05"].get<double>(), 1.0);
  EXPECT_EQ(j["points_in_files"]["truth"].get<int>(), 800);
  // interp makes rings 1 3 5 on the wall (between kept rings 0 2 4 6); ring 7, below the lowest kept ring, gets
  // none: 300 of the 400 dropped-ring points are recovered
  const CliRun e2 = run_cli("evaluate '" + up + "' '" + gt + "' --fields 5 --format json --emd-points 256");
  ASSERT_EQ(e2.exit_code, 0) << e2.err;
  EXPECT_EQ(nlohmann::json::parse(e2.out)["dropped_rings"]["recall"]["0.2"].get<double>(), 0.75);
  // the other readers take --fields too
  for (const std::string& cmd : {"info '" + gt + "'", "distance '" + gt + "' '" + low + "' --metric swd"}) {
    const CliRun r = run_cli(cmd + " --fields 5");
    EXPECT_EQ(r.exit_code, 0) << cmd << "\n" << r.err;
    EXPECT_EQ(r.err.find("warning"), std::string::npos) << cmd << "\n" << r.err;
  }
}

TEST_F(PointFields, FiveFieldScanReadAsFourIsRefusedOrWarnedAbout) {
  // 800 points x 20 bytes = 16000 = 1000 records of 16 bytes: it reads as 4 floats, and both warnings fire
  const CliRun w = run_cli("evaluate '" + gt + "' '" + gt + "' --format json --emd-points 64");
  EXPECT_NE(w.err.find("gt.bin: column 'reflectance' ranges over"), std::string::npos) << w.err;
  EXPECT_NE(w.err.find("are small integers (ring ids?)"), std::string::npos) << w.err;
  // 799 points: 15980 bytes is not a multiple of 16: refused, exit 2, naming the file
  const std::string odd = dir.file("odd.bin");
  {
    std::ifstream in(gt, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(odd, std::ios::binary) << bytes.substr(0, 799 * 20);
  }
  for (const std::string& cmd : {"evaluate '" + odd + "' '" + gt + "'", "decimate '" + odd + "' '" + dir.file("x.bin") + "'",
                                "upsample baseline --method duplicate '" + odd + "' '" + dir.file("y.bin") + "'"}) {
    const CliRun r = run_cli(cmd);
    EXPECT_EQ(r.exit_code, 2) << cmd << "\n" << r.err;
    EXPECT_NE(r.err.find("odd.bin"), std::string::npos) << cmd << "\n" << r.err;
    EXPECT_NE(r.err.find("not a multiple of the record size"), std::string::npos) << cmd << "\n" << r.err;
  }
  const CliRun bad = run_cli("evaluate '" + gt + "' '" + gt + "' --fields 5 --ring-field 2");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--ring-field must be >= 3"), std::string::npos) << bad.err;
  const CliRun beyond = run_cli("evaluate '" + gt + "' '" + gt + "' --fields 5 --ring-field 7");
  EXPECT_EQ(beyond.exit_code, 2);
  EXPECT_NE(beyond.err.find("ring field 7 is not an extra column"), std::string::npos) << beyond.err;
}

}  // namespace
}  // namespace pcdist::testing

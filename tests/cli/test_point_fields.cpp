// --fields and --ring-field through every command that reads points: a 5-float nuScenes-like .bin (x y z intensity
// ring) decimated, upsampled and evaluated with --fields 5; read as 4 floats it is refused (size) or warned about.
// scanstats and calibrate on a 5-float .bin with the ring ids in field 3 (x y z ring intensity): --ring-field 3.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "pcdist/lidar/point_file.hpp"
#include "support/run_cli.hpp"

namespace pcdist::testing {
namespace {

/// 8 rings of `per_ring` points on a wall 10 m away, firing order, ring ids 0..7 in field `ring_field` (4 or 3),
/// intensity 17 + 3 ring (17..38) in the other of fields 3 and 4.
void write_nuscenes(const std::string& path, int per_ring, int ring_field = 4) {
  std::ofstream out(path, std::ios::binary);
  const double deg = std::numbers::pi / 180;
  for (int b = 0; b < 8; ++b)
    for (int s = 0; s < per_ring; ++s) {
      const double az = (-20.0 + 40.0 * s / per_ring + 0.05 * b) * deg, e = (-1.0 - 1.5 * b) * deg, r = 10.0;
      const float rec[5] = {static_cast<float>(r * std::cos(az)), static_cast<float>(r * std::sin(az)),
                            static_cast<float>(r * std::tan(e)), static_cast<float>(ring_field == 4 ? 17 + 3 * b : b),
                            static_cast<float>(ring_field == 4 ? b : 17 + 3 * b)};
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

TEST(PointFieldsScanstats, RingsFromTheRingField) {
  ScratchDir dir{"pcdist_fields_scanstats"};
  write_nuscenes(dir.file("scan.bin"), 100, 3);  // 800 points, all inside scanstats' crop
  const std::string results = dir.file("out");
  const std::string base = "scanstats --kitti '" + dir.path.string() + "' --seeds 1 --results '" + results + "' --fields 5";
  const CliRun run = run_cli(base + " --ring-field 3");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(slurp(std::filesystem::path(results) / "sim_vs_kitti.json"));
  EXPECT_EQ(j["kitti"]["scans"].get<int>(), 1);
  EXPECT_DOUBLE_EQ(j["kitti"]["points_mean"].get<double>(), 800.0);
  EXPECT_EQ(j["kitti"]["rings_visible"].get<int>(), 8);  // ids 0..7 of field 3
  ASSERT_EQ(j["kitti"]["points_per_ring"].size(), 8u);
  for (const auto& n : j["kitti"]["points_per_ring"]) EXPECT_DOUBLE_EQ(n.get<double>(), 100.0);
  EXPECT_NE(j["command"].get<std::string>().find("--fields 5 --ring-field 3"), std::string::npos) << j["command"];
  EXPECT_NE(slurp(std::filesystem::path(results) / "sim_vs_kitti.md").find("ring ids from the ring column"), std::string::npos);
  // without --ring-field, field 4 is the 5-field layout's "ring": the intensities 17..38 read as ring ids
  const CliRun other = run_cli(base);
  ASSERT_EQ(other.exit_code, 0) << other.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(std::filesystem::path(results) / "sim_vs_kitti.json"))["kitti"]["rings_visible"].get<int>(), 39);
  // 16004 bytes: not a multiple of the 20-byte record
  std::ofstream(dir.file("scan.bin"), std::ios::binary | std::ios::app) << std::string(4, '\0');
  const CliRun bad = run_cli(base + " --ring-field 3");
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_NE(bad.err.find("scan.bin"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("not a multiple of the record size"), std::string::npos) << bad.err;
  const CliRun low = run_cli(base + " --ring-field 2");
  EXPECT_EQ(low.exit_code, 2);
  EXPECT_NE(low.err.find("--ring-field must be >= 3"), std::string::npos) << low.err;
}

TEST(PointFieldsCalibrate, FiveFieldScanWithTheRingField) {
  ScratchDir dir{"pcdist_fields_calibrate"};
  const std::string scan = dir.file("scan.bin"), out = dir.file("cal.json");
  write_nuscenes(scan, 24, 3);  // 192 points, rings 0..7 in field 3
  const std::string flags = " --out '" + out + "' --patches 0 --emd-points 64 --ot-points 64 --fields 5 --ring-field 3";
  const CliRun run = run_cli("calibrate '" + scan + "' --rings column" + flags);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(slurp(out));
  const auto& truth = j["whole"]["truth"]["scan.bin"];
  EXPECT_EQ(truth["points"]["truth"].get<int>(), 192);
  EXPECT_EQ(truth["points"]["prediction"].get<int>(), 192);
  EXPECT_EQ(truth["dropped_rings"]["points"].get<int>(), 96);  // --keep even: rings 1 3 5 7 are dropped
  EXPECT_EQ(j["whole"]["duplicate"]["scan.bin"]["points"]["prediction"].get<int>(), 192);  // the 96 kept, twice
  EXPECT_EQ(j["whole"]["ring_missing"]["scan.bin"]["points"]["prediction"].get<int>(), 168);
  // the same file read as 4 floats: 3840 bytes = 240 records of 16, without a ring column
  const CliRun four = run_cli("calibrate '" + scan + "' --rings column --out '" + out + "' --patches 0");
  EXPECT_EQ(four.exit_code, 2);
  EXPECT_NE(four.err.find("scan.bin: the file has no \"ring\" column"), std::string::npos) << four.err;
  // 3844 bytes: not a multiple of the 20-byte record
  std::ofstream(scan, std::ios::binary | std::ios::app) << std::string(4, '\0');
  const CliRun bad = run_cli("calibrate '" + scan + "'" + flags);
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_NE(bad.err.find("scan.bin"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("not a multiple of the record size"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace pcdist::testing

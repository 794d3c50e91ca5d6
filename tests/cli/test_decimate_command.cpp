// `pcdist decimate`: output is the even (odd) rings of the input, same floats, ring column (.bin: the
// input's field count); errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>

#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/rings.hpp"
#include "support/run_cli.hpp"

namespace pcdist::testing {
namespace {

void write_scan(const std::string& path, int rings) {  // firing order, azimuth from the front
  std::ofstream out(path, std::ios::binary);
  const double deg = std::numbers::pi / 180;
  for (int b = 0; b < rings; ++b)
    for (int s = 0; s < 2048; s += 2) {
      const double az = s * 2 * std::numbers::pi / 2048;
      if (az > 40 * deg && az < 320 * deg) continue;
      const double r = 10.0 + b;
      const float rec[4] = {static_cast<float>(r * std::cos(az)), static_cast<float>(r * std::sin(az)),
                            static_cast<float>(-0.1 * b), static_cast<float>(b) / 100.0f};
      out.write(reinterpret_cast<const char*>(rec), sizeof rec);
    }
}

class DecimateCommand : public ::testing::Test {
 protected:
  ScratchDir dir{"pcdist_decimate"};
  std::string scan = dir.file("scan.bin");
  void SetUp() override { write_scan(scan, 10); }
  void expect_bad(const std::string& args, const std::string& needle) {
    const CliRun run = run_cli("decimate " + args);
    EXPECT_EQ(run.exit_code, 2) << args << "\nstderr: " << run.err;
    EXPECT_NE(run.err.find(needle), std::string::npos) << args << "\nstderr: " << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  }
};

// Oracle: the input's rings from firing order, filtered by hand. .ply .pcd .xyz keep the input's ring ids
// in a column; .bin (KITTI: x y z reflectance) keeps the firing order, so the rings found in it are the
// kept rings renumbered 0, 1, ...
TEST_F(DecimateCommand, KeepsTheEvenRingsExactly) {
  const auto in = lidar::read_point_file(scan);
  const auto rings = lidar::rings_from_firing_order(in.points);
  ASSERT_EQ(rings.rings, 10);
  for (const std::string keep : {"even", "odd"}) {
    for (const std::string ext : {"bin", "xyz", "ply", "pcd"}) {
      const std::string out = dir.file("low_" + keep + "." + ext);
      const CliRun run = run_cli("decimate '" + scan + "' '" + out + "' --keep " + keep);
      ASSERT_EQ(run.exit_code, 0) << run.err;
      const auto d = lidar::read_point_file(out);
      const std::vector<std::string> names = ext == "bin" ? std::vector<std::string>{"reflectance"}
                                                          : std::vector<std::string>{"reflectance", "ring"};
      EXPECT_EQ(d.extra_names, names);
      const auto found = lidar::assign_rings(d, lidar::RingSource::automatic);
      ASSERT_EQ(found.ring.size(), static_cast<std::size_t>(d.points.rows())) << ext;
      Eigen::Index k = 0;
      for (Eigen::Index i = 0; i < in.points.rows(); ++i) {
        const int r = rings.ring[static_cast<std::size_t>(i)];
        if ((r % 2 == 0) != (keep == "even")) continue;
        ASSERT_LT(k, d.points.rows());
        EXPECT_TRUE((d.points.row(k).array() == in.points.row(i).array()).all()) << ext << " " << i;
        EXPECT_EQ(d.extras(k, 0), in.extras(i, 0)) << ext << " " << i;  // reflectance
        EXPECT_EQ(found.ring[static_cast<std::size_t>(k)], ext == "bin" ? r / 2 : r) << ext << " " << i;
        ++k;
      }
      EXPECT_EQ(k, d.points.rows());
      EXPECT_LT(d.points.rows(), in.points.rows());
      if (ext == "bin") {
        EXPECT_EQ(std::filesystem::file_size(out), static_cast<std::uintmax_t>(16 * k));
      }
    }
  }
}

// --fields N reads and writes N floats: a nuScenes-like scan (x y z intensity ring, rings in reverse
// firing order so the column and the firing order disagree) keeps its ring column through .bin.
TEST_F(DecimateCommand, FieldsFiveKeepsTheRingField) {
  const auto in = lidar::read_point_file(scan);
  const std::string five = dir.file("scan5.bin"), out = dir.file("low5.bin");
  {
    std::ofstream f(five, std::ios::binary);
    const auto order = lidar::rings_from_firing_order(in.points);
    for (Eigen::Index i = 0; i < in.points.rows(); ++i) {
      const float rec[5] = {in.points(i, 0), in.points(i, 1), in.points(i, 2), in.extras(i, 0),
                            static_cast<float>(9 - order.ring[static_cast<std::size_t>(i)])};
      f.write(reinterpret_cast<const char*>(rec), sizeof rec);
    }
  }
  const CliRun run = run_cli("decimate '" + five + "' '" + out + "' --fields 5");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto src = lidar::read_point_file(five, {.bin_fields = 5});
  const auto d = lidar::read_point_file(out, {.bin_fields = 5});
  ASSERT_EQ(d.extra_names, (std::vector<std::string>{"intensity", "ring"}));
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < src.points.rows(); ++i) {
    if (static_cast<int>(src.extras(i, 1)) % 2 != 0) continue;
    ASSERT_LT(k, d.points.rows());
    EXPECT_TRUE((d.points.row(k).array() == src.points.row(i).array()).all()) << i;
    EXPECT_EQ(d.extras(k, 0), src.extras(i, 0)) << i;
    EXPECT_EQ(d.extras(k, 1), src.extras(i, 1)) << i;
    ++k;
  }
  EXPECT_EQ(k, d.points.rows());
  EXPECT_EQ(std::filesystem::file_size(out), static_cast<std::uintmax_t>(20 * k));
}

// --factor 4: of the 10 rings (firing order) 0, 4, 8 are kept (even) or 1, 5, 9 (odd), every point of them.
TEST_F(DecimateCommand, FactorFourKeepsEveryFourthRing) {
  const auto in = lidar::read_point_file(scan);
  const auto rings = lidar::rings_from_firing_order(in.points);
  for (const auto& [keep, ids] : {std::pair<std::string, std::set<int>>{"even", {0, 4, 8}}, {"odd", {1, 5, 9}}}) {
    const std::string out = dir.file("low4_" + keep + ".xyz");
    const CliRun run = run_cli("decimate '" + scan + "' '" + out + "' --factor 4 --keep " + keep);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const auto d = lidar::read_point_file(out);
    std::set<int> found;
    for (Eigen::Index k = 0; k < d.points.rows(); ++k) found.insert(static_cast<int>(d.extras(k, 1)));
    EXPECT_EQ(found, ids) << keep;
    Eigen::Index expected = 0;
    for (const int r : rings.ring) expected += ids.contains(r);
    EXPECT_EQ(d.points.rows(), expected) << keep;
  }
}

TEST_F(DecimateCommand, BadInputExitsTwoWithOneLine) {
  expect_bad("'" + scan + "' '" + dir.file("o.bin") + "' --factor 3", "--factor must be 2, 4 or 8");
  expect_bad("'" + scan + "' '" + dir.file("o.bin") + "' --keep all", "--keep");
  expect_bad("'" + scan + "' '" + dir.file("o.foo") + "'", "unknown point-file extension");
  expect_bad("'" + dir.file("none.bin") + "' '" + dir.file("o.bin") + "'", "cannot open");
  expect_bad("'" + scan + "' '" + dir.file("o.bin") + "' --rings column", "no \"ring\" column");
  expect_bad("'" + scan + "' '" + dir.file("o.bin") + "' --rings magic", "ring source");
  expect_bad("'" + scan + "' '" + dir.file("o.bin") + "' --fields 2", "--fields must be >= 3");
  expect_bad("'" + scan + "' '" + dir.file("o.npy") + "'", "writing npy files is not supported");
  {  // a missing required argument: CLI11's message (plus its help hint), exit 2
    const CliRun run = run_cli("decimate " + std::string("'" + scan + "'"));
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.err.find("OUT"), std::string::npos) << run.err;
  }
}

}  // namespace
}  // namespace pcdist::testing

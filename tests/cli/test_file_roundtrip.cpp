// Every file the suite writes is read by every command that reads point files, without flags:
// `decimate` to .bin .ply .pcd .xyz of a simulated scan (and of a KITTI scan when present), then `info`,
// `distance` against the original and `upsample run` (writing the format it read, read back by `info`);
// and what `simulate`, `patches`, `decimate` and `upsample run` write, read by info, distance, render,
// sensitivity --input and patches.
// Oracle for the counts: the original scan read here, its rings from the firing order (the scans have
// no ring column) and the even ones counted by hand. Ring ids: .ply .pcd .xyz carry decimate's ring
// column (the original ids: 0 2 4 ...); .bin (KITTI x y z reflectance) keeps the firing order, from which
// readers find the kept rings renumbered 0 1 2 ...
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/rings.hpp"
#include "support/run_cli.hpp"
#include "support/kitti.hpp"

namespace pcdist::testing {
namespace {

const std::vector<std::string> kFormats = {"bin", "ply", "pcd", "xyz"};

std::string quoted(const std::string& path) { return "'" + path + "'"; }


/// `pcdist ARGS`, which must exit 0; its stdout parsed as JSON when `json`.
nlohmann::json run_ok(const std::string& args, bool json = true) {
  const CliRun run = run_cli(args);
  EXPECT_EQ(run.exit_code, 0) << args << "\nstderr: " << run.err;
  if (run.exit_code != 0 || !json) return {};
  return nlohmann::json::parse(run.out);
}

/// What decimating `scan` (firing-order rings, keep even) must give, counted by hand.
struct Expected {
  Eigen::Index points = 0;                  // kept points
  std::map<int, Eigen::Index> ring_points;  // original ring id -> kept points
};

Expected expected_decimation(const std::string& scan) {
  const auto rings = lidar::rings_from_firing_order(lidar::read_cloud(scan));
  Expected e;
  for (const int r : rings.ring) {
    if (r % 2 != 0) continue;
    ++e.points;
    ++e.ring_points[r];
  }
  return e;
}

/// info's ring_points as the file's format carries them: by original id (column), or renumbered (.bin).
std::vector<Eigen::Index> expected_ring_points(const Expected& e, const std::string& format) {
  std::vector<Eigen::Index> out;
  for (const auto& [id, n] : e.ring_points) {
    if (format != "bin") out.resize(static_cast<std::size_t>(id), 0);  // ids skipped by the column: 0 points
    out.push_back(n);
  }
  return out;
}

class FileRoundTrip : public ::testing::Test {
 protected:
  static inline ScratchDir* dir = nullptr;
  static std::string file(const std::string& name) { return dir->file(name); }
  static std::string low(const std::string& tag, const std::string& format) { return file(tag + "_low." + format); }
  static std::string up(const std::string& tag, const std::string& format) { return file(tag + "_up." + format); }

  // One smoke model, one simulated scan, decimated to every format and upsampled from each (`upsample
  // run` takes ~10 s a scan: the files are made once and shared by the tests).
  static void SetUpTestSuite() {
    dir = new ScratchDir("pcdist_file_roundtrip");
    run_ok("upsample train --config smoke --data sim:1 --epochs 1 --seed 1 --out " + quoted(file("m.pt")), false);
    run_ok("simulate --seed 5 --crop-kitti --out " + quoted(file("sim.bin")), false);
    make_files(file("sim.bin"), "sim", kFormats);
  }
  static void TearDownTestSuite() { delete dir; }

  /// decimate `scan` to every format; upsample run on the decimated file of each of `run_formats`,
  /// writing the same format.
  static void make_files(const std::string& scan, const std::string& tag, const std::vector<std::string>& run_formats) {
    for (const auto& format : kFormats) run_ok("decimate " + quoted(scan) + " " + quoted(low(tag, format)), false);
    for (const auto& format : run_formats) {
      run_ok("upsample run --model " + quoted(file("m.pt")) + " " + quoted(low(tag, format)) + " " +
                 quoted(up(tag, format)),
             false);
    }
  }

  /// info and distance on every decimated file of `scan`; info on run's outputs.
  static void check_round_trips(const std::string& scan, const std::string& tag,
                                const std::vector<std::string>& run_formats) {
    const Expected e = expected_decimation(scan);
    const Eigen::Index original = lidar::read_cloud(scan).rows();
    ASSERT_GT(e.ring_points.size(), 2u);
    const Cloud first = lidar::read_cloud(low(tag, kFormats.front()));  // every format must hold these floats
    for (const auto& format : kFormats) {
      SCOPED_TRACE(tag + " ." + format);
      const auto info = run_ok("info " + quoted(low(tag, format)) + " --format json");
      ASSERT_FALSE(info.is_null());
      EXPECT_EQ(info["points"].get<Eigen::Index>(), e.points);
      EXPECT_EQ(info["rings"].get<std::size_t>(), e.ring_points.size());
      EXPECT_EQ(info["ring_method"], format == "bin" ? "firing_order" : "column");
      EXPECT_EQ(info["ring_points"].get<std::vector<Eigen::Index>>(), expected_ring_points(e, format));

      const auto dist =
          run_ok("distance " + quoted(low(tag, format)) + " " + quoted(scan) + " --metric cd,hd --format json");
      ASSERT_FALSE(dist.is_null());
      EXPECT_EQ(dist["a"]["points"].get<Eigen::Index>(), e.points);
      EXPECT_EQ(dist["b"]["points"].get<Eigen::Index>(), original);
      EXPECT_GT(dist["metrics"]["hd"]["value"].get<double>(), 0.0);  // the dropped rings are missed

      const Cloud points = lidar::read_cloud(low(tag, format));
      EXPECT_TRUE(points.rows() == first.rows() && (points.array() == first.array()).all());
    }
    for (const auto& format : run_formats) {
      SCOPED_TRACE(tag + " upsample run ." + format);
      const auto info = run_ok("info " + quoted(up(tag, format)) + " --format json");
      ASSERT_FALSE(info.is_null());
      EXPECT_EQ(info["points"].get<Eigen::Index>(), 2 * e.points);
    }
  }
};

TEST_F(FileRoundTrip, DecimatedSimulatedScanInEveryFormat) { check_round_trips(file("sim.bin"), "sim", kFormats); }

// upsample run once, from the KITTI layout (.bin), to keep the test short; the simulated scan covers
// every format.
TEST_F(FileRoundTrip, DecimatedKittiScanInEveryFormat) {
  const auto scan = pcdist::testing::kitti_dir() / "000000.bin";
  PCDIST_REQUIRE_KITTI("000000.bin");
  make_files(scan.string(), "kitti", {"bin"});
  check_round_trips(scan.string(), "kitti", {"bin"});
}

// simulate's .bin/.ply/.xyz and patches' four formats, read by the other readers without flags.
TEST_F(FileRoundTrip, SimulateAndPatchesOutputsReadEverywhere) {
  const std::string sim = file("sim.bin");
  for (const std::string format : {"bin", "ply", "xyz"}) {
    SCOPED_TRACE("simulate ." + format);
    const std::string out = file("simulated." + format);
    run_ok("simulate --seed 5 --crop-kitti --out " + quoted(out), false);
    const auto info = run_ok("info " + quoted(out) + " --format json");
    ASSERT_FALSE(info.is_null());
    EXPECT_EQ(info["points"].get<Eigen::Index>(), lidar::read_cloud(sim).rows());
    // simulate's .ply/.xyz carry the simulator's beam index as the ring column: the 64 beams' ids
    EXPECT_EQ(info["ring_method"], format == "bin" ? "firing_order" : "column");
    run_ok("distance " + quoted(out) + " " + quoted(sim) + " --metric cd --format json");
    run_ok("render " + quoted(out) + " --out " + quoted(file("simulated_" + format + ".png")), false);
  }
  for (const auto& format : kFormats) {
    SCOPED_TRACE("patches --ext " + format);
    const std::string out = file("patches_" + format);
    run_ok("patches " + quoted(sim) + " --points 256 --count 1 --ext " + format + " --out " + quoted(out), false);
    const std::string low = out + "/low_0." + format, full = out + "/full_0." + format;
    const auto low_info = run_ok("info " + quoted(low) + " --format json");
    const auto full_info = run_ok("info " + quoted(full) + " --format json");
    ASSERT_FALSE(low_info.is_null() || full_info.is_null());
    EXPECT_EQ(low_info["points"].get<int>(), 256);
    EXPECT_EQ(full_info["points"].get<int>(), 512);
    // .ply .pcd .xyz patches carry the ring ids (only even ones in the low patch); .bin patches cannot
    EXPECT_EQ(low_info["ring_method"], format == "bin" ? "firing_order" : "column");
    if (format != "bin") {
      const auto ring_points = low_info["ring_points"].get<std::vector<int>>();
      for (std::size_t r = 1; r < ring_points.size(); r += 2) EXPECT_EQ(ring_points[r], 0) << r;
    }
    run_ok("distance " + quoted(low) + " " + quoted(full) + " --metric cd,hd --format json");
    run_ok("render " + quoted(full) + " --out " + quoted(out + "/full.png"), false);
    run_ok("sensitivity --perturbation jitter --input " + quoted(full) +
               " --points 200 --levels 2 --repeats 1 --metrics cd --out " + quoted(out + "/s.json"),
           false);
  }
}

// render, sensitivity --input and patches read decimate's and upsample run's files of every format.
TEST_F(FileRoundTrip, DecimateAndRunOutputsReadByTheOtherReaders) {
  for (const auto& format : kFormats) {
    SCOPED_TRACE(format);
    for (const auto& in : {low("sim", format), up("sim", format)}) {
      run_ok("render " + quoted(in) + " --out " + quoted(in + ".png"), false);
      run_ok("sensitivity --perturbation jitter --input " + quoted(in) +
                 " --points 300 --levels 2 --repeats 1 --metrics cd --out " + quoted(in + ".json"),
             false);
    }
    // patches needs kept and dropped rings: the .bin's renumbered rings have both; the column of even
    // ids has no odd (dropped) ring, which patches reports after reading the file
    const CliRun patches =
        run_cli("patches " + quoted(low("sim", format)) + " --points 256 --out " + quoted(file("p_" + format)));
    if (format == "bin") {
      EXPECT_EQ(patches.exit_code, 0) << patches.err;
    } else {
      EXPECT_EQ(patches.exit_code, 2);
      EXPECT_NE(patches.err.find("on dropped rings, the scan has " +
                                 std::to_string(lidar::read_cloud(low("sim", format)).rows()) + " and 0"),
                std::string::npos)
          << patches.err;
    }
  }
}

}  // namespace
}  // namespace pcdist::testing

// `pcdist upsample`: train (smoke) -> run on a whole decimated scan -> eval JSON -> bench; bad inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iterator>
#include <set>
#include <utility>
#include <algorithm>
#include <string>
#include <fstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "pcdist/lidar/patch_partition.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "support/run_cli.hpp"

namespace pcdist::testing {
namespace {

class UpsampleCommand : public ::testing::Test {
 protected:
  static inline ScratchDir* dir = nullptr;
  static std::string file(const std::string& name) { return dir->file(name); }
  static void SetUpTestSuite() {
    dir = new ScratchDir("pcdist_upsample_cli");
    const auto t = run_cli("upsample train --loss swd --config smoke --data sim:1 --epochs 2 --seed 1 --out '" +
                           file("m.pt") + "'");
    ASSERT_EQ(t.exit_code, 0) << t.err;
    const auto s = run_cli("simulate --seed 5 --crop-kitti --out '" + file("scan.bin") + "'");
    ASSERT_EQ(s.exit_code, 0) << s.err;
    const auto d = run_cli("decimate '" + file("scan.bin") + "' '" + file("low.ply") + "'");
    ASSERT_EQ(d.exit_code, 0) << d.err;
  }
  static void TearDownTestSuite() { delete dir; }
  /// The rows `rows` of `scan` (points and extra columns) as a point file of their own.
  static lidar::PointFile rows_of(const lidar::PointFile& scan, const std::vector<Eigen::Index>& rows) {
    lidar::PointFile f;
    const auto n = static_cast<Eigen::Index>(rows.size());
    f.points.resize(n, 3);
    f.extra_names = scan.extra_names;
    f.extras.resize(n, scan.extras.cols());
    for (Eigen::Index j = 0; j < n; ++j) {
      f.points.row(j) = scan.points.row(rows[static_cast<std::size_t>(j)]);
      f.extras.row(j) = scan.extras.row(rows[static_cast<std::size_t>(j)]);
    }
    return f;
  }
  /// The first tile (patch k, tile t) of `p` whose points lie on two scan lines or more (`upsample run` needs two).
  static std::pair<std::size_t, std::size_t> tile_on_two_lines(const lidar::PointFile& low, const lidar::PatchPartition& p) {
    const auto ring_col = std::find(low.extra_names.begin(), low.extra_names.end(), "ring") - low.extra_names.begin();
    EXPECT_LT(ring_col, static_cast<std::ptrdiff_t>(low.extra_names.size()));
    for (std::size_t k = 0; k < p.patches.size(); ++k)
      for (std::size_t t = 0; t < p.tiles[k].size(); ++t) {
        std::set<float> rings;
        for (const auto row : p.tiles[k][t]) rings.insert(low.extras(row, ring_col));
        if (rings.size() >= 2) return {k, t};
      }
    ADD_FAILURE() << "no tile spans two scan lines";
    return {0, 0};
  }
  void expect_bad(const std::string& args, const std::string& needle) {
    const CliRun run = run_cli("upsample " + args);
    EXPECT_EQ(run.exit_code, 2) << args << "\nstderr: " << run.err;
    EXPECT_NE(run.err.find(needle), std::string::npos) << args << "\nstderr: " << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  }
};

TEST_F(UpsampleCommand, TrainWritesCheckpointAndLog) {
  EXPECT_TRUE(std::filesystem::exists(file("m.pt")));
  std::ifstream log(file("m.pt.jsonl"));
  std::vector<nlohmann::json> lines;
  for (std::string line; std::getline(log, line);) lines.push_back(nlohmann::json::parse(line));
  // the provenance line, the untrained model's validation (epoch 0), then one line per epoch with its loss
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0]["event"], "start");
  EXPECT_EQ(lines[0]["loss"], "swd");
  EXPECT_EQ(lines[1]["epoch"], 0);
  for (int e = 1; e <= 2; ++e) {
    EXPECT_EQ(lines[static_cast<std::size_t>(e) + 1]["epoch"], e);
    EXPECT_TRUE(lines[static_cast<std::size_t>(e) + 1].contains("loss"));
  }
}

TEST_F(UpsampleCommand, RunDoublesAWholeScan) {
  const auto r = run_cli("upsample run --model '" + file("m.pt") + "' '" + file("low.ply") + "' '" + file("up.ply") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto low = lidar::read_cloud(file("low.ply")), up = lidar::read_cloud(file("up.ply"));
  EXPECT_EQ(up.rows(), 2 * low.rows());
  EXPECT_TRUE(up.allFinite());
}

// The native patch protocol: one file per patch of 256 input points, each the network's outputs on the
// patch's four 64-point tiles; a tile's rows are what the model gives that tile as a whole scan of its own.
TEST_F(UpsampleCommand, NativePatchesRunEachTileAlone) {
  const auto r = run_cli("upsample run --model '" + file("m.pt") + "' --native-patches 256 '" + file("low.ply") + "' '" +
                         file("native") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto low = lidar::read_point_file(file("low.ply"));
  const auto p = lidar::partition_patches(low.points, 256, 64);
  ASSERT_GE(p.patches.size(), 2u);
  for (std::size_t k = 0; k < p.patches.size(); ++k)
    EXPECT_EQ(lidar::read_cloud(file("native/low_" + std::to_string(k) + ".ply")).rows(), 512);
  EXPECT_FALSE(std::filesystem::exists(file("native/low_" + std::to_string(p.patches.size()) + ".ply")));
  // any tile; `upsample run` needs one that spans two scan lines
  const auto [k, t] = tile_on_two_lines(low, p);
  lidar::write_point_file(file("tile.ply"), rows_of(low, p.tiles[k][t]));
  const auto alone = run_cli("upsample run --model '" + file("m.pt") + "' '" + file("tile.ply") + "' '" + file("tile_up.ply") + "'");
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  const Cloud expected = lidar::read_cloud(file("tile_up.ply"));
  const Cloud got = lidar::read_cloud(file("native/low_" + std::to_string(k) + ".ply")).middleRows(128 * static_cast<Eigen::Index>(t), 128);
  ASSERT_EQ(expected.rows(), 128);
  EXPECT_LT((got - expected).cwiseAbs().maxCoeff(), 1e-4f);
  expect_bad("run --model '" + file("m.pt") + "' --native-patches 100 '" + file("low.ply") + "' '" + file("n2") + "'",
             "cannot be cut into the model's tiles of 64");
  expect_bad("run --model '" + file("m.pt") + "' --native-patches -1 '" + file("low.ply") + "' '" + file("n2") + "'",
             "--native-patches must be >= 0");
}

// A base-interp model gets its interp partners from the whole scan in the native protocol too, as in training:
// at a learning rate of 1e-9 the model is still the interp baseline (output row 2i + 1 = partner i), so every
// native new point equals the whole-scan run's (rows 2i, 2i + 1 of input row i), and a tile run as a scan of its
// own, whose partners are found among its 64 points only, differs.
TEST_F(UpsampleCommand, NativePatchesTakeInterpPartnersFromTheWholeScan) {
  const auto trained = run_cli("upsample train --loss cd --config smoke --data sim:1 --epochs 1 --base interp "
                               "--learning-rate 1e-9 --seed 1 --out '" + file("interp.pt") + "'");
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  const std::string model = "upsample run --model '" + file("interp.pt") + "' ";
  ASSERT_EQ(run_cli(model + "--native-patches 256 '" + file("low.ply") + "' '" + file("native_interp") + "'").exit_code, 0);
  ASSERT_EQ(run_cli(model + "'" + file("low.ply") + "' '" + file("whole_interp.ply") + "'").exit_code, 0);
  const auto low = lidar::read_point_file(file("low.ply"));
  const Cloud whole = lidar::read_cloud(file("whole_interp.ply"));
  ASSERT_EQ(whole.rows(), 2 * low.points.rows());
  const auto p = lidar::partition_patches(low.points, 256, 64);
  for (std::size_t patch = 0; patch < p.patches.size(); ++patch) {
    const Cloud out = lidar::read_cloud(file("native_interp/low_" + std::to_string(patch) + ".ply"));
    ASSERT_EQ(out.rows(), 512);
    for (std::size_t tile = 0; tile < p.tiles[patch].size(); ++tile)
      for (std::size_t j = 0; j < p.tiles[patch][tile].size(); ++j) {
        const auto row = static_cast<Eigen::Index>(128 * tile + 2 * j);
        const Eigen::Index i = p.tiles[patch][tile][j];
        ASSERT_LT((out.row(row) - low.points.row(i)).cwiseAbs().maxCoeff(), 1e-5f) << patch << " " << tile << " " << j;
        ASSERT_LT((out.row(row + 1) - whole.row(2 * i + 1)).cwiseAbs().maxCoeff(), 1e-4f) << patch << " " << tile << " " << j;
      }
  }
  // a tile as a scan of its own: some of its partners change
  const auto [k, t] = tile_on_two_lines(low, p);
  lidar::write_point_file(file("tile_interp.ply"), rows_of(low, p.tiles[k][t]));
  ASSERT_EQ(run_cli(model + "'" + file("tile_interp.ply") + "' '" + file("tile_interp_up.ply") + "'").exit_code, 0);
  const Cloud alone = lidar::read_cloud(file("tile_interp_up.ply"));
  const Cloud native = lidar::read_cloud(file("native_interp/low_" + std::to_string(k) + ".ply"))
                           .middleRows(128 * static_cast<Eigen::Index>(t), 128);
  EXPECT_GT((alone - native).cwiseAbs().maxCoeff(), 1e-2f);
}

TEST_F(UpsampleCommand, EvalJson) {
  const auto r = run_cli("upsample eval --model '" + file("m.pt") + "' --data sim:1 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["loss"], "swd");
  EXPECT_EQ(j["split"], "val");
  EXPECT_EQ(j["per_patch"].size(), j["patches"].get<std::size_t>());
  for (const char* k : {"cd", "hd", "emd", "swd", "cd_m2", "hd_m", "emd_m", "swd_m", "fidelity", "coverage"})
    EXPECT_GE(j["overall"][k].get<double>(), 0.0) << k;
  EXPECT_LE(j["overall"]["coverage"].get<double>(), 1.0);
}

TEST_F(UpsampleCommand, Bench) {
  const auto r = run_cli("upsample bench --config smoke --points 256 --repeats 1 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(nlohmann::json::parse(r.out)["forward_seconds"].get<double>(), 0.0);
}

TEST_F(UpsampleCommand, RingRefinerTrainsAndRuns) {
  const auto t = run_cli("upsample train --model ring --data sim:1 --epochs 1 --out '" + file("ring.pt") + "'");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("train: ring refiner"), std::string::npos) << t.out;
  const auto r = run_cli("upsample run --model '" + file("ring.pt") + "' '" + file("low.ply") + "' '" + file("up_ring.ply") + "'");
  expect_bad("run --model '" + file("ring.pt") + "' --native-patches 1024 '" + file("low.ply") + "' '" + file("n3") + "'",
             "is not a patch network");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto low = lidar::read_point_file(file("low.ply")).points;
  const auto up = lidar::read_point_file(file("up_ring.ply")).points;
  EXPECT_GT(up.rows(), low.rows());  // interp's new points, corrected: one per kept point with a ring below
  EXPECT_LE(up.rows(), 2 * low.rows());
  EXPECT_TRUE(up.topRows(low.rows()).isApprox(low, 0.0));
  const auto c = run_cli("upsample train --model ring --loss swd --loss-option p=2 --patience 2 --data sim:1 --epochs 1 --out '" +
                         file("ring_swd.pt") + "'");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.out.find("loss swd"), std::string::npos) << c.out;
  std::ifstream log(file("ring_swd.pt") + ".jsonl");
  std::string first;
  std::getline(log, first);
  EXPECT_EQ(nlohmann::json::parse(first)["loss_options"]["p"], 2);
  expect_bad("train --model ring --loss nope --out '" + file("x.pt") + "'", "--loss for --model ring must be huber or one of");
  expect_bad("train --model ring --loss-option p=2 --out '" + file("x.pt") + "'", "--loss-option applies to a set loss");
  expect_bad("train --model ring --loss swd --loss-option p=3 --out '" + file("x.pt") + "'", "--loss-option 'p=3'");
  expect_bad("train --model ring --patience -1 --out '" + file("x.pt") + "'", "--patience must be >= 0");
  expect_bad("train --patience 2 --out '" + file("x.pt") + "'", "--patience applies to --model ring only");
  expect_bad("train --model ring --factor 3 --out '" + file("x.pt") + "'", "--factor must be 2, 4 or 8, got 3");
  expect_bad("train --factor 4 --out '" + file("x.pt") + "'", "--factor applies to --model ring only");
  expect_bad("train --model ring --resume --out '" + file("x.pt") + "'", "--resume does not apply to --model ring");
}

TEST_F(UpsampleCommand, BaselinesTrainWithTheirPublishedLossAndRun) {
  const auto t = run_cli("upsample train --model 3pu --config smoke --data sim:1 --epochs 1 --out '" + file("3pu.pt") + "'");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("model 3pu loss cd"), std::string::npos) << t.out;
  const auto r = run_cli("upsample run --model '" + file("3pu.pt") + "' '" + file("low.ply") + "' '" + file("up_3pu.ply") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // PU-Net's rows are not tied to input points: the whole scan is merged by nearest input point
  const auto pn = run_cli("upsample train --model punet --config smoke --data sim:1 --epochs 1 --out '" + file("punet.pt") + "'");
  ASSERT_EQ(pn.exit_code, 0) << pn.err;
  const auto rp = run_cli("upsample run --model '" + file("punet.pt") + "' '" + file("low.ply") + "' '" + file("up_punet.xyz") + "'");
  ASSERT_EQ(rp.exit_code, 0) << rp.err;
  const auto low = lidar::read_point_file(file("low.ply")), up = lidar::read_point_file(file("up_punet.xyz"));
  EXPECT_GT(up.points.rows(), low.points.rows());
  EXPECT_LE(up.points.rows(), 2 * low.points.rows());
  EXPECT_TRUE(up.points.allFinite());
  // any comparison network can be given the interp base and the sensor features (the checkpoint and its log say so)
  const auto g = run_cli("upsample train --model pugan --config smoke --data sim:1 --epochs 1 --base interp --sensor-features true --out '" +
                         file("pugan_interp.pt") + "'");
  ASSERT_EQ(g.exit_code, 0) << g.err;
  std::ifstream log(file("pugan_interp.pt.jsonl"));
  std::string first;
  std::getline(log, first);
  const auto start = nlohmann::json::parse(first);
  EXPECT_EQ(start["config"]["base"], "interp") << first;
  EXPECT_EQ(start["config"]["sensor_features"], true) << first;
  const auto rg = run_cli("upsample run --model '" + file("pugan_interp.pt") + "' '" + file("low.ply") + "' '" + file("up_pugan.xyz") + "'");
  ASSERT_EQ(rg.exit_code, 0) << rg.err;
  const auto up_gan = lidar::read_point_file(file("up_pugan.xyz"));
  EXPECT_GT(up_gan.points.rows(), low.points.rows());
  EXPECT_TRUE(up_gan.points.allFinite());
  const auto a = run_cli("upsample train --model fcae --loss swd --config smoke --data sim:1 --epochs 1 --out '" + file("ae.pt") + "'");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  expect_bad("run --model '" + file("ae.pt") + "' '" + file("low.ply") + "' '" + file("o.ply") + "'", "is an autoencoder");
  // export drops the optimiser state: a smaller file that upsamples exactly as the original
  const auto x = run_cli("upsample export --model '" + file("3pu.pt") + "' --out '" + file("3pu_small.pt") + "'");
  ASSERT_EQ(x.exit_code, 0) << x.err;
  EXPECT_LT(std::filesystem::file_size(file("3pu_small.pt")), std::filesystem::file_size(file("3pu.pt")) / 2);
  const auto r2 = run_cli("upsample run --model '" + file("3pu_small.pt") + "' '" + file("low.ply") + "' '" + file("up_3pu_small.ply") + "'");
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  std::ifstream fa(file("up_3pu.ply"), std::ios::binary), fb(file("up_3pu_small.ply"), std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(fa), {}), std::string(std::istreambuf_iterator<char>(fb), {}));
  expect_bad("export --model '" + file("3pu.pt") + "'", "--out OUT.pt are required");
  const auto b = run_cli("upsample bench --config smoke --model pugan --points 64 --repeats 1 --format json");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_NE(b.out.find("\"model\": \"pugan\""), std::string::npos) << b.out;
}

TEST_F(UpsampleCommand, BadInputs) {
  expect_bad("run --model '" + file("absent.pt") + "' '" + file("low.ply") + "' '" + file("o.ply") + "'", "cannot open");
  expect_bad("eval --model '" + file("m.pt") + "' --expect-config paper", "configuration 'smoke'");
  std::ofstream(file("empty.xyz")) << "# nothing\n";
  expect_bad("run --model '" + file("m.pt") + "' '" + file("empty.xyz") + "' '" + file("o.ply") + "'", "empty.xyz");
  {
    std::ofstream blob(file("blob.xyz"));
    // one sweep with growing azimuth and scattered heights: a single "ring", no scan lines
    for (int i = 0; i < 300; ++i)
      blob << 10 * std::cos(i * 0.003) << ' ' << 10 * std::sin(i * 0.003) << ' ' << (i * 7 % 13) * 0.1 << '\n';
  }
  expect_bad("run --model '" + file("m.pt") + "' '" + file("blob.xyz") + "' '" + file("o.ply") + "'", "no scan lines");
  std::ofstream(file("junk.pt")) << "junk";
  expect_bad("eval --model '" + file("junk.pt") + "'", "not a pcdist upsampler checkpoint");
  expect_bad("train --loss l2 --out '" + file("x.pt") + "'", "unknown loss");
  expect_bad("train --config huge --out '" + file("x.pt") + "'", "unknown upsampler config");
  expect_bad("train --data waymo --out '" + file("x.pt") + "'", "--data");
  expect_bad("train --model mesh --out '" + file("x.pt") + "'", "--model must be ring or one of points, punet, 3pu, pugan, fcae");
  expect_bad("train --model punet --loss cd --out '" + file("x.pt") + "'", "--loss does not apply to --model punet");
  expect_bad("train --model fcae --base interp --out '" + file("x.pt") + "'", "do not apply to --model fcae");
  expect_bad("train --model 3pu --sensor-features maybe --out '" + file("x.pt") + "'", "--sensor-features must be true or false, got 'maybe'");
  expect_bad("train --model ring --sensor-features true --out '" + file("x.pt") + "'", "--sensor-features does not apply to --model ring");
  expect_bad("bench --model pointnet", "--model must be one of");
  expect_bad("train --learning-rate 2 --out '" + file("x.pt") + "'", "--learning-rate must be in (0, 1)");
  expect_bad("train --learning-rate -1e-3 --out '" + file("x.pt") + "'", "--learning-rate must be in (0, 1)");
  expect_bad("train --lr-schedule step --out '" + file("x.pt") + "'", "--lr-schedule must be constant or cosine");
  expect_bad("train --base mean --out '" + file("x.pt") + "'", "--base must be duplicate or interp");
  expect_bad("train --force --out '" + file("x.pt") + "'", "--force only applies with --resume");
  // a resume the checkpoint's provenance refuses (another seed) names the flag that forces it; m.pt is unchanged
  expect_bad("train --loss swd --config smoke --data sim:1 --epochs 2 --seed 2 --resume --out '" + file("m.pt") + "'",
             "(use --force to resume anyway)");
  expect_bad("eval --model '" + file("m.pt") + "' --data sim:1 --split test", "--split must be val, train or all, got 'test'");
  expect_bad("train --threads -1 --out '" + file("x.pt") + "'", "--threads must be >= 0");
  expect_bad("train --loss cd --loss-option squared --out '" + file("x.pt") + "'", "expected NAME=VALUE");
  expect_bad("train --loss cd --loss-option projections=5 --out '" + file("x.pt") + "'", "an option of cd");
  expect_bad("train --loss swd --loss-option p=3 --out '" + file("x.pt") + "'", "--loss-option 'p=3'");
  // resuming with another loss is refused naming what differs, and --force is not a way around a different network
  expect_bad("train --loss cd --config smoke --data sim:1 --epochs 3 --seed 1 --resume --out '" + file("m.pt") + "'", "loss");
}

// Named splits: an unknown split name, a listed scan without its file, and a splits file that cannot be read
// exit 2 naming what is wrong.
TEST_F(UpsampleCommand, NamedSplitErrors) {
  expect_bad("train --train-split dev --out '" + file("x.pt") + "'", "--train-split must be one of train, validation, test, got 'dev'");
  expect_bad("eval --model '" + file("m.pt") + "' --val-split val", "--val-split must be one of train, validation, test, got 'val'");
  expect_bad("train --val-split train --out '" + file("x.pt") + "'", "--train-split and --val-split must differ");
  std::filesystem::create_directories(file("kitti"));
  std::ofstream(file("splits.json")) << R"({"kitti": {"train": ["000009"], "validation": ["000010"]}})";
  expect_bad("train --config smoke --data 'kitti:" + file("kitti") + "' --splits '" + file("splits.json") + "' --out '" +
                 file("x.pt") + "'",
             "split 'train' lists 000009, which is not there");
  expect_bad("train --config smoke --splits '" + file("absent.json") + "' --out '" + file("x.pt") + "'", "absent.json: cannot open");
}

}  // namespace
}  // namespace pcdist::testing

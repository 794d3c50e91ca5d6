// The ScanUpsampler implementations: the ring baselines against lidar::upsample_rings and by hand, a patch
// network opened by open_upsampler against the network loaded by load_model, and the factory's errors.
#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>
#include <string>

#include <torch/torch.h>

#include "pcdist/lidar/decimation.hpp"
#include "pcdist/upsampler/checkpoint.hpp"
#include "pcdist/upsampler/evaluation.hpp"
#include "pcdist/upsampler/inference.hpp"
#include "pcdist/upsampler/losses.hpp"
#include "pcdist/upsampler/network.hpp"
#include "pcdist/upsampler/open_upsampler.hpp"
#include "pcdist/upsampler/patch_network_upsampler.hpp"
#include "pcdist/upsampler/ring_baseline_upsampler.hpp"
#include "support/message_of.hpp"
#include "support/run_cli.hpp"

namespace pcdist::upsampler {
namespace {

using pcdist::testing::message_of;
using pcdist::testing::ScratchDir;

/// The even rings of a held-out simulated scan: a low-resolution scan and its ring ids.
struct LowScan {
  Cloud points;
  std::vector<int> ring;
};
LowScan low_scan() {
  const auto split = load_scans(parse_data_spec("sim:1"));
  const ScanData& scan = split.val.front();
  const auto kept = lidar::decimate_indices(scan.ring, lidar::KeepRings::even);
  LowScan low;
  low.points.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t i = 0; i < kept.size(); ++i) {
    low.points.row(static_cast<Eigen::Index>(i)) = scan.points.row(kept[i]);
    low.ring.push_back(scan.ring[static_cast<std::size_t>(kept[i])]);
  }
  return low;
}

TEST(ScanUpsamplers, RingBaselinesAreUpsampleRings) {
  const LowScan low = low_scan();
  for (const auto method : {lidar::UpsampleMethod::duplicate, lidar::UpsampleMethod::interp, lidar::UpsampleMethod::midpoint}) {
    lidar::RingUpsampleOptions o;
    o.method = method;
    const RingBaselineUpsampler baseline(o);
    const ScanUpsampler& as_interface = baseline;
    UpsampleStats stats;
    const Cloud out = as_interface.upsample(low.points, low.ring, &stats);
    const auto expected = lidar::upsample_rings(low.points, low.ring, o);
    EXPECT_TRUE(out.isApprox(expected.points, 0.0)) << lidar::to_string(method);
    EXPECT_EQ(stats.input_points, low.points.rows());
    EXPECT_EQ(stats.output_points, out.rows());
    EXPECT_EQ(stats.patches, 1);
    EXPECT_EQ(baseline.info().upsamples_pairs, method == lidar::UpsampleMethod::duplicate);
  }
  // duplicate by hand: the input, then every point again
  lidar::RingUpsampleOptions o;
  o.method = lidar::UpsampleMethod::duplicate;
  const Cloud twice = RingBaselineUpsampler(o).upsample(low.points, low.ring);
  ASSERT_EQ(twice.rows(), 2 * low.points.rows());
  EXPECT_TRUE(twice.topRows(low.points.rows()).isApprox(low.points, 0.0));
  EXPECT_TRUE(twice.bottomRows(low.points.rows()).isApprox(low.points, 0.0));
  EXPECT_EQ(RingBaselineUpsampler(o).info().name, "baseline: input duplicated");
  EXPECT_EQ(RingBaselineUpsampler().info().name, "baseline: interp");
}

TEST(ScanUpsamplers, DuplicatePairsAreEachInputRowTwice) {
  PatchPair p;
  p.input.resize(3, 3);
  p.input << 0, 1, 2, 3, 4, 5, 6, 7, 8;
  lidar::RingUpsampleOptions o;
  o.method = lidar::UpsampleMethod::duplicate;
  const Cloud pred = RingBaselineUpsampler(o).upsample_pair({p}, 0);
  ASSERT_EQ(pred.rows(), 6);
  for (Eigen::Index r = 0; r < 3; ++r) {
    EXPECT_TRUE(pred.row(2 * r).isApprox(p.input.row(r), 0.0));
    EXPECT_TRUE(pred.row(2 * r + 1).isApprox(p.input.row(r), 0.0));
  }
  const std::string e = message_of([&] { (void)RingBaselineUpsampler().upsample_pair({p}, 0); });
  EXPECT_NE(e.find("baseline: interp upsamples whole scans only"), std::string::npos) << e;
}

TEST(ScanUpsamplers, OpenedPatchNetworkIsTheLoadedNetwork) {
  ScratchDir dir("pcdist_scan_upsampler");
  const UpsamplerConfig config = config_by_name("smoke");
  torch::manual_seed(3);
  UpsamplerNet net(config);
  const std::string model = dir.file("m.pt");
  save_checkpoint(model, *net, nullptr, CheckpointMeta{config, "cd", 2, 7, 11, "sim:3"});

  const auto opened = open_upsampler(model);
  ASSERT_NE(dynamic_cast<const PatchNetworkUpsampler*>(opened.get()), nullptr);
  const UpsamplerInfo info = opened->info();
  EXPECT_EQ(info.name, model);
  EXPECT_EQ(info.loss, "cd");
  EXPECT_EQ(info.config, "smoke");
  EXPECT_EQ(info.epochs, 2);
  EXPECT_EQ(info.patch_points, config.patch_points);
  EXPECT_EQ(info.val_patches_per_scan, config.val_patches_per_scan);
  EXPECT_TRUE(info.upsamples_pairs);

  // a pair: what the network load_model rebuilds gives for network_input of it
  const auto split = load_scans(parse_data_spec("sim:1"));
  const auto pairs = make_pairs(split.val, config.patch_points, 2, 5);
  const PatchModelPtr loaded = load_model(model);
  torch::NoGradGuard no_grad;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const Cloud expected = to_cloud(loaded->forward(network_input(config, pairs, {i})), 0);
    EXPECT_TRUE(opened->upsample_pair(pairs, i).isApprox(expected, 0.0)) << i;
  }
  // a whole scan: what upsample_scan (the model file's path) gives, 2N points
  const LowScan low = low_scan();
  UpsampleStats stats;
  const Cloud out = opened->upsample(low.points, low.ring, &stats);
  EXPECT_EQ(out.rows(), 2 * low.points.rows());
  EXPECT_EQ(stats.output_points, out.rows());
  EXPECT_GT(stats.patches, 1);
  EXPECT_TRUE(out.isApprox(upsample_scan(model, low.points, low.ring, nullptr, 1), 0.0));
}

TEST(ScanUpsamplers, OpenUpsamplerErrors) {
  ScratchDir dir("pcdist_scan_upsampler_errors");
  std::string e = message_of([&] { (void)open_upsampler(dir.file("absent.pt")); });
  EXPECT_NE(e.find("absent.pt: cannot open"), std::string::npos) << e;
  std::ofstream(dir.file("junk.pt")) << "junk";
  e = message_of([&] { (void)open_upsampler(dir.file("junk.pt")); });
  EXPECT_NE(e.find("junk.pt: not a pcdist upsampler checkpoint"), std::string::npos) << e;
  // a torch archive with a header of another format
  torch::serialize::OutputArchive archive;
  archive.write("meta", c10::IValue(std::string(R"({"format": "something-else"})")));
  save_archive_atomically(dir.file("other.pt"), archive);
  e = message_of([&] { (void)open_upsampler(dir.file("other.pt")); });
  EXPECT_NE(e.find("other.pt: bad checkpoint header: unknown format"), std::string::npos) << e;
}

}  // namespace
}  // namespace pcdist::upsampler

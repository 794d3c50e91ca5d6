// The input normaliser: a hand-computed case, the clamp, bad input, and `eval` and `run` giving the network
// the same input for the same points (end to end, through their public entry points).
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <string>

#include <torch/torch.h>

#include "pcdist/lidar/point_file.hpp"
#include "pcdist/upsampler/checkpoint.hpp"
#include "pcdist/upsampler/network.hpp"
#include "pcdist/upsampler/evaluation.hpp"
#include "pcdist/upsampler/inference.hpp"
#include "pcdist/upsampler/input_normalizer.hpp"
#include "support/run_cli.hpp"

namespace pcdist::upsampler {
namespace {

using pcdist::testing::ScratchDir;

Cloud rows(std::initializer_list<Eigen::RowVector3f> points) {
  Cloud c(static_cast<Eigen::Index>(points.size()), 3);
  Eigen::Index r = 0;
  for (const auto& p : points) c.row(r++) = p;
  return c;
}

bool bit_identical(const Cloud& a, const Cloud& b) {
  return a.rows() == b.rows() && std::memcmp(a.data(), b.data(), sizeof(float) * static_cast<std::size_t>(a.size())) == 0;
}

TEST(InputNormalizer, HandComputedCase) {
  // centroid (11, 21, 30); distances from it: sqrt 2, sqrt 2, 2 -> radius 2
  const Cloud input = rows({{10, 20, 30}, {12, 20, 30}, {11, 23, 30}});
  const InputNormalizer n = normalizer_of(input);
  EXPECT_EQ(n.centre, Eigen::Vector3d(11, 21, 30));
  EXPECT_EQ(n.scale, 2.0);
  EXPECT_EQ(n.apply(input), rows({{-0.5f, -0.5f, 0}, {0.5f, -0.5f, 0}, {0, 1, 0}}));
  // another cloud (a target) goes through the input's map, and may leave the unit ball
  EXPECT_EQ(n.apply(rows({{15, 21, 28}})), rows({{2, 0, -1}}));
  EXPECT_EQ(n.invert(rows({{2, 0, -1}, {0, 0, 0}})), rows({{15, 21, 28}, {11, 21, 30}}));
  EXPECT_EQ(n.invert(n.apply(input)), input);
}

TEST(InputNormalizer, ClampsTheScaleOfADegenerateInput) {
  const Cloud same = rows({{5, -3, 2}, {5, -3, 2}, {5, -3, 2}});
  const InputNormalizer n = normalizer_of(same);
  EXPECT_EQ(n.scale, kMinInputScale);
  EXPECT_EQ(n.apply(same), Cloud::Zero(3, 3));
  EXPECT_EQ(n.invert(Cloud::Zero(1, 3)), same.topRows(1));
  // a 0.1 mm patch is scaled by 1 mm, not blown up to the unit ball
  const Cloud tiny = rows({{1, 0, 0}, {1.0002f, 0, 0}});
  const InputNormalizer t = normalizer_of(tiny);
  EXPECT_EQ(t.scale, kMinInputScale);
  EXPECT_NEAR(t.apply(tiny).rowwise().norm().maxCoeff(), 0.1, 1e-3);
}

std::string error_of(const Cloud& input) {
  try {
    (void)normalizer_of(input);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(InputNormalizer, RejectsBadInput) {
  EXPECT_NE(error_of(Cloud(0, 3)).find("normalizer_of: cloud input is empty"), std::string::npos) << error_of(Cloud(0, 3));
  Cloud nan = rows({{0, 0, 0}, {1, 1, 1}});
  nan(1, 2) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(error_of(nan).find("normalizer_of: cloud input has a non-finite coordinate"), std::string::npos) << error_of(nan);
}

// `eval` on a patch and `run` on that patch's input points alone (one patch: the whole scan, in its order) give
// bit-identical outputs in metres from a random-weight network. That network is not scale- or
// shift-equivariant, so this holds only if both normalise the input the same way (and map back the same way);
// before the fix, eval normalised by the full patch and the outputs differed by centimetres.
TEST(InputNormalizer, EvalAndRunGiveTheNetworkTheSameInput) {
  ScratchDir dir("pcdist_input_normalizer");
  const UpsamplerConfig config = config_by_name("smoke");
  torch::manual_seed(11);
  UpsamplerNet net(config);
  const std::string model = dir.file("fresh.pt");
  save_checkpoint(model, *net, nullptr, CheckpointMeta{config, "swd", 0, 0, 11, "sim:3"});

  EvalOptions o;
  o.model = model;
  o.data = parse_data_spec("sim:1");
  o.patches_per_scan = 2;
  o.dump_dir = dir.file("eval");
  o.dump_patch = 1;  // of the 2 patches of sim:1's one validation street
  o.threads = 1;
  (void)evaluate_model(o);
  const Cloud input = lidar::read_cloud(dir.file("eval/input.xyz"));  // the pair's input points, as in the scan
  const Cloud eval_output = lidar::read_cloud(dir.file("eval/output.xyz"));
  ASSERT_EQ(input.rows(), config.patch_points);

  UpsampleStats stats;
  const Cloud run_output = upsample_scan(model, input, {}, &stats, 1);
  EXPECT_EQ(stats.patches, 1);
  EXPECT_TRUE(bit_identical(run_output, eval_output));
  // the network does move the points (else any normaliser would cancel out)
  Cloud duplicated(2 * input.rows(), 3);
  for (Eigen::Index r = 0; r < input.rows(); ++r) duplicated.row(2 * r) = duplicated.row(2 * r + 1) = input.row(r);
  EXPECT_GT((run_output - duplicated).rowwise().norm().maxCoeff(), 1e-3f);
}

}  // namespace
}  // namespace pcdist::upsampler

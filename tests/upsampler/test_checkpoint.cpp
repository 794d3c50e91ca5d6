// Checkpoints round-trip bit-exactly; mismatching or broken files give clear errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <torch/torch.h>

#include "pcdist/upsampler/checkpoint.hpp"
#include "pcdist/upsampler/network.hpp"
#include "support/run_cli.hpp"

namespace pcdist::upsampler {
namespace {

using pcdist::testing::ScratchDir;

TEST(Checkpoint, RoundTripIsBitExact) {
  ScratchDir dir("pcdist_ckpt");
  torch::manual_seed(1);
  const auto config = config_by_name("smoke");
  UpsamplerNet a(config);
  torch::optim::Adam adam(a->parameters(), torch::optim::AdamOptions(1e-3));
  const auto x = torch::rand({2, 64, 3});
  adam.zero_grad();
  a->forward(x).pow(2).sum().backward();
  adam.step();  // non-trivial optimiser state
  CheckpointMeta meta{config, "cd", 3, 17, 42, "sim:3"};
  const auto path = dir.file("m.pt");
  save_checkpoint(path, *a, &adam, meta);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));

  torch::manual_seed(2);
  UpsamplerNet b(config);
  torch::optim::Adam adam_b(b->parameters(), torch::optim::AdamOptions(1e-3));
  const auto got = load_checkpoint(path, *b, &adam_b);
  EXPECT_EQ(got.epoch, 3);
  EXPECT_EQ(got.step, 17);
  EXPECT_EQ(got.seed, 42u);
  EXPECT_EQ(got.loss, "cd");
  EXPECT_EQ(got.data, "sim:3");
  const auto pa = a->named_parameters(), pb = b->named_parameters();
  ASSERT_EQ(pa.size(), pb.size());
  for (const auto& item : pa) EXPECT_TRUE(torch::equal(item.value(), pb[item.key()])) << item.key();
  a->eval();
  b->eval();
  torch::NoGradGuard no_grad;
  EXPECT_TRUE(torch::equal(a->forward(x), b->forward(x)));
  // a second save of the loaded model is byte-identical in its parameters
  save_checkpoint(dir.file("m2.pt"), *b, &adam_b, got);
  const auto c = load_model(dir.file("m2.pt"));
  for (const auto& item : pa) EXPECT_TRUE(torch::equal(item.value(), c->named_parameters()[item.key()]));
}

TEST(Checkpoint, OtherConfigurationIsAnError) {
  ScratchDir dir("pcdist_ckpt2");
  UpsamplerNet a(config_by_name("smoke"));
  save_checkpoint(dir.file("m.pt"), *a, nullptr, {config_by_name("smoke"), "swd", 1, 1, 0, "sim"});
  UpsamplerNet q(config_by_name("quick"));
  try {
    load_checkpoint(dir.file("m.pt"), *q, nullptr);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("configuration 'smoke'"), std::string::npos) << e.what();
  }
  const std::string expect = "paper";
  EXPECT_THROW(load_model(dir.file("m.pt"), nullptr, &expect), std::runtime_error);
}

TEST(Checkpoint, MissingAndBrokenFiles) {
  ScratchDir dir("pcdist_ckpt3");
  try {
    read_checkpoint_meta(dir.file("absent.pt"));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
  std::ofstream(dir.file("junk.pt")) << "not a model";
  try {
    read_checkpoint_meta(dir.file("junk.pt"));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not a pcdist upsampler checkpoint"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pcdist::upsampler

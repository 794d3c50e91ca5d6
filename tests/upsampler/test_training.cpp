// Smoke training on simulated patches: the loss decreases, the log has one line per epoch, resume works.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "pcdist/upsampler/checkpoint.hpp"
#include "pcdist/upsampler/training.hpp"
#include "support/run_cli.hpp"

namespace pcdist::upsampler {
namespace {

using pcdist::testing::ScratchDir;

std::vector<nlohmann::json> read_log(const std::string& path) {
  std::ifstream in(path);
  std::vector<nlohmann::json> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

TrainOptions smoke(const ScratchDir& dir, const std::string& loss) {
  TrainOptions o;
  o.config = config_by_name("smoke");
  o.loss = loss;
  o.data = parse_data_spec("sim:3");
  o.out = dir.file("m.pt");
  o.seed = 3;
  return o;
}

TEST(Training, SmokeLossDecreases) {
  ScratchDir dir("pcdist_train");
  auto o = smoke(dir, "cd");
  o.epochs = 6;
  const auto s = train_upsampler(o);
  EXPECT_EQ(s.epochs, 6);
  EXPECT_LT(s.last_loss, s.first_loss);
  const auto log = read_log(o.out + ".jsonl");
  ASSERT_EQ(log.size(), 6u);
  EXPECT_TRUE(log.back().contains("val"));
  EXPECT_GT(log.back()["val"]["emd"].get<double>(), 0.0);
  EXPECT_EQ(read_checkpoint_meta(o.out).epoch, 6);
}

TEST(Training, ResumeContinues) {
  ScratchDir dir("pcdist_resume");
  auto o = smoke(dir, "swd");
  o.epochs = 1;
  const auto first = train_upsampler(o);
  o.epochs = 2;
  o.resume = true;
  const auto s = train_upsampler(o);
  EXPECT_EQ(s.epochs, 2);
  const auto log = read_log(o.out + ".jsonl");
  EXPECT_EQ(log.size(), 2u);
  // Training time accumulates across resumes: the second epoch's time is added to the first run's.
  EXPECT_GE(s.seconds, log[0]["seconds"].get<double>());
  EXPECT_GE(log[1]["seconds"].get<double>(), log[0]["seconds"].get<double>());
  EXPECT_LE(log[0]["seconds"].get<double>(), first.seconds);
  // Resuming a finished run trains nothing and reports the time it took, not 0.
  const auto again = train_upsampler(o);
  EXPECT_EQ(again.epochs, 2);
  EXPECT_EQ(read_log(o.out + ".jsonl").size(), 2u);
  EXPECT_GE(again.seconds, log[1]["seconds"].get<double>());
  const auto meta = read_checkpoint_meta(o.out);
  EXPECT_EQ(meta.epoch, 2);
  EXPECT_EQ(meta.step, s.steps);
  o.loss = "cd";  // another loss cannot resume this checkpoint
  EXPECT_THROW(train_upsampler(o), std::runtime_error);
}

TEST(Training, BadOptions) {
  TrainOptions o;
  EXPECT_THROW(train_upsampler(o), std::invalid_argument);  // no --out
  EXPECT_THROW(parse_data_spec("kitti:"), std::invalid_argument);
  EXPECT_THROW(parse_data_spec("sim:x"), std::invalid_argument);
  EXPECT_THROW(config_by_name("huge"), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::upsampler

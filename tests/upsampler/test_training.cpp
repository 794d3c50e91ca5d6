// Smoke training on simulated patches: the loss decreases, the log has one line per epoch, resume works and
// checks provenance, two trainings with one seed are bit-identical, the learning-rate schedule, and the process's
// allocator setting (freed activations are reused, not mapped afresh).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include <dlfcn.h>
#include <sys/resource.h>

#include <nlohmann/json.hpp>

#include "pcdist/evaluate/splits.hpp"
#include "pcdist/upsampler/checkpoint.hpp"
#include "pcdist/upsampler/runtime.hpp"
#include "pcdist/upsampler/training.hpp"
#include "support/run_cli.hpp"

namespace pcdist::upsampler {
namespace {

using pcdist::testing::ScratchDir;

long minor_faults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

/// Page faults of allocating and touching `bytes`, the block freed afterwards.
long faults_of_touching(std::size_t bytes) {
  const long before = minor_faults();
  auto* p = static_cast<char*>(std::malloc(bytes));
  std::memset(p, 1, bytes);
  volatile char sink = p[bytes - 1];
  (void)sink;
  std::free(p);
  return minor_faults() - before;
}

std::vector<nlohmann::json> read_all(const std::string& path) {
  std::ifstream in(path);
  std::vector<nlohmann::json> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

/// The per-epoch lines (epoch >= 1) of a training log.
std::vector<nlohmann::json> read_log(const std::string& path) {
  std::vector<nlohmann::json> lines;
  for (auto& j : read_all(path))
    if (j.contains("epoch") && j["epoch"].get<int>() >= 1) lines.push_back(std::move(j));
  return lines;
}

/// True when the two checkpoints hold bit-identical parameters (the archives themselves differ: they embed
/// their own file names).
bool same_parameters(const std::string& a, const std::string& b) {
  auto na = load_model(a), nb = load_model(b);
  const auto pa = na->named_parameters(), pb = nb->named_parameters();
  if (pa.size() != pb.size()) return false;
  for (const auto& item : pa)
    if (!torch::equal(item.value(), pb[item.key()])) return false;
  return true;
}

TrainOptions smoke(const ScratchDir& dir, const std::string& loss) {
  TrainOptions o;
  o.config = config_by_name("smoke");
  o.loss = loss;
  o.data = parse_data_spec("sim:1");
  o.out = dir.file("m.pt");
  o.seed = 3;
  return o;
}

// After keep_freed_memory, a freed block is reused: touching it again costs almost no page faults, where a
// fresh mapping costs one per 4 KB page (4096 for 16 MB).
TEST(Runtime, FreedBlocksStayInTheHeap) {
#if defined(__GLIBC__)
  ASSERT_TRUE(keep_freed_memory());
  // 16 MB: an activation of a 1024-point patch; 64 MB: above glibc's largest mmap threshold (32 MB), a
  // block that would otherwise always get a fresh mapping
  for (const std::size_t bytes : {std::size_t{16} << 20, std::size_t{64} << 20}) {
    (void)faults_of_touching(bytes);  // the heap grows once
    EXPECT_LT(faults_of_touching(bytes), 256) << bytes << " bytes";
  }
#else
  GTEST_SKIP() << "keep_freed_memory applies to glibc only";
#endif
}

// set_threads reaches OpenBLAS's own pool: a pool of 2 (set directly) is brought down to the 1 asked for.
TEST(Runtime, SetThreadsReachesOpenBlas) {
  using GetThreads = int (*)();
  const auto get = reinterpret_cast<GetThreads>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
  if (get == nullptr || !set_blas_threads(2)) GTEST_SKIP() << "the BLAS LibTorch loaded is not OpenBLAS";
  if (get() != 2) GTEST_SKIP() << "OpenBLAS was built for one thread";
  set_threads(1);
  EXPECT_EQ(get(), 1);
  set_threads(2);
  EXPECT_EQ(get(), 2);
  set_threads(1);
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
  o.force = true;  // two epochs instead of one: a different configuration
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
  o.force = false;
  o.loss = "cd";  // another loss cannot resume this checkpoint
  EXPECT_THROW(train_upsampler(o), std::runtime_error);
}

// The log's first lines: the run's provenance, then the untrained network's validation.
TEST(Training, LogStartsWithProvenanceAndUntrainedValidation) {
  ScratchDir dir("pcdist_train_log");
  auto o = smoke(dir, "cd");
  o.epochs = 2;
  (void)train_upsampler(o);
  const auto all = read_all(o.out + ".jsonl");
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[0]["event"], "start");
  EXPECT_EQ(all[0]["revision"], code_revision());
  EXPECT_EQ(all[0]["loss"], "cd");
  EXPECT_EQ(all[0]["seed"], 3);
  EXPECT_EQ(all[0]["data"], "sim:1");
  EXPECT_EQ(all[1]["epoch"], 0);
  for (const char* key : {"loss", "cd", "hd", "emd", "swd", "f_0.1", "dropped_recall_0.1"}) EXPECT_TRUE(all[1]["val"].contains(key)) << key;
  EXPECT_EQ(all[2]["epoch"], 1);
  EXPECT_GT(all[2]["steps_per_second"].get<double>(), 0.0);
  const auto meta = read_checkpoint_meta(o.out);
  EXPECT_EQ(meta.revision, code_revision());
  // the splits the scans were chosen by: data/splits.json's content hash and the two names
  const auto hash = evaluate::read_splits(evaluate::default_splits_path()).content_hash;
  EXPECT_EQ(meta.splits_hash, hash);
  EXPECT_EQ(meta.train_split, "train");
  EXPECT_EQ(meta.val_split, "validation");
  EXPECT_EQ(all[0]["splits"], (nlohmann::json{{"file_hash", hash}, {"train", "train"}, {"validation", "validation"}}));
}

// Resuming is refused when the checkpoint's provenance differs (the message names every difference), and
// accepted with force; the reported final loss is the checkpoint's after a resume that has nothing left.
TEST(Training, ResumeChecksProvenance) {
  ScratchDir dir("pcdist_provenance");
  auto o = smoke(dir, "swd");
  o.epochs = 1;
  const auto first = train_upsampler(o);
  o.resume = true;
  auto other = o;
  other.seed = 4;
  other.loss_options["p"] = std::int64_t{2};
  try {
    (void)train_upsampler(other);
    ADD_FAILURE() << "resume with another seed and loss option was accepted";
  } catch (const ResumeRefused& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("seed: 3 vs 4"), std::string::npos) << what;
    EXPECT_NE(what.find("loss_options"), std::string::npos) << what;
    EXPECT_NE(what.find("TrainOptions::force"), std::string::npos) << what;
    EXPECT_EQ(e.checkpoint, other.out);
    EXPECT_EQ(e.differences.size(), 2u) << what;
  }
  // the splits file (by its content) and the split names are provenance too
  auto moved = o;
  std::ofstream(dir.file("splits.json")) << R"({"simulated": {"hdl64": {"train": {"first_seed": 1, "count": 1}, )"
                                            R"("validation": {"first_seed": 26, "count": 1}}}})";
  moved.data.splits = dir.file("splits.json");
  try {
    (void)train_upsampler(moved);
    ADD_FAILURE() << "resume with another splits file was accepted";
  } catch (const ResumeRefused& e) {
    ASSERT_EQ(e.differences.size(), 1u) << e.what();
    EXPECT_EQ(e.differences[0].rfind("splits: ", 0), 0u) << e.differences[0];
    EXPECT_NE(e.differences[0].find("fnv1a64:"), std::string::npos) << e.differences[0];
  }
  auto longer = o;
  longer.epochs = 2;  // the schedule is part of the configuration
  EXPECT_THROW(train_upsampler(longer), std::runtime_error);
  longer.force = true;
  const auto forced = train_upsampler(longer);
  EXPECT_EQ(forced.epochs, 2);
  const auto all = read_all(o.out + ".jsonl");
  bool saw_forced = false;
  for (const auto& j : all)
    if (j.value("event", "") == "resume") saw_forced = !j["forced"].empty() && j["forced"][0].get<std::string>().starts_with("config.epochs");
  EXPECT_TRUE(saw_forced);
  // nothing left to train: the last loss is the one logged for epoch 2, not 0
  const auto again = train_upsampler(longer);
  EXPECT_TRUE(std::isnan(again.first_loss));
  EXPECT_DOUBLE_EQ(again.last_loss, read_log(o.out + ".jsonl").back()["loss"].get<double>());
  EXPECT_DOUBLE_EQ(again.last_loss, forced.last_loss);
  EXPECT_NE(first.last_loss, 0.0);
}

// Same seed, build and threads: bit-identical parameters and logs (but for the wall times), with every
// randomised part switched on (redrawn patches, augmentation, new SWD directions, cosine schedule, interp base).
TEST(Training, SameSeedIsBitIdentical) {
  ScratchDir dir("pcdist_determinism");
  auto o = smoke(dir, "swd");
  o.config.redraw_patches = o.config.augment = true;
  o.config.lr_schedule = "cosine";
  o.config.base = "interp";
  o.epochs = 2;
  o.threads = 1;
  (void)train_upsampler(o);
  const auto log_a = read_log(o.out + ".jsonl");
  auto b = o;
  b.out = dir.file("again.pt");
  (void)train_upsampler(b);
  EXPECT_TRUE(same_parameters(b.out, o.out));
  const auto log_b = read_log(b.out + ".jsonl");
  ASSERT_EQ(log_a.size(), log_b.size());
  for (std::size_t i = 0; i < log_a.size(); ++i) {
    EXPECT_EQ(log_a[i]["loss"], log_b[i]["loss"]);
    EXPECT_EQ(log_a[i]["val"], log_b[i]["val"]);
  }
  auto c = o;  // another seed really trains another model
  c.out = dir.file("other.pt");
  c.seed = 4;
  (void)train_upsampler(c);
  EXPECT_FALSE(same_parameters(c.out, o.out));
}

TEST(Training, LossOptionsReachTheLossAndAreValidated) {
  ScratchDir dir("pcdist_loss_options");
  auto o = smoke(dir, "emd");
  o.epochs = 1;
  o.loss_options["relative_gap"] = 0.05;
  (void)train_upsampler(o);
  EXPECT_EQ(std::get<double>(read_checkpoint_meta(o.out).loss_options.at("relative_gap")), 0.05);
  EXPECT_EQ(read_all(o.out + ".jsonl")[0]["loss_options"]["relative_gap"], 0.05);
  o.loss_options["relative_gap"] = -1.0;
  o.out = dir.file("bad.pt");
  EXPECT_THROW(train_upsampler(o), std::invalid_argument);
}

// cosine: lr at the first step, lr * fraction at the last, the mean of both half-way (hand-computed).
TEST(Training, CosineSchedule) {
  UpsamplerConfig c;
  c.learning_rate = 1e-3;
  c.lr_final_fraction = 0.1;
  c.lr_schedule = "cosine";
  EXPECT_DOUBLE_EQ(learning_rate_at(c, 0, 101), 1e-3);
  EXPECT_DOUBLE_EQ(learning_rate_at(c, 100, 101), 1e-4);
  EXPECT_NEAR(learning_rate_at(c, 50, 101), 5.5e-4, 1e-15);
  EXPECT_LT(learning_rate_at(c, 60, 101), learning_rate_at(c, 40, 101));
  c.lr_schedule = "constant";
  EXPECT_DOUBLE_EQ(learning_rate_at(c, 100, 101), 1e-3);
  auto j = to_json(c);
  j["lr_schedule"] = "step";
  EXPECT_THROW(config_from_json(j), std::invalid_argument);
}

TEST(Training, BadOptions) {
  TrainOptions o;
  EXPECT_THROW(train_upsampler(o), std::invalid_argument);  // no --out
  EXPECT_THROW(parse_data_spec("kitti:"), std::invalid_argument);
  EXPECT_THROW(parse_data_spec("sim:x"), std::invalid_argument);
  EXPECT_THROW(parse_data_spec("kitti:+sim:4"), std::invalid_argument);
  EXPECT_THROW(parse_data_spec("kitti:d+sim:0"), std::invalid_argument);
  EXPECT_THROW(config_by_name("huge"), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::upsampler

// The ring refiner: features by hand, training that moves interp's new points onto the dropped rings of
// held-out simulated scans (checked against the full scan by brute force), seeded bit-identity, checkpoint
// detection and the error paths.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

#include "pcdist/lidar/decimation.hpp"
#include "pcdist/lidar/ring_upsampling.hpp"
#include "pcdist/upsampler/checkpoint.hpp"
#include "pcdist/upsampler/evaluation.hpp"
#include "pcdist/upsampler/inference.hpp"
#include "pcdist/upsampler/open_upsampler.hpp"
#include "pcdist/upsampler/ring_refiner.hpp"
#include "pcdist/upsampler/runtime.hpp"
#include "pcdist/upsampler/training.hpp"
#include "support/run_cli.hpp"

namespace pcdist::upsampler {
namespace {

using pcdist::testing::ScratchDir;

/// The hand case: upper kept point u = (10, 0, -1) and a second kept point; interp made one new point
/// n = (0, 11, -1.2) from u (source 0), at `fraction` t of the way to the ring below (empty: no fraction, 2x).
std::pair<Cloud, lidar::RingUpsampling> one_new_point(std::vector<double> fraction) {
  Cloud low(2, 3);
  low << 10, 0, -1, 30, 0, 5;
  lidar::RingUpsampling up;
  up.points.resize(3, 3);
  up.points << 10, 0, -1, 30, 0, 5, 0, 11, -1.2f;
  up.source = {0, 1, 0};
  up.fraction = std::move(fraction);
  up.new_points = 1;
  return {low, up};
}

TEST(RingRefiner, FeaturesByHand) {
  // 2x: r_l = 2 * 11 - 10 = 12
  const auto [low, up] = one_new_point({});
  const auto f = refiner_features(low, up);
  ASSERT_EQ(f.rows(), 1);
  const double en = std::atan2(-1.2, 11.0), eu = std::atan2(-1.0, 10.0);
  const double expected[kRingRefinerFeatures] = {std::log(11.0), std::log(10.0), (10.0 - 12.0) / 11.0, 10 * en,
                                                 100 * (eu - en), -1.0 - -1.2, -1.2};
  for (int c = 0; c < kRingRefinerFeatures; ++c) EXPECT_NEAR(f(0, c), expected[c], 2e-6) << "feature " << c;
  EXPECT_NEAR(refiner_features(low, one_new_point({0.5}).second)(0, 2), expected[2], 2e-6) << "t = 1/2 is the 2x task";
}

TEST(RingRefiner, FeaturesByHandAtFactor4) {
  // n on the first of three new rings (t = 1/4): r_n = (3/4) r_u + (1/4) r_l, so r_l = (11 - 0.75 * 10) / 0.25 = 14
  const auto [low, up] = one_new_point({0.25});
  const auto f = refiner_features(low, up);
  EXPECT_NEAR(f(0, 2), (10.0 - 14.0) / 11.0, 2e-6);
  EXPECT_NEAR(f(0, 0), std::log(11.0), 2e-6) << "the other features do not depend on t";
}

/// Mean distance from every 25th new point of `out` (rows n_low.. of an upsampling) to the nearest point of the
/// dropped rings (id mod factor != 0) of the full scan, by brute force.
double mean_distance_to_dropped(const ScanData& scan, const Cloud& out, Eigen::Index n_low, int factor = 2) {
  std::vector<Eigen::Index> dropped;
  for (Eigen::Index i = 0; i < scan.points.rows(); ++i)
    if (scan.ring[static_cast<std::size_t>(i)] % factor != 0) dropped.push_back(i);
  double sum = 0;
  int count = 0;
  for (Eigen::Index k = n_low; k < out.rows(); k += 25, ++count) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto d : dropped) best = std::min(best, double((scan.points.row(d) - out.row(k)).squaredNorm()));
    sum += std::min(std::sqrt(best), 1.0);  // as in training: a point without a true point within 1 m counts 1 m
  }
  return sum / count;
}

/// F-score at 0.1 m of the new points (rows n_low.. of `out`) against the dropped (odd) rings of the full scan,
/// by brute force on every 25th point of each side: precision over new points, recall over dropped points.
double sampled_f_score(const ScanData& scan, const Cloud& out, Eigen::Index n_low) {
  std::vector<Eigen::Index> dropped;
  for (Eigen::Index i = 0; i < scan.points.rows(); ++i)
    if (scan.ring[static_cast<std::size_t>(i)] % 2 == 1) dropped.push_back(i);
  const auto within = [](const Eigen::RowVector3f& p, auto&& points) {
    for (const Eigen::RowVector3f& q : points)
      if ((p - q).squaredNorm() <= 0.01f) return true;
    return false;
  };
  std::vector<Eigen::RowVector3f> made, truth;
  for (Eigen::Index k = n_low; k < out.rows(); ++k) made.push_back(out.row(k));
  for (const auto d : dropped) truth.push_back(scan.points.row(d));
  double hits = 0, count = 0;
  for (std::size_t k = 0; k < made.size(); k += 25, ++count) hits += within(made[k], truth);
  const double precision = hits / count;
  hits = count = 0;
  for (std::size_t k = 0; k < truth.size(); k += 25, ++count) hits += within(truth[k], made);
  const double recall = hits / count;
  return 2 * precision * recall / (precision + recall);
}

/// The low-resolution scan of `scan`: its rings with id mod factor = 0 (2x: the even rings) and their ids.
std::pair<Cloud, std::vector<int>> even_rings(const ScanData& scan, int factor = 2) {
  const auto kept = lidar::decimate_indices(scan.ring, lidar::KeepRings::even, factor);
  Cloud low(static_cast<Eigen::Index>(kept.size()), 3);
  std::vector<int> ring;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    low.row(static_cast<Eigen::Index>(i)) = scan.points.row(kept[i]);
    ring.push_back(scan.ring[static_cast<std::size_t>(kept[i])]);
  }
  return {low, ring};
}

/// Options that train on simulated street 1 (street 25 held out) and write `out`; the rest at their defaults.
RingRefinerOptions sim1_options(const std::string& out) {
  RingRefinerOptions o;
  o.data = parse_data_spec("sim:1");
  o.out = out;
  return o;
}

struct Trained {
  ScratchDir dir{"pcdist_ring_refiner"};
  RingRefinerOptions options;
  RingRefinerSummary summary;
  Trained() {
    options.data = parse_data_spec("sim:1");  // street 1 to train, 25 held out (data/splits.json)
    options.out = dir.file("ring.pt");
    options.seed = 5;
    options.epochs = 4;
    options.hidden = 32;
    summary = train_ring_refiner(options);
  }
};

const Trained& trained() {
  static const Trained t;
  return t;
}

TEST(RingRefiner, TrainingMovesNewPointsOntoTheDroppedRings) {
  const auto& t = trained();
  EXPECT_EQ(t.summary.epochs, 4);
  EXPECT_GT(t.summary.train_samples, 1000);
  EXPECT_GT(t.summary.val_within, t.summary.val_within_interp);
  // independently of the training's own validation: a held-out scan, refined vs interp, against the full scan
  const auto split = load_scans(parse_data_spec("sim:1"));
  const auto& scan = split.val.front();
  const auto [low, ring] = even_rings(scan);
  const auto interp = lidar::upsample_rings(low, ring);
  UpsampleStats stats;
  const Cloud refined = refine_scan(t.options.out, low, ring, &stats);
  ASSERT_EQ(refined.rows(), interp.points.rows());
  EXPECT_EQ(stats.output_points, refined.rows());
  EXPECT_TRUE(refined.topRows(low.rows()).isApprox(low, 0.0)) << "the kept points are the input";
  EXPECT_TRUE(refined.allFinite());
  const double before = mean_distance_to_dropped(scan, interp.points, low.rows());
  const double after = mean_distance_to_dropped(scan, refined, low.rows());
  EXPECT_LT(after, before) << "interp " << before << " m, refined " << after << " m";
  // and upsample_scan, the whole-scan entry point of a model file, dispatches to it
  const Cloud via_scan = upsample_scan(t.options.out, low, ring, nullptr, 1);
  EXPECT_TRUE(via_scan.isApprox(refined, 0.0));
}

TEST(RingRefiner, TrainsAndAppliesTheFourTimesTask) {
  // factor 4: three new rings between kept rings 0, 4, 8, ...; the checkpoint records the factor and applies it
  ScratchDir dir("pcdist_ring_refiner_4x");
  RingRefinerOptions o = sim1_options(dir.file("ring4.pt"));
  o.seed = 5;
  o.epochs = 3;
  o.hidden = 32;
  o.factor = 4;
  const auto s = train_ring_refiner(o);
  EXPECT_GT(s.val_within, s.val_within_interp);
  auto file = open_checkpoint(o.out);
  EXPECT_EQ(file.header.at("factor"), 4);
  const auto split = load_scans(parse_data_spec("sim:1"));
  const auto& scan = split.val.front();
  const auto [low, ring] = even_rings(scan, 4);
  lidar::RingUpsampleOptions four;
  four.factor = 4;
  const auto interp = lidar::upsample_rings(low, ring, four);
  ASSERT_GT(interp.new_points, 2 * low.rows()) << "about three new points per kept point";
  const Cloud refined = refine_scan(o.out, low, ring);
  ASSERT_EQ(refined.rows(), interp.points.rows()) << "the refiner runs interp at its checkpoint's factor";
  EXPECT_TRUE(refined.topRows(low.rows()).isApprox(low, 0.0));
  const double before = mean_distance_to_dropped(scan, interp.points, low.rows(), 4);
  const double after = mean_distance_to_dropped(scan, refined, low.rows(), 4);
  EXPECT_LT(after, before) << "interp " << before << " m, refined " << after << " m";
  o.factor = 3;
  try {
    (void)train_ring_refiner(o);
    FAIL() << "factor 3 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("factor"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)refiner_samples(scan, 1.0, 3), std::invalid_argument);
}

TEST(RingRefiner, OpenUpsamplerGivesTheRefiner) {
  const auto& t = trained();
  const auto split = load_scans(parse_data_spec("sim:1"));
  const auto [low, ring] = even_rings(split.val.front());
  const auto refiner = open_upsampler(t.options.out);
  UpsampleStats stats;
  EXPECT_TRUE(refiner->upsample(low, ring, &stats).isApprox(refine_scan(t.options.out, low, ring), 0.0));
  EXPECT_EQ(stats.patches, 1);
  EXPECT_EQ(stats.input_points, low.rows());
  const UpsamplerInfo info = refiner->info();
  EXPECT_EQ(info.name, t.options.out);
  EXPECT_EQ(info.epochs, t.summary.best_epoch) << "the checkpoint is the best validation epoch";
  EXPECT_FALSE(info.upsamples_pairs);
  // evaluate_model scores n-point patches, which the refiner does not upsample
  EvalOptions o;
  o.model = t.options.out;
  o.data = parse_data_spec("sim:1");
  try {
    (void)evaluate_model(o);
    ADD_FAILURE() << "evaluate_model accepted a ring refiner";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("upsamples whole scans only"), std::string::npos) << e.what();
  }
}

TEST(RingRefiner, SameSeedIsBitIdentical) {
  const auto& t = trained();
  ScratchDir dir("pcdist_ring_refiner_again");
  auto o = t.options;
  o.out = dir.file("again.pt");
  const auto s = train_ring_refiner(o);
  EXPECT_EQ(s.last_loss, t.summary.last_loss);
  EXPECT_EQ(s.val_within, t.summary.val_within);
  const auto split = load_scans(parse_data_spec("sim:1"));
  const auto& scan = split.val.back();
  const auto [low, ring] = even_rings(scan);
  EXPECT_TRUE(refine_scan(o.out, low, ring).isApprox(refine_scan(t.options.out, low, ring), 0.0));
}

TEST(RingRefiner, LogHasProvenanceAndEveryEpoch) {
  const auto& t = trained();
  std::ifstream in(t.options.out + ".jsonl");
  std::vector<nlohmann::json> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(lines.size(), 7u);  // start, epoch 0 (interp), 4 epochs, stop
  EXPECT_EQ(lines[0]["event"], "start");
  EXPECT_EQ(lines[0]["model"], "ring_refiner");
  EXPECT_EQ(lines[0]["revision"], code_revision());
  EXPECT_EQ(lines[0]["seed"], 5);
  EXPECT_EQ(lines[0]["feature_mean"].size(), static_cast<std::size_t>(kRingRefinerFeatures));
  EXPECT_EQ(lines[1]["epoch"], 0);
  EXPECT_DOUBLE_EQ(lines[1]["val_within_0.1"].get<double>(), t.summary.val_within_interp);
  EXPECT_DOUBLE_EQ(lines[1]["val_f"].get<double>(), t.summary.val_f_interp);
  double best = t.summary.val_f_interp;
  for (int e = 1; e <= 4; ++e) {
    const auto& l = lines[static_cast<std::size_t>(e) + 1];
    EXPECT_EQ(l["epoch"], e);
    for (const char* key : {"step", "loss", "lr", "val_loss", "val_within_0.1", "val_precision", "val_recall", "val_f", "best",
                            "seconds", "steps_per_second"})
      EXPECT_TRUE(l.contains(key)) << key;
    const double f = l["val_f"].get<double>(), p = l["val_precision"].get<double>(), r = l["val_recall"].get<double>();
    EXPECT_NEAR(f, 2 * p * r / (p + r), 1e-12) << "F is the harmonic mean of precision and recall";
    EXPECT_EQ(l["best"].get<bool>(), f > best) << "epoch " << e;
    best = std::max(best, f);
  }
  EXPECT_DOUBLE_EQ(lines[5]["loss"].get<double>(), t.summary.last_loss);
  EXPECT_EQ(lines.back()["event"], "stop");
  EXPECT_EQ(lines.back()["best_epoch"], t.summary.best_epoch);
  EXPECT_DOUBLE_EQ(lines.back()["val_f"].get<double>(), best);
}

TEST(RingRefiner, SetLossTrainingMovesNewPointsOntoTheDroppedRings) {
  // sliced Wasserstein between each patch's refined new points and its dropped-ring points, no per-point targets
  ScratchDir dir("pcdist_ring_refiner_swd");
  RingRefinerOptions o = sim1_options(dir.file("swd.pt"));
  o.epochs = 4;
  o.loss = "swd";
  const auto s = train_ring_refiner(o);
  EXPECT_GT(s.best_epoch, 0) << "no epoch beat interp on validation";
  EXPECT_GT(s.val_f, s.val_f_interp);
  const auto split = load_scans(parse_data_spec("sim:1"));
  const auto& scan = split.val.front();
  const auto [low, ring] = even_rings(scan);
  const auto interp = lidar::upsample_rings(low, ring);
  const Cloud refined = refine_scan(o.out, low, ring);
  const double before = sampled_f_score(scan, interp.points, low.rows());
  const double after = sampled_f_score(scan, refined, low.rows());
  EXPECT_GT(after, before) << "F@0.1 of the new points: interp " << before << ", swd-trained " << after;
  std::ifstream in(o.out + ".jsonl");
  std::string first;
  std::getline(in, first);
  const auto start = nlohmann::json::parse(first);
  EXPECT_EQ(start["loss"], "swd");
  EXPECT_GT(start["train_patches"].get<int>(), 100);
  EXPECT_EQ(start["options"]["patch_rings"], 4);
}

TEST(RingRefiner, EqualSizeSetLossAndPatience) {
  // EMD needs #X == #Y: each step matches a random subset of the larger side; patience 1 stops early when an
  // epoch does not improve (a learning rate this small cannot move F@0.1 in one epoch)
  ScratchDir dir("pcdist_ring_refiner_emd");
  RingRefinerOptions o = sim1_options(dir.file("emd.pt"));
  o.epochs = 5;
  o.hidden = 16;
  o.loss = "emd";
  o.learning_rate = 1e-9;
  o.patience = 1;
  const auto s = train_ring_refiner(o);
  EXPECT_TRUE(std::isfinite(s.last_loss));
  EXPECT_GT(s.last_loss, 0.0);
  EXPECT_LT(s.epochs, 5) << "patience 1 did not stop a run that cannot improve";
  EXPECT_EQ(s.epochs, s.best_epoch + 1);
}

TEST(RingRefiner, SetLossErrors) {
  ScratchDir dir("pcdist_ring_refiner_loss_errors");
  RingRefinerOptions o = sim1_options(dir.file("x.pt"));
  o.loss = "no_such_metric";
  EXPECT_THROW(train_ring_refiner(o), std::invalid_argument);
  o.loss = "huber";
  o.loss_options["p"] = std::int64_t{2};
  try {
    (void)train_ring_refiner(o);
    FAIL() << "huber accepted a set-loss option";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("huber"), std::string::npos) << e.what();
  }
  o.loss = "swd";
  o.loss_options["p"] = std::int64_t{3};
  EXPECT_THROW(train_ring_refiner(o), std::invalid_argument) << "swd p = 3 is not an option value";
  o.loss_options.clear();
  o.patience = -1;
  EXPECT_THROW(train_ring_refiner(o), std::invalid_argument);
}

TEST(RingRefiner, CheckpointDetectionAndErrors) {
  const auto& t = trained();
  ScratchDir dir("pcdist_ring_refiner_errors");
  EXPECT_TRUE(is_ring_refiner(t.options.out));
  EXPECT_FALSE(is_ring_refiner(dir.file("absent.pt")));
  std::ofstream(dir.file("junk.pt")) << "junk";
  EXPECT_FALSE(is_ring_refiner(dir.file("junk.pt")));
  // a point-network checkpoint is not a refiner
  TrainOptions p;
  p.config = config_by_name("smoke");
  p.data = parse_data_spec("sim:1");
  p.out = dir.file("points.pt");
  p.epochs = 1;
  train_upsampler(p);
  EXPECT_FALSE(is_ring_refiner(p.out));
  Cloud low(4, 3);
  low.setRandom();
  try {
    (void)refine_scan(p.out, low, {0, 0, 1, 1});
    FAIL() << "refine_scan accepted a point-network checkpoint";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not a pcdist ring-refiner checkpoint"), std::string::npos) << e.what();
  }
  auto bad = t.options;
  bad.out = dir.file("bad.pt");
  bad.epochs = 0;
  EXPECT_THROW(train_ring_refiner(bad), std::invalid_argument);
  bad.epochs = 1;
  bad.learning_rate = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(train_ring_refiner(bad), std::invalid_argument);
  ScanData even_only{"flat", Cloud::Zero(3, 3), {0, 2, 4}, {}};
  try {
    (void)refiner_samples(even_only, 1.0);
    FAIL() << "refiner_samples accepted a scan without odd rings";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("flat"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pcdist::upsampler

// The sweep runner: levels, JSON schema, zero distance at 0 and 360 degrees for every metric,
// determinism across thread counts, option errors.

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <omp.h>

#include <cmath>
#include <sstream>

#include "pcdist/metrics/sinkhorn.hpp"
#include "pcdist/perturb/perturbation.hpp"
#include "pcdist/perturb/rotation.hpp"
#include "pcdist/sensitivity/input.hpp"
#include "pcdist/sensitivity/sweep.hpp"
#include "support/clouds.hpp"

namespace pcdist::testing {
namespace {

using sensitivity::SweepOptions;

TEST(SensitivitySweep, LevelsAreEvenlySpacedFromZero) {
  const auto l = sensitivity::sweep_levels(5, 360.0);
  EXPECT_EQ(l, (std::vector<double>{0, 90, 180, 270, 360}));
  EXPECT_THROW(sensitivity::sweep_levels(1, 1.0), std::invalid_argument);
  EXPECT_THROW(sensitivity::sweep_levels(3, 0.0), std::invalid_argument);
}

TEST(SensitivitySweep, RotationByZeroAndFullTurnGivesZeroForEveryMetric) {
  const Cloud x = scanline_cloud(200, 1);
  const auto overrides = sensitivity::sweep_metric_overrides();
  for (const auto& spec : metrics::metric_specs()) {
    const auto given = overrides.find(spec.name);
    metrics::MetricOptions options = spec.resolve(given == overrides.end() ? std::map<std::string, metrics::OptionValue>{} : given->second);
    if (options.has("seed")) options.set("seed", std::int64_t{5});
    const std::string& name = spec.name;
    for (const double deg : {0.0, 360.0}) {
      const Cloud y = perturb::rotate(x, {.degrees = deg});
      const double v = spec.evaluate(y, x, options).value;
      // the sweep's Sinkhorn is the debiased divergence, 0 at Y = X like every other metric
      EXPECT_LE(std::abs(v), 1e-5) << name << " at " << deg << " deg";
    }
  }
}

// The sweep's Sinkhorn by default: S_eps(X', X) = OT_eps(X', X) - (OT_eps(X', X') + OT_eps(X, X)) / 2.
// Oracles: S_eps(X, X) = 0 by definition (level 0 of jitter is X' = X), and at a non-zero level the
// three entropic OT values solved separately here at the blur given to the sweep (0.5 m); the biased
// variant is <P_eps, C>(X, X) > 0 at level 0.
TEST(SensitivitySweep, SinkhornIsDebiasedByDefaultAndBiasedOnRequest) {
  const Cloud x = scanline_cloud(200, 4);
  SweepOptions o;
  o.perturbation = "jitter";
  o.levels = 3;
  o.max_level = 0.05;
  o.repeats = 2;
  o.metrics = {"sinkhorn", "cd"};
  o.seed = 11;
  // blur 0.5 m over the sweep's overrides (the default 0.1 on these 200 points, ~0.5 m apart, leaves
  // S_eps(X, X) at ~1e-6 after the three solves, above the 1e-4 x S_eps(X', X) asked below)
  o.metric_options["sinkhorn"]["blur"] = 0.5;
  const auto r = sensitivity::run_sweep(x, {}, o);
  EXPECT_EQ(sensitivity::sinkhorn_variant(r), "debiased");
  const auto& s = r.curves[0];
  ASSERT_EQ(s.metric, "sinkhorn");
  ASSERT_GT(s.mean[2], 0.0);
  // S_eps(X, X) = 0 up to the solver tolerance (the self problems take their own iterations)
  for (int rep = 0; rep < 2; ++rep) EXPECT_LE(std::abs(s.values[0][rep]), 1e-4 * s.mean[2]) << "S_eps(X, X) = 0";
  EXPECT_LE(std::abs(s.normalized[0]), 1e-4);  // biased: > 0.1 (below)
  EXPECT_NEAR(*s.indices.first_response, *s.indices.first_gain, 1e-4);  // mu_0 = 0: the two indices agree
  for (int rep = 0; rep < 2; ++rep) {
    const Cloud y = perturb::apply_perturbation("jitter", x, 0.05, sensitivity::perturbation_seed(11, rep), {});
    Cloud both(x.rows() + y.rows(), 3);
    both << y, x;
    metrics::SinkhornOptions so;
    so.blur = 0.5;
    const double ot_yx = metrics::sinkhorn(y, x, so).regularized_value;
    const double ot_yy = metrics::sinkhorn(y, y, so).regularized_value;
    const double ot_xx = metrics::sinkhorn(x, x, so).regularized_value;
    const double expected = ot_yx - (ot_yy + ot_xx) / 2;
    EXPECT_GT(expected, 0.0);
    EXPECT_NEAR(s.values[2][rep], expected, 1e-3 * expected) << "repeat " << rep;
  }
  const auto j = sensitivity::sweep_json(r, x.rows(), {"test:scanline", "pcdist sensitivity ...", {}});
  EXPECT_EQ(j["params"]["sinkhorn"], "debiased");
  EXPECT_EQ(j["params"]["metric_settings"]["sinkhorn"]["debiased"], true);

  sensitivity::set_sinkhorn_variant(o, "biased");
  const auto b = sensitivity::run_sweep(x, {}, o);
  EXPECT_EQ(sensitivity::sinkhorn_variant(b), "biased");
  metrics::SinkhornOptions so;
  so.blur = 0.5;
  const double bias = metrics::sinkhorn(x, x, so).value;  // <P_eps, C>(X, X): the bias
  EXPECT_GT(bias, 0.0);
  EXPECT_NEAR(b.curves[0].mean[0], bias, 1e-9 * bias);
  EXPECT_GT(b.curves[0].normalized[0], 0.1);  // the biased curve starts far from 0
  EXPECT_EQ(b.curves[1].values, r.curves[1].values);  // the other metrics are unchanged
  EXPECT_EQ(sensitivity::sweep_json(b, x.rows(), {"t", "c", {}})["params"]["sinkhorn"], "biased");

  o.metrics = {"cd"};  // no Sinkhorn curve: nothing to name
  EXPECT_EQ(sensitivity::sinkhorn_variant(sensitivity::run_sweep(x, {}, o)), "");
  EXPECT_FALSE(sensitivity::sweep_json(sensitivity::run_sweep(x, {}, o), x.rows(), {"t", "c", {}})["params"].contains("sinkhorn"));
  try {
    sensitivity::set_sinkhorn_variant(o, "unbiased");
    ADD_FAILURE() << "no error for an unknown variant";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "pcdist::sensitivity::set_sinkhorn_variant: variant must be one of debiased, biased, got 'unbiased'");
  }
}

TEST(SensitivitySweep, CurvesJsonSchemaAndDeterminism) {
  const Cloud x = scanline_cloud(256, 2);
  SweepOptions o;
  o.perturbation = "jitter";
  o.levels = 4;
  o.max_level = 0.06;
  o.repeats = 2;
  o.metrics = {"cd", "swd", "sgw", "emd"};
  o.seed = 3;
  int calls = 0;
  omp_set_num_threads(2);  // 8 jobs on two threads; compared with one thread below
  const auto r = sensitivity::run_sweep(x, {}, o, [&](const sensitivity::SweepProgress& p) {
    ++calls;
    EXPECT_EQ(p.total, 8);
  });
  EXPECT_EQ(calls, 8);
  ASSERT_EQ(r.curves.size(), 4u);
  for (const auto& c : r.curves) {
    EXPECT_EQ(c.mean.size(), 4u);
    EXPECT_LE(c.mean[0], 1e-6) << c.metric;          // jitter 0: identical clouds
    EXPECT_DOUBLE_EQ(*std::max_element(c.normalized.begin(), c.normalized.end()), 1.0);
    EXPECT_GT(c.mean[3], c.mean[1]) << c.metric;     // more jitter, larger distance
    EXPECT_GT(*c.indices.monotonicity, 0.9) << c.metric;
  }
  // same result with one thread
  omp_set_num_threads(1);
  const auto serial = sensitivity::run_sweep(x, {}, o);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(r.threads, 2);  // the parallel path was taken
  EXPECT_EQ(serial.threads, 1);
  for (std::size_t m = 0; m < r.curves.size(); ++m) EXPECT_EQ(serial.curves[m].values, r.curves[m].values);

  const auto j = sensitivity::sweep_json(r, x.rows(), {"test:scanline", "pcdist sensitivity ...", {}});
  EXPECT_EQ(j["perturbation"], "jitter");
  EXPECT_EQ(j["input"], "test:scanline");
  EXPECT_EQ(j["points"], 256);
  EXPECT_EQ(j["levels"].size(), 4u);
  EXPECT_EQ(j["command"], "pcdist sensitivity ...");
  for (const char* m : {"cd", "swd", "sgw", "emd"}) {
    for (const char* key : {"mean", "std", "normalized"}) EXPECT_EQ(j["metrics"][m][key].size(), 4u) << m << key;
    for (const char* key : {"first_response", "first_gain", "half_max_level", "monotonicity", "snr_first", "snr"})
      EXPECT_TRUE(j["indices"][m].contains(key)) << m << key;
  }
  EXPECT_EQ(j["params"]["repeats"], 2);
  EXPECT_EQ(j["params"]["seed"], 3);
  EXPECT_EQ(j["params"]["max"], 0.06);
  EXPECT_TRUE(j["params"]["metric_settings"].contains("swd"));

  std::ostringstream csv;
  sensitivity::write_sweep_csv(j, csv);
  std::istringstream lines(csv.str());
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "# pcdist sensitivity ...");
  std::getline(lines, line);
  EXPECT_EQ(line.rfind("level,cd_mean,cd_std,cd_normalized,swd_mean", 0), 0u) << line;
  int rows = 0;
  while (std::getline(lines, line)) ++rows;
  EXPECT_EQ(rows, 4);
}

TEST(SensitivitySweep, BadOptionsNameTheOption) {
  const Cloud x = scanline_cloud(64, 3);
  const auto expect_message = [&](SweepOptions o, const std::string& needle) {
    try {
      sensitivity::run_sweep(x, {}, o);
      ADD_FAILURE() << "no error for " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << "names a CLI flag: " << e.what();
    }
  };
  SweepOptions o;
  o.metrics = {"cd"};
  o.levels = -3;
  expect_message(o, "pcdist::sensitivity::validate_sweep_options: levels must be >= 2, got -3");
  o.levels = 3;
  o.repeats = 0;
  expect_message(o, "validate_sweep_options: repeats must be >= 1, got 0");
  o.repeats = 1;
  o.perturbation = "melt";
  expect_message(o, "unknown perturbation 'melt'");
  o.perturbation = "dropout";
  o.max_level = 1.0;
  expect_message(o, "validate_sweep_options: max_level 1 out of range for dropout");
  o.perturbation = "jitter";
  o.max_level = -1.0;
  expect_message(o, "validate_sweep_options: max_level must be a finite number > 0");
  o.max_level.reset();
  o.metrics = {"cd", "bogus"};
  expect_message(o, "validate_sweep_options: metrics: unknown metric 'bogus'");
  o.metrics = {"cd"};
  o.perturbation = "ring_dropout";
  expect_message(o, "pcdist::sensitivity::run_sweep: perturbation ring_dropout needs one ring id per point");
}

TEST(SensitivityInput, PatchIsTheNearestPointsToASeededCentre) {
  const sensitivity::SweepInput scan = sensitivity::simulated_input(1);
  ASSERT_GT(scan.points.rows(), 20000);
  ASSERT_EQ(scan.rings.size(), static_cast<std::size_t>(scan.points.rows()));
  const auto a = sensitivity::cut_patch(scan, 2048, 7), b = sensitivity::cut_patch(scan, 2048, 7);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.points.rows(), 2048);
  EXPECT_EQ(a.rings.size(), 2048u);
  // every point outside the patch is at least as far from the centre as the farthest patch point
  const Eigen::RowVector3f centre = scan.points.row(a.centre_row);
  std::vector<char> in(static_cast<std::size_t>(scan.points.rows()), 0);
  for (const auto r : a.source_rows) in[r] = 1;
  for (Eigen::Index i = 0; i < scan.points.rows(); ++i)
    if (!in[i]) {
      ASSERT_GE((scan.points.row(i) - centre).cast<double>().norm(), a.radius - 1e-9);
    }
  try {
    sensitivity::cut_patch(scan, scan.points.rows() + 1, 0);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {  // names the function and parameter, not a CLI flag
    EXPECT_EQ(std::string(e.what()).find(fmt::format("pcdist::sensitivity::cut_patch: points {}:", scan.points.rows() + 1)), 0u)
        << e.what();
  }
  EXPECT_THROW(sensitivity::cut_patch(scan, 0, 0), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::testing

namespace pcdist::testing {
namespace {

// Shards of a sweep merged are the unsharded sweep: every value, statistic and index (the oracle: the
// unsharded run), whatever the shard order; timings aside. A missing or repeated shard is refused.
TEST(SensitivitySweep, ShardsMergeIntoTheUnshardedSweep) {
  const Cloud x = scanline_cloud(128, 6);
  SweepOptions o;
  o.perturbation = "jitter";
  o.levels = 4;
  o.max_level = 0.05;
  o.repeats = 2;
  o.metrics = {"cd", "swd", "hd"};
  const sensitivity::SweepContext context{"test:scanline", "pcdist sensitivity ...", {}};
  auto strip_seconds = [](nlohmann::json j) {
    j["params"].erase("seconds");
    for (auto& [name, curve] : j["metrics"].items()) curve.erase("seconds");
    return j;
  };
  const auto whole = strip_seconds(sensitivity::sweep_json(sensitivity::run_sweep(x, {}, o), x.rows(), context));
  std::vector<nlohmann::json> shards;
  for (int s : {2, 0, 1}) {
    o.shard_index = s;
    o.shard_count = 3;
    const auto r = sensitivity::run_sweep(x, {}, o);
    // this shard's jobs (k R + r = 2k + r) have values, the others are NaN, no statistics yet
    for (int k = 0; k < 4; ++k)
      for (int rep = 0; rep < 2; ++rep) EXPECT_EQ(std::isnan(r.curves[0].values[k][rep]), (2 * k + rep) % 3 != s) << k << rep;
    EXPECT_TRUE(r.curves[0].mean.empty());
    shards.push_back(sensitivity::sweep_json(r, x.rows(), context));
  }
  EXPECT_EQ(strip_seconds(sensitivity::merge_sweep_shards(shards)), whole);

  EXPECT_THROW(sensitivity::merge_sweep_shards({shards[0], shards[1]}), std::invalid_argument);             // a job in none
  EXPECT_THROW(sensitivity::merge_sweep_shards({shards[0], shards[1], shards[2], shards[2]}), std::invalid_argument);  // in two
  auto other = shards[2];
  other["params"]["repeats"] = 3;
  EXPECT_THROW(sensitivity::merge_sweep_shards({shards[0], shards[1], other}), std::invalid_argument);
  o.shard_index = 3;
  EXPECT_THROW(sensitivity::run_sweep(x, {}, o), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::testing

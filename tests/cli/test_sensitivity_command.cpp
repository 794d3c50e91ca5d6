// `pcdist sensitivity`: output files and schema, file input, and every bad-option path (exit 2, one line).

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "support/clouds.hpp"
#include "support/run_cli.hpp"

namespace pcdist::testing {
namespace {

class SensitivityCommand : public ::testing::Test {
 protected:
  ScratchDir dir{"pcdist_sensitivity"};
  std::string json = dir.file("out.json"), csv = dir.file("out.csv"), xyz = dir.file("scan.xyz");
  void SetUp() override {
    const Cloud c = scanline_cloud(600, 1);
    std::ofstream out(xyz);
    out.precision(9);
    out << "# x y z ring\n";
    for (Eigen::Index i = 0; i < c.rows(); ++i) out << c(i, 0) << ' ' << c(i, 1) << ' ' << c(i, 2) << ' ' << i % 16 << '\n';
  }
  void expect_bad(const std::string& args, const std::string& needle) {
    const CliRun run = run_cli("sensitivity " + args);
    EXPECT_EQ(run.exit_code, 2) << args << "\nstderr: " << run.err;
    EXPECT_NE(run.err.find(needle), std::string::npos) << args << "\nstderr: " << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << "one line expected: " << run.err;
  }
};

TEST_F(SensitivityCommand, SimulatedJitterWritesJsonAndCsv) {
  const CliRun run = run_cli("sensitivity --perturbation jitter --simulate --points 300 --levels 3 --max 0.05 "
                             "--repeats 2 --metrics cd,swd --seed 4 --out '" + json + "' --csv '" + csv + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << "one summary line when not a terminal: " << run.err;
  const auto j = nlohmann::json::parse(slurp(json));
  EXPECT_EQ(j["perturbation"], "jitter");
  EXPECT_EQ(j["input"], "simulate:street/hdl64");
  EXPECT_EQ(j["points"], 300);
  EXPECT_EQ(j["levels"], (std::vector<double>{0.0, 0.025, 0.05}));
  EXPECT_EQ(j["metrics"].size(), 2u);
  EXPECT_EQ(j["metrics"]["swd"]["normalized"][2], 1.0);
  EXPECT_TRUE(j["indices"]["cd"]["half_max_level"].is_number());
  EXPECT_EQ(j["params"]["repeats"], 2);
  EXPECT_NE(j["command"].get<std::string>().find("--perturbation jitter --simulate --points 300"), std::string::npos);
  const std::string text = slurp(csv);
  EXPECT_NE(text.find("level,cd_mean,cd_std,cd_normalized,swd_mean,swd_std,swd_normalized\n"), std::string::npos);
}

TEST_F(SensitivityCommand, FileInputWithRingColumnRunsRingDropout) {
  const CliRun run = run_cli("sensitivity --perturbation ring_dropout --input '" + xyz +
                             "' --points 500 --levels 3 --repeats 1 --metrics cd,emd --out '" + json + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(slurp(json));
  EXPECT_EQ(j["input"], xyz);
  EXPECT_EQ(j["params"]["patch"]["rings"], "file column 'ring'");
  EXPECT_EQ(j["levels"].back(), 0.75);  // the default --max
}

// The sweep's Sinkhorn: the debiased divergence by default (0 at level 0: S_eps(X, X) = 0 by definition),
// the biased <P_eps, C> with --sinkhorn biased or the metric's own --debiased false (> 0 at level 0); the
// JSON and the command line name it.
TEST_F(SensitivityCommand, SinkhornVariantIsNamedInTheJson) {
  const std::string base = "sensitivity --perturbation jitter --simulate --points 300 --levels 3 --max 0.05 "
                           "--repeats 2 --metrics sinkhorn,cd --seed 2 --out '" + json + "'";
  const std::vector<std::pair<std::string, std::string>> cases{{"", "debiased"},
                                                               {" --sinkhorn debiased", "debiased"},
                                                               {" --sinkhorn biased", "biased"},
                                                               {" --debiased false", "biased"},
                                                               {" --debiased true --sinkhorn debiased", "debiased"}};
  for (const auto& [flags, expected] : cases) {
    const CliRun run = run_cli(base + flags);
    ASSERT_EQ(run.exit_code, 0) << flags << ": " << run.err;
    const auto j = nlohmann::json::parse(slurp(json));
    EXPECT_EQ(j["params"]["sinkhorn"], expected);
    EXPECT_EQ(j["params"]["metric_settings"]["sinkhorn"]["debiased"], expected == "debiased");
    EXPECT_NE(j["command"].get<std::string>().find("--sinkhorn " + expected), std::string::npos) << j["command"];
    const auto mean = j["metrics"]["sinkhorn"]["mean"].get<std::vector<double>>();
    ASSERT_GT(mean[2], 0.0);
    if (expected == "debiased") {
      EXPECT_LE(std::abs(mean[0]), 1e-4 * mean[2]);  // S_eps(X, X) = 0 up to the solver tolerance
    } else {
      EXPECT_GT(mean[0], 0.1 * mean[2]);
    }
  }
}

TEST_F(SensitivityCommand, BadOptionsExitTwoWithOneLine) {
  const std::string out = " --out '" + json + "'";
  // the library names its parameter (levels, max_level, points); the command maps them to its flags
  expect_bad("--perturbation jitter --simulate --levels -2" + out,
             "--levels must be >= 2, got -2 (pcdist::sensitivity::validate_sweep_options)");
  expect_bad("--perturbation jitter --simulate --repeats 0" + out, "--repeats must be >= 1, got 0");
  expect_bad("--perturbation wobble --simulate" + out, "unknown perturbation 'wobble'");
  expect_bad("--perturbation jitter --input '" + xyz + "' --points 601" + out, "--points 601: the input");
  expect_bad("--perturbation jitter --simulate --metrics cd,xx" + out, "unknown metric 'xx'");
  expect_bad("--perturbation jitter --simulate --max -1" + out, "--max must be a finite number > 0");
  expect_bad("--perturbation dropout --simulate --max 1" + out, "--max 1 out of range for dropout");
  expect_bad("--perturbation jitter" + out, "needs an input: --input FILE or --simulate");
  expect_bad("--perturbation jitter --simulate --input '" + xyz + "'" + out, "--simulate replaces --input");
  expect_bad("--perturbation jitter --input '" + dir.file("missing.xyz") + "'" + out, "missing.xyz");
  expect_bad("--perturbation jitter --simulate --out '" + dir.file("no/such/dir.json") + "'", "cannot open for writing");
  expect_bad("--simulate" + out, "--perturbation");  // required option
  // the metric flags (from the metric specs) name the flag and the metric
  expect_bad("--perturbation jitter --simulate --projections 0" + out, "--projections must be >= 1 and <= 2147483647, got 0 (swd)");
  expect_bad("--perturbation jitter --simulate --blur 0" + out, "--blur must be > 0, got 0 (sinkhorn)");
  expect_bad("--perturbation jitter --simulate --relative-epsilon 0.01" + out, "--relative-epsilon");  // removed: unknown
  expect_bad("--perturbation jitter --simulate --blur 0.2 --epsilon 0.05" + out,
             "--epsilon cannot be given together with 'blur'");
  expect_bad("--perturbation jitter --simulate --emd-gap x" + out, "--emd-gap: 'x' is not a number");
  expect_bad("--perturbation jitter --simulate --sinkhorn unbiased" + out,
             "--sinkhorn must be one of debiased, biased, got 'unbiased' (pcdist::sensitivity::set_sinkhorn_variant)");
  expect_bad("--perturbation jitter --simulate --sinkhorn biased --debiased true" + out,
             "--sinkhorn biased contradicts --debiased true");
}

}  // namespace
}  // namespace pcdist::testing

// `pcdist distance`: output schema, agreement with the library, and every bad-input path (exit 2).

#include <gtest/gtest.h>

#include "pcdist/metrics/metric_spec.hpp"

#include <fmt/format.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "pcdist/metrics/chamfer.hpp"
#include "pcdist/metrics/sinkhorn.hpp"
#include "pcdist/metrics/sliced_wasserstein.hpp"
#include "support/clouds.hpp"
#include "support/run_cli.hpp"

namespace pcdist::testing {
namespace {

void write_xyz(const std::string& path, const Cloud& c) {
  std::ofstream out(path);
  out.precision(9);
  for (Eigen::Index i = 0; i < c.rows(); ++i) out << c(i, 0) << ' ' << c(i, 1) << ' ' << c(i, 2) << " 0.5\n";
}

void write_bin(const std::string& path, const Cloud& c) {
  std::ofstream out(path, std::ios::binary);
  for (Eigen::Index i = 0; i < c.rows(); ++i) {
    const float rec[4] = {c(i, 0), c(i, 1), c(i, 2), 0.25f};
    out.write(reinterpret_cast<const char*>(rec), sizeof rec);
  }
}

class DistanceCommand : public ::testing::Test {
 protected:
  ScratchDir dir{"pcdist_distance"};
  Cloud a = uniform_cloud(200, 1), b = uniform_cloud(200, 2), c = uniform_cloud(150, 3);
  std::string a_xyz = dir.file("a.xyz"), b_bin = dir.file("b.bin"), c_txt = dir.file("c.txt");
  void SetUp() override {
    write_xyz(a_xyz, a);
    write_bin(b_bin, b);
    write_xyz(c_txt, c);
  }
  /// Runs and expects exit 2 with one stderr line containing `needle`.
  void expect_bad(const std::string& args, const std::string& needle) {
    const CliRun run = run_cli("distance " + args);
    EXPECT_EQ(run.exit_code, 2) << args << "\nstderr: " << run.err;
    EXPECT_NE(run.err.find(needle), std::string::npos) << args << "\nstderr: " << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << "one line expected: " << run.err;
  }
};

TEST_F(DistanceCommand, JsonHasEveryDefaultMetricAndMatchesTheLibrary) {
  const CliRun run = run_cli("distance '" + a_xyz + "' '" + b_bin + "' --format json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["a"]["path"], a_xyz);
  EXPECT_EQ(j["a"]["points"], 200);
  EXPECT_EQ(j["b"]["points"], 200);
  for (const char* name : {"cd", "hd", "emd", "sinkhorn", "swd", "sgw"}) {
    ASSERT_TRUE(j["metrics"].contains(name)) << name;
    const auto& m = j["metrics"][name];
    EXPECT_TRUE(m["value"].is_number()) << name;
    EXPECT_GE(m["seconds"].get<double>(), 0.0) << name;
    EXPECT_EQ(m["status"], "converged") << name;
    EXPECT_TRUE(m["params"].is_object()) << name;
  }
  EXPECT_FALSE(j["metrics"].contains("emd_exact"));  // only by name
  EXPECT_NEAR(j["metrics"]["cd"]["value"].get<double>(), metrics::chamfer(a, b).value, 1e-12);
  EXPECT_NEAR(j["metrics"]["swd"]["value"].get<double>(), metrics::sliced_wasserstein(a, b).value, 1e-12);
  EXPECT_EQ(j["metrics"]["sinkhorn"]["params"]["blur"].get<double>(), 0.1);  // the default blur
  EXPECT_EQ(j["metrics"]["sinkhorn"]["params"]["epsilon"].get<double>(), 2.0 * 0.1 * 0.1);
  EXPECT_EQ(j["metrics"]["sinkhorn"]["value"].get<double>(), metrics::sinkhorn(a, b).value);
}

// --blur b is --epsilon 2 b^2 (the library's result, bit for bit); --relative-epsilon is gone (unknown
// flag, exit 2); --blur with --epsilon, and blur <= 0 or non-finite, are refused.
TEST_F(DistanceCommand, SinkhornBlurIsTwiceSquaredEpsilon) {
  auto sinkhorn_json = [&](const std::string& flags) {
    const CliRun run = run_cli("distance '" + a_xyz + "' '" + b_bin + "' --metric sinkhorn --format json " + flags);
    EXPECT_EQ(run.exit_code, 0) << flags << "\n" << run.err;
    return nlohmann::json::parse(run.out)["metrics"]["sinkhorn"];
  };
  const auto by_blur = sinkhorn_json("--blur 0.25 --debiased");
  const auto by_eps = sinkhorn_json("--epsilon 0.125 --debiased");  // 2 x 0.25^2, exact in binary
  EXPECT_EQ(by_blur["params"]["epsilon"].get<double>(), 0.125);
  EXPECT_EQ(by_blur["params"]["epsilon_source"], "2 blur^2");
  EXPECT_EQ(by_eps["params"]["epsilon_source"], "epsilon");
  EXPECT_EQ(by_blur["value"].get<double>(), by_eps["value"].get<double>());
  metrics::SinkhornOptions o;
  o.blur = 0.25;
  o.debiased = true;
  EXPECT_EQ(by_blur["value"].get<double>(), metrics::sinkhorn(a, b, o).divergence);
  const std::string ab = "'" + a_xyz + "' '" + b_bin + "' --metric sinkhorn";
  expect_bad(ab + " --relative-epsilon 1e-3", "--relative-epsilon");
  expect_bad(ab + " --blur 0", "--blur must be > 0, got 0 (sinkhorn)");
  expect_bad(ab + " --blur -0.1", "--blur must be > 0, got -0.1 (sinkhorn)");
  expect_bad(ab + " --blur nan", "--blur");
  expect_bad(ab + " --blur inf", "--blur");
  expect_bad(ab + " --blur 0.1 --epsilon 0.05", "--epsilon cannot be given together with 'blur'");
  expect_bad(ab + " --epsilon 0.05 --blur 0.3", "(sinkhorn)");
  // --epsilon 0 is "use blur": with --blur it is no conflict
  EXPECT_EQ(sinkhorn_json("--epsilon 0 --blur 0.25 --debiased")["value"].get<double>(), by_blur["value"].get<double>());
}

TEST_F(DistanceCommand, OptionsReachTheMetrics) {
  const CliRun run =
      run_cli("distance '" + a_xyz + "' '" + b_bin + "' --metric swd,sinkhorn --p 2 --projections 7 --seed 9 "
              "--epsilon 0.05 --format json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["metrics"].size(), 2u);
  EXPECT_NEAR(j["metrics"]["swd"]["value"].get<double>(),
              metrics::sliced_wasserstein(a, b, {.projections = 7, .p = 2, .seed = 9}).value, 1e-12);
  EXPECT_EQ(j["metrics"]["sinkhorn"]["params"]["epsilon"].get<double>(), 0.05);
}

TEST_F(DistanceCommand, BooleanFlagsAreSwitches) {
  // `--debiased` alone is `--debiased true`, before or after the files; a boolean word after it is its value
  auto value = [&](const std::string& args) {
    const CliRun run = run_cli("distance " + args + " --metric sinkhorn --epsilon 0.05 --format json");
    EXPECT_EQ(run.exit_code, 0) << args << "\n" << run.err;
    const auto j = nlohmann::json::parse(run.out);
    EXPECT_EQ(j["metrics"]["sinkhorn"]["params"]["debiased"].get<bool>(), args.find("false") == std::string::npos &&
                                                                             args.find("debiased") != std::string::npos)
        << args;
    return j["metrics"]["sinkhorn"]["value"].get<double>();
  };
  const std::string ab = "'" + a_xyz + "' '" + b_bin + "'";
  const double given = value(ab + " --debiased true");
  EXPECT_EQ(value(ab + " --debiased"), given);
  EXPECT_EQ(value("--debiased " + ab), given);
  EXPECT_EQ(value(ab + " --debiased --p 2"), given);
  EXPECT_EQ(value(ab + " --debiased false"), value(ab));
  EXPECT_NE(given, value(ab));
}

TEST_F(DistanceCommand, EveryListedMetricAndOptionIsReachable) {
  // every spec of metric_specs() by --metric, with the value its spec gives; every option by its flag
  for (const auto& spec : metrics::metric_specs()) {
    const CliRun run = run_cli("distance '" + a_xyz + "' '" + b_bin + "' --metric " + spec.name + " --format json");
    ASSERT_EQ(run.exit_code, 0) << spec.name << ": " << run.err;
    const auto j = nlohmann::json::parse(run.out);
    EXPECT_EQ(j["metrics"][spec.name]["value"].get<double>(), spec.evaluate(a, b).value) << spec.name;
    for (const auto& o : spec.options) {
      // a non-default value of the option's type, which the metric records in its params
      // (a choice: its last listed word that is not the default)
      std::string text = o.type == metrics::OptionType::boolean ? (std::get<bool>(o.default_value) ? "false" : "true")
                         : o.name == "p"                        ? "2"
                         : o.type == metrics::OptionType::integer ? "17"
                         : o.type == metrics::OptionType::choice
                             ? (o.choices.back() == metrics::to_string(o.default_value) ? o.choices.front() : o.choices.back())
                             : "0.25";
      const CliRun r = run_cli("distance '" + a_xyz + "' '" + b_bin + "' --metric " + spec.name + " --" + o.cli_flag + " " +
                               text + " --format json");
      ASSERT_EQ(r.exit_code, 0) << spec.name << " --" << o.cli_flag << ": " << r.err;
      const auto params = nlohmann::json::parse(r.out)["metrics"][spec.name]["params"];
      ASSERT_TRUE(params.contains(o.name)) << spec.name << "." << o.name;
      EXPECT_EQ(metrics::to_string(metrics::parse_option_value(o, text)),
                params[o.name].is_boolean()          ? (params[o.name].get<bool>() ? "true" : "false")
                : params[o.name].is_string()         ? params[o.name].get<std::string>()
                : params[o.name].is_number_integer() ? std::to_string(params[o.name].get<std::int64_t>())
                                                     : fmt::format("{}", params[o.name].get<double>()))
          << spec.name << "." << o.name;
    }
  }
}

TEST_F(DistanceCommand, TableNamesEveryMetric) {
  const CliRun run = run_cli("distance '" + a_xyz + "' '" + b_bin + "' --metric cd,hd");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("cd "), std::string::npos);
  EXPECT_NE(run.out.find("hd "), std::string::npos);
  EXPECT_NE(run.out.find("converged"), std::string::npos);
}

TEST_F(DistanceCommand, UnequalSizesSkipUnderAllAndFailWhenAskedFor) {
  CliRun run = run_cli("distance '" + a_xyz + "' '" + c_txt + "' --format json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  for (const char* name : {"emd", "sgw"}) {
    EXPECT_EQ(j["metrics"][name]["status"], "skipped");
    EXPECT_NE(j["metrics"][name]["reason"].get<std::string>().find("--equalize"), std::string::npos);
  }
  EXPECT_TRUE(j["metrics"]["cd"]["value"].is_number());
  expect_bad("'" + a_xyz + "' '" + c_txt + "' --metric emd", "emd needs clouds of equal size");
  run = run_cli("distance '" + a_xyz + "' '" + c_txt + "' --metric emd,sgw --equalize 100 --format json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(nlohmann::json::parse(run.out)["a"]["points"], 100);
}

TEST_F(DistanceCommand, ExampleRunsWithoutFiles) {
  const CliRun run = run_cli("distance --example --metric cd,swd --format json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["a"]["points"], 2048);
  EXPECT_GT(j["metrics"]["cd"]["value"].get<double>(), 0.0);
}

TEST_F(DistanceCommand, BadInputExitsTwoWithOneClearLine) {
  const std::string ab = "'" + a_xyz + "' '" + b_bin + "'";
  // fmt, not "'" + temporary: GCC 12 -Wrestrict false positive on operator+(const char*, string&&) (GCC bug 105329)
  const auto with_b = [&](const char* name) { return fmt::format("'{}' '{}'", dir.file(name), b_bin); };
  expect_bad(with_b("missing.xyz"), "missing.xyz");
  std::ofstream(dir.file("bad.xyz")) << "0 0 0\n1 2 oops\n";
  expect_bad(with_b("bad.xyz"), "line 2");
  std::ofstream(dir.file("nan.xyz")) << "0 0 0\nnan 1 1\n";
  expect_bad(with_b("nan.xyz"), "nan.xyz");
  std::ofstream(dir.file("short.bin"), std::ios::binary) << std::string(20, '\0');  // 20 is not a multiple of 16
  expect_bad(with_b("short.bin"), "short.bin");
  std::ofstream(dir.file("empty.xyz")) << "# nothing\n";
  expect_bad(with_b("empty.xyz"), "empty.xyz");
  // the flags come from the metric specs; their checks name the flag and the metric
  expect_bad(ab + " --epsilon -1", "--epsilon must be >= 0, got -1 (sinkhorn)");
  expect_bad(ab + " --metric sinkhorn --sinkhorn-solver fast",
             "--sinkhorn-solver must be one of automatic, dense, multiscale, got 'fast' (sinkhorn)");
  expect_bad(ab + " --epsilon abc", "--epsilon: 'abc' is not a number");
  expect_bad(ab + " --projections 0", "--projections must be >= 1 and <= 2147483647, got 0 (swd)");
  expect_bad(ab + " --p 3", "--p must be one of 1, 2, got 3 (swd)");
  expect_bad(ab + " --emd-gap 0", "--emd-gap must be > 0, got 0 (emd)");
  expect_bad(ab + " --metric emd --emd-bidders 0", "--emd-bidders must be >= 1, got 0 (emd)");
  // a boolean flag takes only a boolean word; anything else after it is a stray argument
  expect_bad(ab + " --debiased maybe", "maybe");
  expect_bad(ab + " --metric cd,foo", "unknown metric 'foo'");
  expect_bad(ab + " --format yaml", "--format must be table or json");
  expect_bad(ab + " --equalize 500", "--equalize 500");
  expect_bad("'" + a_xyz + "'", "needs two point files");
}

}  // namespace
}  // namespace pcdist::testing

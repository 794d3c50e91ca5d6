// `pcdist evaluate`: one pair and a data set, on a simulated scan and its decimation; JSON contract; errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "pcdist/lidar/point_file.hpp"
#include "support/run_cli.hpp"

namespace pcdist::testing {
namespace {

class EvaluateCommand : public ::testing::Test {
 protected:
  static inline std::unique_ptr<ScratchDir> dir;
  static std::string scan(int seed) { return dir->file("gt/scan" + std::to_string(seed) + ".ply"); }
  static std::string low(int seed) { return dir->file("low/scan" + std::to_string(seed) + ".ply"); }
  static void SetUpTestSuite() {
    dir = std::make_unique<ScratchDir>("pcdist_evaluate");
    for (const char* sub : {"gt", "low", "pred"}) std::filesystem::create_directories(dir->path / sub);
    for (int seed : {1, 2}) {
      ASSERT_EQ(run_cli("simulate --seed " + std::to_string(seed) + " --out '" + scan(seed) + "'").exit_code, 0);
      ASSERT_EQ(run_cli("decimate '" + scan(seed) + "' '" + low(seed) + "'").exit_code, 0);
      std::filesystem::copy_file(low(seed), dir->file("pred/scan" + std::to_string(seed) + ".ply"));
    }
  }
  static void TearDownTestSuite() { dir.reset(); }
  static nlohmann::json json_of(const std::string& args) {
    const CliRun run = run_cli("evaluate " + args + " --format json --emd-points 512");
    EXPECT_EQ(run.exit_code, 0) << args << "\n" << run.err;
    return nlohmann::json::parse(run.out);
  }
  static void expect_bad(const std::string& args, const std::string& needle) {
    const CliRun run = run_cli("evaluate " + args);
    EXPECT_EQ(run.exit_code, 2) << args << "\nstderr: " << run.err;
    EXPECT_NE(run.err.find(needle), std::string::npos) << args << "\nstderr: " << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  }
};

TEST_F(EvaluateCommand, GroundTruthAgainstItselfIsPerfect) {
  const auto j = json_of("'" + scan(1) + "' '" + scan(1) + "'");
  EXPECT_EQ(j["cd"].get<double>(), 0.0);
  EXPECT_EQ(j["hd"].get<double>(), 0.0);
  EXPECT_EQ(j["fscore"]["0.1"]["f"].get<double>(), 1.0);
  EXPECT_EQ(j["dropped_rings"]["recall"]["0.05"].get<double>(), 1.0);
  EXPECT_EQ(j["range_mae"].get<double>(), 0.0);
  EXPECT_EQ(j["voxel"]["iou"].get<double>(), 1.0);
  EXPECT_NEAR(j["ring_balance"]["dropped"].get<double>(), 1.0, 1e-12);
  EXPECT_TRUE(j.contains("conventions"));
}

TEST_F(EvaluateCommand, DecimatedInputRecallsKeptRingsOnly) {
  // the low-resolution input as a "prediction": its rings are recalled exactly, the dropped ones are not
  const auto with_low = json_of("'" + low(1) + "' '" + scan(1) + "' --low '" + low(1) + "'");
  const auto parity = json_of("'" + low(1) + "' '" + scan(1) + "'");
  EXPECT_EQ(with_low["kept_rings"]["recall"]["0.05"].get<double>(), 1.0);
  EXPECT_LT(with_low["dropped_rings"]["recall"]["0.05"].get<double>(), 0.9);
  EXPECT_EQ(with_low["fscore"]["0.1"]["precision"].get<double>(), 1.0);
  EXPECT_EQ(with_low["ring_split"], "low");
  EXPECT_EQ(parity["ring_split"], "parity");
  EXPECT_EQ(with_low["dropped_rings"]["recall"].dump(), parity["dropped_rings"]["recall"].dump());
  EXPECT_NEAR(with_low["ring_balance"]["dropped"].get<double>(), 0.0, 0.05);
}

TEST_F(EvaluateCommand, ReadsWhatDecimateWritesInEveryFormat) {
  for (const std::string ext : {"bin", "pcd", "xyz"}) {
    const std::string low_file = dir->file("low1." + ext);
    ASSERT_EQ(run_cli("decimate '" + scan(1) + "' '" + low_file + "'").exit_code, 0) << ext;
    const auto j = json_of("'" + low_file + "' '" + scan(1) + "' --low '" + low_file + "'");
    EXPECT_EQ(j["kept_rings"]["recall"]["0.05"].get<double>(), 1.0) << ext;
    EXPECT_EQ(j["fscore"]["0.05"]["precision"].get<double>(), 1.0) << ext;
    EXPECT_NEAR(j["ring_balance"]["dropped"].get<double>(), 0.0, 0.05) << ext;
  }
}

TEST_F(EvaluateCommand, DataSetGivesRowsMeanAndInterval) {
  const auto j = json_of("--pred-dir '" + dir->file("pred") + "' --gt-dir '" + dir->file("gt") + "' --low-dir '" + dir->file("low") + "'");
  ASSERT_EQ(j["count"].get<int>(), 2);
  ASSERT_EQ(j["scans"].size(), 2u);
  const double a = j["scans"][0]["fscore"]["0.1"]["f"].get<double>(), b = j["scans"][1]["fscore"]["0.1"]["f"].get<double>();
  EXPECT_NEAR(j["mean"]["fscore"]["0.1"]["f"].get<double>(), (a + b) / 2, 1e-12);
  const auto ci = j["ci95"]["fscore"]["0.1"]["f"];
  EXPECT_GE(ci[1].get<double>(), ci[0].get<double>());
  EXPECT_LE(ci[0].get<double>(), std::min(a, b) + 1e-12);
  EXPECT_GE(ci[1].get<double>(), std::max(a, b) - 1e-12);
  const CliRun table = run_cli("evaluate --pred-dir '" + dir->file("pred") + "' --gt-dir '" + dir->file("gt") + "' --emd-points 256");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("| mean of 2 |"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("95 % interval"), std::string::npos);
  EXPECT_NE(table.err.find("[2/2]"), std::string::npos) << table.err;
}

TEST_F(EvaluateCommand, PatchProtocolScoresInteriorPoints) {
  const auto whole = json_of("'" + low(2) + "' '" + scan(2) + "'");
  const auto j = json_of("'" + low(2) + "' '" + scan(2) + "' --patches 3 --patch-points 4096");
  ASSERT_EQ(j["patches"].size(), 3u);
  for (const auto& p : j["patches"]) EXPECT_LT(p["points"]["truth"].get<int>(), 4096);
  EXPECT_EQ(j["kept_rings"]["recall"]["0.1"].get<double>(), 1.0);
  EXPECT_NE(j["conventions"]["masked"].get<std::string>().find("patch protocol"), std::string::npos);
  EXPECT_LT(j["points"]["truth"].get<double>(), whole["points"]["truth"].get<double>());
}

TEST_F(EvaluateCommand, BadInputExitsTwoWithOneLine) {
  expect_bad("'" + scan(1) + "'", "PRED GT");
  expect_bad("'" + dir->file("missing.ply") + "' '" + scan(1) + "'", "missing.ply");
  expect_bad("'" + scan(1) + "' '" + scan(1) + "' --tau 0.1,x", "--tau");
  expect_bad("'" + scan(1) + "' '" + scan(1) + "' --format csv", "--format");
  expect_bad("'" + scan(1) + "' '" + scan(1) + "' --low '" + scan(2) + "'", "low-resolution");
  expect_bad("--pred-dir '" + dir->file("pred") + "'", "--gt-dir");
  expect_bad("--pred-dir '" + dir->file("nowhere") + "' --gt-dir '" + dir->file("gt") + "'", "nowhere");
  std::filesystem::create_directories(dir->path / "empty");
  expect_bad("--pred-dir '" + dir->file("pred") + "' --gt-dir '" + dir->file("gt") + "' --low-dir '" + dir->file("empty") + "'",
             "no low-resolution scan named scan1");
  expect_bad("--pred-dir '" + dir->file("pred") + "' --gt-dir '" + dir->file("empty") + "'", "no ground truth named scan1");
  expect_bad("'" + scan(1) + "' '" + scan(1) + "' --patches -1", "--patches");
  for (const char* option : {"--voxel 0", "--emd-points -1", "--projections 0", "--bootstrap 0", "--patch-points 0",
                             "--margin -1", "--keep both", "--rings sideways"}) {
    const std::string flag = std::string(option).substr(0, std::string(option).find(' '));
    expect_bad("'" + scan(1) + "' '" + scan(1) + "' " + option, flag == "--rings" ? "sideways" : flag);
  }
}

}  // namespace
}  // namespace pcdist::testing

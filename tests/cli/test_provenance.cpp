// Every JSON that `pcdist` writes carries `provenance` (pcdist/provenance.hpp): the revision with -dirty,
// compiler, build type, march, flags, threads, seed and the command line. Oracle: the build facts that
// `pcdist version --json` reports, the command line the test itself ran, and the seed it passed.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/run_cli.hpp"

namespace pcdist::testing {
namespace {

nlohmann::json version() {
  const CliRun run = run_cli("version --json");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return nlohmann::json::parse(run.out);
}

/// The provenance object matches this build and names the command line `args` and the seed.
void expect_provenance(const nlohmann::json& j, const std::vector<std::string>& args, const nlohmann::json& seed) {
  ASSERT_TRUE(j.contains("provenance")) << j.dump().substr(0, 300);
  const auto& p = j["provenance"];
  const auto build = version();
  for (const char* key : {"revision", "compiler", "build_type", "march", "cxx_flags"}) {
    EXPECT_EQ(p[key], build[key]) << key;
  }
  // git describe --always --dirty --abbrev=12: a tag-based or bare 12-hex-digit name, maybe -dirty
  EXPECT_TRUE(std::regex_match(p["revision"].get<std::string>(), std::regex(R"((.+-g)?[0-9a-f]{12}(-dirty)?|unknown)")))
      << p["revision"];
  EXPECT_GE(p["threads"].get<int>(), 1);
  EXPECT_EQ(p["seed"], seed);
  std::vector<std::string> command = p["command"].get<std::vector<std::string>>();
  ASSERT_FALSE(command.empty());
  command.erase(command.begin());  // the binary's path
  EXPECT_EQ(command, args);
}

TEST(Provenance, VersionNamesTheBuild) {
  const auto v = version();
  EXPECT_EQ(v["build_type"], "Release");
  EXPECT_NE(v["compiler"].get<std::string>().find(' '), std::string::npos) << v["compiler"];  // "GNU 12.2.0"
  const CliRun line = run_cli("version");
  EXPECT_EQ(line.exit_code, 0);
  EXPECT_NE(line.out.find(v["revision"].get<std::string>()), std::string::npos) << line.out;
}

TEST(Provenance, DashDashVersionPrintsTheVersionFileAndTheRevision) {
  std::string release = slurp(std::string(PCDIST_SOURCE_DIR) + "/VERSION");
  release.erase(release.find_last_not_of(" \n") + 1);
  const CliRun run = run_cli("--version");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out, "pcdist " + release + " (" + version()["revision"].get<std::string>() + ")\n");
  EXPECT_NE(run_cli("version").out.find("pcdist " + release + " "), std::string::npos);
}

TEST(Provenance, PcdistAloneShowsWhatItCanDo) {
  const CliRun run = run_cli("");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  for (const char* command : {"distance", "evaluate", "metrics", "simulate", "upsample", "version"})
    EXPECT_NE(run.out.find(command), std::string::npos) << command << " not listed:\n" << run.out;
}

TEST(Provenance, VersionBadInputExitsTwoWithOneLine) {
  for (const char* args : {"version --bogus", "version extra"}) {
    const CliRun run = run_cli(args);
    EXPECT_EQ(run.exit_code, 2) << args << "\n" << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << args << "\n" << run.err;
  }
}

TEST(Provenance, DistanceJson) {
  const CliRun run = run_cli("distance --example --metric cd --format json --seed 7");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  expect_provenance(nlohmann::json::parse(run.out), {"distance", "--example", "--metric", "cd", "--format", "json", "--seed", "7"}, 7);
}

TEST(Provenance, InfoPatchesAndEvaluateJson) {
  ScratchDir dir("pcdist_provenance");
  const std::string scan = dir.file("scan.ply"), low = dir.file("low.ply"), patches = dir.file("patches");
  ASSERT_EQ(run_cli("simulate --seed 3 --out '" + scan + "'").exit_code, 0);
  ASSERT_EQ(run_cli("decimate '" + scan + "' '" + low + "'").exit_code, 0);

  const CliRun info = run_cli("info '" + scan + "' --format json");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  expect_provenance(nlohmann::json::parse(info.out), {"info", scan, "--format", "json"}, nullptr);

  const CliRun cut = run_cli("patches '" + scan + "' --points 256 --count 2 --seed 5 --out '" + patches + "'");
  ASSERT_EQ(cut.exit_code, 0) << cut.err;
  nlohmann::json index;
  for (const auto& e : std::filesystem::directory_iterator(patches)) {
    if (e.path().extension() == ".json") index = nlohmann::json::parse(slurp(e.path()));
  }
  expect_provenance(index, {"patches", scan, "--points", "256", "--count", "2", "--seed", "5", "--out", patches}, 5);

  const CliRun eval = run_cli("evaluate '" + low + "' '" + scan + "' --format json --emd-points 256 --seed 9");
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  expect_provenance(nlohmann::json::parse(eval.out), {"evaluate", low, scan, "--format", "json", "--emd-points", "256", "--seed", "9"}, 9);
}

TEST(Provenance, SensitivityJson) {
  ScratchDir dir("pcdist_provenance_sensitivity");
  const std::string out = dir.file("sweep.json");
  const CliRun run = run_cli("sensitivity --perturbation jitter --simulate --points 200 --levels 2 --max 0.05 --repeats 1 "
                             "--metrics cd --seed 11 --out '" + out + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  expect_provenance(nlohmann::json::parse(slurp(out)),
                    {"sensitivity", "--perturbation", "jitter", "--simulate", "--points", "200", "--levels", "2", "--max",
                     "0.05", "--repeats", "1", "--metrics", "cd", "--seed", "11", "--out", out},
                    11);
}

}  // namespace
}  // namespace pcdist::testing

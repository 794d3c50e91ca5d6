// `pcdist evaluate --shard I/N` + `pcdist merge`: 1 and 3 shards give exactly the unsharded result (JSON, table,
// per-scan CSV); a killed run resumes from its journal; GNU parallel runs the shards (scripts/parallel_evaluate.sh)
// with each job's share of the cores; --progress, --threads; errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <sys/wait.h>

#include "support/run_cli.hpp"

namespace pcdist::testing {
namespace {

using nlohmann::json;

class ShardMerge : public ::testing::Test {
 protected:
  static inline std::unique_ptr<ScratchDir> dir;
  static inline std::string data;  // the evaluate options of the data set
  static void SetUpTestSuite() {
    dir = std::make_unique<ScratchDir>("pcdist_shard_merge");
    for (const char* sub : {"gt", "pred"}) std::filesystem::create_directories(dir->path / sub);
    // five scans: with 3 shards, shard 1 holds scans 1 and 4, shard 2 scans 2 and 5, shard 3 scan 3
    for (int seed = 1; seed <= 5; ++seed) {
      const std::string gt = dir->file("gt/scan" + std::to_string(seed) + ".ply");
      ASSERT_EQ(run_cli("simulate --seed " + std::to_string(seed) + " --crop-kitti --out '" + gt + "'").exit_code, 0);
      ASSERT_EQ(run_cli("decimate '" + gt + "' '" + dir->file("pred/scan" + std::to_string(seed) + ".ply") + "'").exit_code, 0);
    }
    data = "--pred-dir '" + dir->file("pred") + "' --gt-dir '" + dir->file("gt") + "' --emd-points 128 --projections 20 --bootstrap 200";
  }
  static void TearDownTestSuite() { dir.reset(); }
  static void run_ok(const std::string& args) {
    const CliRun run = run_cli(args);
    ASSERT_EQ(run.exit_code, 0) << args << "\n" << run.err;
  }
  static json without_provenance(json j) {
    EXPECT_TRUE(j.contains("provenance"));
    j.erase("provenance");
    return j;
  }
  /// The CSV's fields, line by line (no quoted fields: the scan names here hold no comma).
  static std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
      std::vector<std::string> fields;
      std::size_t start = 0;
      for (std::size_t comma; (comma = line.find(',', start)) != std::string::npos; start = comma + 1)
        fields.push_back(line.substr(start, comma - start));
      fields.push_back(line.substr(start));
      rows.push_back(fields);
    }
    return rows;
  }
  /// The per-scan CSV holds the report's scans: a column per number of the mean (JSON pointer without "/"),
  /// each value read back equal to the scan's value in the JSON, empty where the scan's is null.
  static void expect_csv_of(const std::string& text, const json& report) {
    const auto rows = csv_rows(text);
    const auto& scans = report.at("scans");
    ASSERT_EQ(rows.size(), scans.size() + 1) << text;
    std::vector<std::string> numbers;  // the mean's numbers, in the JSON's order
    const json flat = report.at("mean").flatten();
    for (const auto& [pointer, value] : flat.items())
      if (value.is_number()) numbers.push_back(pointer.substr(1));
    std::vector<std::string> header(rows[0].begin() + 1, rows[0].end()), sorted = header;
    ASSERT_EQ(rows[0][0], "scan");
    std::sort(sorted.begin(), sorted.end());
    std::sort(numbers.begin(), numbers.end());
    EXPECT_EQ(sorted, numbers);
    EXPECT_EQ(header.front(), "cd");  // the JSON's key order: cd, dropped_rings/..., ...
    for (std::size_t r = 0; r < scans.size(); ++r) {
      ASSERT_EQ(rows[r + 1].size(), rows[0].size()) << text;
      EXPECT_EQ(rows[r + 1][0], scans[r].at("name").get<std::string>());
      for (std::size_t c = 0; c < header.size(); ++c) {
        const json::json_pointer at("/" + header[c]);
        const std::string& field = rows[r + 1][c + 1];
        if (!scans[r].contains(at) || scans[r].at(at).is_null()) EXPECT_EQ(field, "") << header[c];
        else EXPECT_EQ(std::stod(field), scans[r].at(at).get<double>()) << header[c] << " of " << rows[r + 1][0];
      }
    }
  }
  static void expect_bad(const std::string& args, const std::string& needle) {
    const CliRun run = run_cli(args);
    EXPECT_EQ(run.exit_code, 2) << args << "\nstderr: " << run.err;
    EXPECT_NE(run.err.find(needle), std::string::npos) << args << "\nstderr: " << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  }
};

TEST_F(ShardMerge, OneAndThreeShardsGiveTheUnshardedResult) {
  run_ok("evaluate " + data + " --out '" + dir->file("all.md") + "'");
  run_ok("evaluate " + data + " --format json --out '" + dir->file("all.json") + "' --csv '" + dir->file("all.csv") + "'");
  for (int i = 1; i <= 3; ++i)
    run_ok("evaluate " + data + " --shard " + std::to_string(i) + "/3 --out '" + dir->file("s" + std::to_string(i) + ".json") + "'");
  run_ok("evaluate " + data + " --shard 1/1 --out '" + dir->file("one.json") + "'");

  const auto shard2 = json::parse(slurp(dir->file("s2.json")));
  EXPECT_EQ(shard2["kind"], "pcdist evaluate shard");
  ASSERT_EQ(shard2["scans"].size(), 2u);
  EXPECT_EQ(shard2["scans"][0]["name"], "scan2");
  EXPECT_EQ(shard2["scans"][1]["name"], "scan5");
  EXPECT_EQ(shard2["data_set_scans"], 5);

  // shards in any order; tables byte-identical, JSON identical but for the provenance (another command)
  const std::string three = "merge '" + dir->file("s3.json") + "' '" + dir->file("s1.json") + "' '" + dir->file("s2.json") + "'";
  run_ok(three + " --format table --out '" + dir->file("m3.md") + "'");
  run_ok(three + " --out '" + dir->file("m3.json") + "' --csv '" + dir->file("m3.csv") + "'");
  run_ok("merge '" + dir->file("one.json") + "' --format table --out '" + dir->file("m1.md") + "'");
  run_ok("merge '" + dir->file("one.json") + "' --out '" + dir->file("m1.json") + "'");
  const std::string table = slurp(dir->file("all.md"));
  EXPECT_NE(table.find("| mean of 5 |"), std::string::npos) << table;
  EXPECT_EQ(slurp(dir->file("m3.md")), table);
  EXPECT_EQ(slurp(dir->file("m1.md")), table);
  const auto all = without_provenance(json::parse(slurp(dir->file("all.json"))));
  EXPECT_EQ(without_provenance(json::parse(slurp(dir->file("m3.json")))), all);
  EXPECT_EQ(without_provenance(json::parse(slurp(dir->file("m1.json")))), all);
  EXPECT_EQ(slurp(dir->file("m3.json")).find("provenance") != std::string::npos, true);
  // the per-scan CSV: the JSON's scans; the merged one byte-identical to the unsharded one
  expect_csv_of(slurp(dir->file("all.csv")), all);
  EXPECT_EQ(slurp(dir->file("m3.csv")), slurp(dir->file("all.csv")));
}

// --progress (stderr is no terminal here): a line per scan with the shard's counts, the scan's seconds and
// the ETA, instead of the scores; --threads sets the OpenMP threads the provenance records.
TEST_F(ShardMerge, ProgressLinesAndThreads) {
  const CliRun run = run_cli("evaluate " + data + " --shard 2/3 --progress --threads 1 --out '" + dir->file("progress.json") + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::regex line(R"(evaluate: scan ([0-9]+)/([0-9]+) (\w+) \([0-9]+\.[0-9] s\), ETA [0-9]{2}:[0-9]{2})");
  std::vector<std::string> seen;
  std::istringstream lines(run.err);
  for (std::string l; std::getline(lines, l);) {
    std::smatch m;
    ASSERT_TRUE(std::regex_match(l, m, line)) << l;
    seen.push_back(m[1].str() + "/" + m[2].str() + " " + m[3].str());
  }
  EXPECT_EQ(seen, (std::vector<std::string>{"1/2 scan2", "2/2 scan5"})) << run.err;
  EXPECT_EQ(json::parse(slurp(dir->file("progress.json")))["provenance"]["threads"], 1);
}

// A run killed after its first scan resumes: the journalled scan is taken as it is (here marked, to show
// it is not recomputed), a torn last line is dropped, the rest is scored; the journal is removed at the end.
TEST_F(ShardMerge, KilledRunResumesFromItsJournal) {
  const std::string out = dir->file("resume.json");
  const std::string journal = out + ".partial";
  // make the second scan unreadable: the run stops with exit 2 after journalling scan1
  const std::string pred2 = dir->file("pred/scan2.ply");
  std::filesystem::rename(pred2, dir->file("scan2.keep"));
  { std::ofstream(pred2) << "not a ply file\n"; }
  const CliRun failed = run_cli("evaluate " + data + " --format json --out '" + out + "'");
  std::filesystem::rename(dir->file("scan2.keep"), pred2);
  ASSERT_EQ(failed.exit_code, 2) << failed.err;
  ASSERT_TRUE(std::filesystem::exists(journal));
  std::vector<std::string> lines;
  {
    std::ifstream in(journal);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  ASSERT_EQ(lines.size(), 2u) << "header and scan1";
  auto scan1 = json::parse(lines[1]);
  ASSERT_EQ(scan1["name"], "scan1");
  scan1["cd"] = 12345.0;  // a value no evaluation gives
  {
    std::ofstream rewrite(journal, std::ios::trunc);
    rewrite << lines[0] << '\n' << scan1.dump() << '\n' << R"({"name": "scan2", "cd": 0.)";  // torn: killed mid-line
  }
  const CliRun resumed = run_cli("evaluate " + data + " --format json --out '" + out + "'");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("1 of 5 scans already scored"), std::string::npos) << resumed.err;
  EXPECT_NE(resumed.err.find("evaluate: [2/5] scan2: F@0.05 "), std::string::npos) << resumed.err;  // no terminal: the scores
  EXPECT_EQ(resumed.err.find("ETA"), std::string::npos) << resumed.err;
  EXPECT_FALSE(std::filesystem::exists(journal));
  const auto j = json::parse(slurp(out));
  ASSERT_EQ(j["scans"].size(), 5u);
  EXPECT_EQ(j["scans"][0]["cd"], 12345.0);
  EXPECT_LT(j["scans"][1]["cd"].get<double>(), 1.0);  // scan2 scored afresh

  // a journal of other settings is refused, not mixed in
  { std::ofstream(journal) << lines[0] << '\n'; }
  expect_bad("evaluate " + data + " --voxel 0.2 --format json --out '" + out + "'", "an unfinished run with other settings");
  std::filesystem::remove(journal);
}

TEST_F(ShardMerge, GnuParallelRunsTwoShards) {
  ASSERT_EQ(std::system("command -v parallel >/dev/null"), 0) << "GNU parallel is missing: bash scripts/setup.sh installs it";
  const std::string out = dir->file("parallel.json");
  const std::string command = std::string("bash '") + PCDIST_SOURCE_DIR + "/scripts/parallel_evaluate.sh' --shards 2 --jobs 2 --out '" +
                              out + "' --pcdist '" + PCDIST_CLI_PATH + "' -- " + data + " >'" + dir->file("parallel.log") + "' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << slurp(dir->file("parallel.log"));
  EXPECT_TRUE(std::filesystem::exists(out + ".shards/shard_1.json"));
  EXPECT_TRUE(std::filesystem::exists(out + ".shards/shard_2.json"));
  run_ok("evaluate " + data + " --format json --out '" + dir->file("unsharded.json") + "'");
  EXPECT_EQ(without_provenance(json::parse(slurp(out))), without_provenance(json::parse(slurp(dir->file("unsharded.json")))));
  // a rerun skips the finished shards (parallel --resume) and merges again
  ASSERT_EQ(std::system(command.c_str()), 0) << slurp(dir->file("parallel.log"));
  EXPECT_EQ(slurp(dir->file("parallel.log")).find("evaluate: ["), std::string::npos) << slurp(dir->file("parallel.log"));
}

// scripts/slurm/evaluate.sbatch as two array tasks would run it (the SLURM_* variables set by hand; no
// Slurm here), then merge: the unsharded result.
// parallel_evaluate.sh's own usage errors: exit 2 with the reason, before any shard runs.
TEST_F(ShardMerge, ParallelScriptUsageErrorsExitTwo) {
  const std::string script = std::string("bash '") + PCDIST_SOURCE_DIR + "/scripts/parallel_evaluate.sh' ";
  const auto expect_usage = [&](const std::string& args, const std::string& reason) {
    const std::string log = dir->file("usage.log");
    const int status = std::system((script + args + " >'" + log + "' 2>&1").c_str());
    ASSERT_TRUE(WIFEXITED(status)) << args;
    EXPECT_EQ(WEXITSTATUS(status), 2) << args;
    const std::string err = slurp(log);
    EXPECT_NE(err.find(reason), std::string::npos) << args << "\n" << err;
    EXPECT_NE(err.find("usage: parallel_evaluate.sh"), std::string::npos) << err;
  };
  const std::string out = " --out '" + dir->file("never.json") + "'";
  expect_usage("--shards 0" + out + " -- " + data, "--shards must be a count >= 1, got '0'");
  expect_usage("--shards two" + out + " -- " + data, "--shards must be a count >= 1, got 'two'");
  expect_usage("--shards 2 -- " + data, "--out RESULT.json is required");
  expect_usage("--shards 2" + out, "no pcdist evaluate options after --");
  expect_usage("--bogus 1", "unknown option --bogus");
  expect_usage("--shards 2 --jobs 0" + out + " -- " + data, "--jobs must be a count >= 1, got '0'");
  EXPECT_FALSE(std::filesystem::exists(dir->file("never.json.shards")));
}

// parallel_evaluate.sh with a stand-in for pcdist that logs its OMP_NUM_THREADS and arguments: each of J jobs
// gets max(1, cores / J) threads, unless the evaluate options give --threads; --csv goes to the merge.
TEST_F(ShardMerge, ParallelScriptSplitsTheCoresAmongJobs) {
  ASSERT_EQ(std::system("command -v parallel >/dev/null"), 0) << "GNU parallel is missing: bash scripts/setup.sh installs it";
  const std::string log = dir->file("fake.log"), fake = dir->file("fake_pcdist");
  {
    std::ofstream f(fake);
    f << "#!/bin/sh\necho \"OMP=${OMP_NUM_THREADS-unset} $*\" >>'" << log << "'\n";
  }
  std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
  FILE* p = ::popen("nproc", "r");
  ASSERT_NE(p, nullptr);
  int cores = 0;
  ASSERT_EQ(std::fscanf(p, "%d", &cores), 1);
  ::pclose(p);
  const auto run_script = [&](const std::string& args, const std::string& evaluate_args) {
    std::filesystem::remove(log);
    const std::string command = std::string("env -u OMP_NUM_THREADS bash '") + PCDIST_SOURCE_DIR + "/scripts/parallel_evaluate.sh' " +
                                args + " --pcdist '" + fake + "' -- --pred-dir P" + evaluate_args + " >/dev/null 2>&1";
    EXPECT_EQ(std::system(command.c_str()), 0) << args;
    std::vector<std::string> lines;
    std::ifstream in(log);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    std::sort(lines.begin(), lines.end());
    return lines;
  };
  const std::string t = std::to_string(std::max(1, cores / 2));
  const std::string out = dir->file("split.json");
  EXPECT_EQ(run_script("--shards 3 --jobs 2 --out '" + out + "' --csv '" + dir->file("split.csv") + "'", ""),
            (std::vector<std::string>{
                "OMP=" + t + " evaluate --pred-dir P --threads " + t + " --shard 1/3 --out " + out + ".shards/shard_1.json",
                "OMP=" + t + " evaluate --pred-dir P --threads " + t + " --shard 2/3 --out " + out + ".shards/shard_2.json",
                "OMP=" + t + " evaluate --pred-dir P --threads " + t + " --shard 3/3 --out " + out + ".shards/shard_3.json",
                "OMP=unset merge " + out + ".shards/shard_1.json " + out + ".shards/shard_2.json " + out + ".shards/shard_3.json --out " +
                    out + " --csv " + dir->file("split.csv")}));
  const std::string own = dir->file("own.json");
  EXPECT_EQ(run_script("--shards 1 --jobs 1 --out '" + own + "'", " --threads 3"),
            (std::vector<std::string>{"OMP=unset evaluate --pred-dir P --threads 3 --shard 1/1 --out " + own + ".shards/shard_1.json",
                                      "OMP=unset merge " + own + ".shards/shard_1.json --out " + own}));
}

TEST_F(ShardMerge, SlurmArrayScriptWritesTheShards) {
  const std::string out = dir->file("slurm.json");
  for (int task = 1; task <= 2; ++task) {
    const std::string command = "SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " SLURM_ARRAY_TASK_COUNT=2 SLURM_CPUS_PER_TASK=2 PCDIST='" +
                                PCDIST_CLI_PATH + "' bash '" + PCDIST_SOURCE_DIR + "/scripts/slurm/evaluate.sbatch' '" + out +
                                "' " + data + " >'" + dir->file("slurm.log") + "' 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << slurp(dir->file("slurm.log"));
  }
  // each task ran on the CPUs it asked for
  EXPECT_EQ(json::parse(slurp(out + ".shards/shard_1.json"))["provenance"]["threads"], 2);
  run_ok("merge '" + out + ".shards/shard_1.json' '" + out + ".shards/shard_2.json' --out '" + out + "'");
  run_ok("evaluate " + data + " --format json --out '" + dir->file("slurm_unsharded.json") + "'");
  EXPECT_EQ(without_provenance(json::parse(slurp(out))), without_provenance(json::parse(slurp(dir->file("slurm_unsharded.json")))));
}

TEST_F(ShardMerge, BadShardsExitTwoWithOneLine) {
  expect_bad("evaluate " + data + " --shard 0/3", "--shard: '0/3' is not I/N");
  expect_bad("evaluate " + data + " --shard 4/3", "is not I/N");
  expect_bad("evaluate " + data + " --shard 1", "is not I/N");
  expect_bad("evaluate " + data + " --shard a/b", "is not I/N");
  expect_bad("evaluate " + data + " --shard 1/2 --format table", "--shard writes the shard JSON");
  expect_bad("evaluate a.ply b.ply --shard 1/2", "--shard needs a data set");
  expect_bad("evaluate " + data + " --threads -1", "--threads must be >= 0 (0: all cores), got -1");
  expect_bad("evaluate " + data + " --shard 1/2 --csv '" + dir->file("x.csv") + "'", "--csv with --shard");
  const CliRun word = run_cli("evaluate " + data + " --threads two");
  EXPECT_EQ(word.exit_code, 2) << word.err;
  EXPECT_NE(word.err.find("--threads"), std::string::npos) << word.err;
  const std::string s1 = dir->file("bad1.json"), s2 = dir->file("bad2.json"), other = dir->file("other.json");
  run_ok("evaluate " + data + " --shard 1/2 --out '" + s1 + "'");
  run_ok("evaluate " + data + " --shard 2/2 --out '" + s2 + "'");
  run_ok("evaluate " + data + " --shard 2/2 --voxel 0.3 --out '" + other + "'");
  expect_bad("merge", "needs the shard files");
  expect_bad("merge '" + s1 + "'", "missing shard(s) 2 of 2");
  expect_bad("merge '" + s1 + "' '" + s1 + "'", "given twice");
  expect_bad("merge '" + s1 + "' '" + other + "'", "differs from");
  expect_bad("merge '" + s1 + "' '" + dir->file("nowhere.json") + "'", "nowhere.json: cannot open");
  { std::ofstream(dir->file("table.md")) << "| scan | CD |\n"; }  // each test runs alone under ctest: its own files
  expect_bad("merge '" + s1 + "' '" + dir->file("table.md") + "'", "not JSON");
  run_ok("evaluate " + data + " --format json --out '" + dir->file("plain.json") + "'");
  expect_bad("merge '" + dir->file("plain.json") + "'", "not a shard of pcdist evaluate or sensitivity --shard");
  expect_bad("merge '" + s1 + "' '" + s2 + "' --format xml", "--format must be json, table or csv");
  expect_bad("merge '" + s1 + "' '" + s2 + "' --csv '" + dir->file("no/such/folder.csv") + "'", "no/such/folder.csv: cannot open for writing");
  expect_bad("merge '" + s1 + "' '" + s2 + "' --format csv", "--format csv does not apply to pcdist evaluate shards");
  // well-formed JSON that is not a whole shard (hand-edited): exit 2 naming the file and the key
  const auto edited = [&](const std::string& name, const std::function<void(json&)>& edit) {
    json j = json::parse(slurp(s2));
    edit(j);
    std::ofstream(dir->file(name)) << j.dump();
    return "merge '" + s1 + "' '" + dir->file(name) + "'";
  };
  expect_bad(edited("noshard.json", [](json& j) { j.erase("shard"); }), "noshard.json: a shard needs \"shard\"");
  expect_bad(edited("noindex.json", [](json& j) { j["shard"]["index"] = "2"; }), "noindex.json: a shard needs \"index\"");
  expect_bad(edited("noscans.json", [](json& j) { j.erase("scans"); }), "noscans.json: a shard needs \"scans\"");
  expect_bad(edited("noname.json", [](json& j) { j["scans"][0].erase("name"); }), "noname.json: a shard needs \"name\"");
  // a key only the report reads (the bootstrap of the interval): still exit 2, naming the key
  expect_bad(edited("nobootstrap.json", [](json& j) { j["header"].erase("bootstrap"); }),
             "nobootstrap.json: a shard needs \"bootstrap\"");
  {  // a whole one-shard run whose header holds a value of the wrong type
    json j = json::parse(slurp(s2));
    j["shard"] = {{"index", 1}, {"count", 1}};
    j["data_set_scans"] = j["scans"].size();
    j["header"]["bootstrap"] = "many";
    std::ofstream(dir->file("badvalue.json")) << j.dump();
  }
  expect_bad("merge '" + dir->file("badvalue.json") + "'", "a shard's content is malformed");
}

// A sensitivity sweep in 2 shards: the merged JSON is the unsharded one but for timings and provenance, the
// CSV is byte-identical; a shard cannot write a CSV; shards of different sweeps or kinds are refused.
TEST_F(ShardMerge, SensitivityShardsMergeIntoTheUnshardedSweep) {
  const std::string sweep = "sensitivity --simulate --perturbation jitter --points 200 --levels 4 --repeats 2 --metrics cd,swd,hd";
  run_ok(sweep + " --out '" + dir->file("sweep.json") + "' --csv '" + dir->file("sweep.csv") + "'");
  for (int i = 1; i <= 2; ++i)
    run_ok(sweep + " --shard " + std::to_string(i) + "/2 --out '" + dir->file("sweep" + std::to_string(i) + ".json") + "'");
  const std::string shards = " '" + dir->file("sweep2.json") + "' '" + dir->file("sweep1.json") + "'";
  run_ok("merge" + shards + " --out '" + dir->file("merged.json") + "'");
  run_ok("merge" + shards + " --format csv --out '" + dir->file("merged.csv") + "'");
  EXPECT_EQ(slurp(dir->file("merged.csv")), slurp(dir->file("sweep.csv")));
  auto timeless = [](json j) {
    j.erase("provenance");
    j["params"].erase("seconds");
    for (auto& [name, curve] : j["metrics"].items()) curve.erase("seconds");
    return j;
  };
  const auto shard1 = json::parse(slurp(dir->file("sweep1.json")));
  EXPECT_EQ(shard1["kind"], "pcdist sensitivity shard");
  EXPECT_TRUE(shard1["metrics"]["cd"]["values"][0][1].is_null());  // job 1 (level 0, repeat 1) is shard 2's
  EXPECT_EQ(timeless(json::parse(slurp(dir->file("merged.json")))), timeless(json::parse(slurp(dir->file("sweep.json")))));

  expect_bad(sweep + " --shard 1/2 --out '" + dir->file("x.json") + "' --csv '" + dir->file("x.csv") + "'", "--csv with --shard");
  expect_bad(sweep + " --shard 3/2 --out '" + dir->file("x.json") + "'", "--shard: '3/2' is not I/N");
  run_ok(sweep + " --seed 1 --shard 2/2 --out '" + dir->file("sweep_other.json") + "'");
  expect_bad("merge '" + dir->file("sweep1.json") + "' '" + dir->file("sweep_other.json") + "'", "not shards of one sweep");
  expect_bad("merge '" + dir->file("sweep1.json") + "'", "missing shard(s) 2 of 2");
  expect_bad("merge" + shards + " --format table", "--format table does not apply to pcdist sensitivity shards");
  expect_bad("merge" + shards + " --csv '" + dir->file("x.csv") + "'", "--csv applies to pcdist evaluate shards");
  // both shards without the sweep's seed (of the provenance): exit 2, naming the key
  for (int i = 1; i <= 2; ++i) {
    json j = json::parse(slurp(dir->file("sweep" + std::to_string(i) + ".json")));
    j["params"].erase("seed");
    std::ofstream(dir->file("sweep_noseed" + std::to_string(i) + ".json")) << j.dump();
  }
  expect_bad("merge '" + dir->file("sweep_noseed1.json") + "' '" + dir->file("sweep_noseed2.json") + "'", "'seed'");
  run_ok("evaluate " + data + " --shard 2/2 --out '" + dir->file("eval2.json") + "'");
  expect_bad("merge '" + dir->file("sweep1.json") + "' '" + dir->file("eval2.json") + "'", "a pcdist evaluate shard");
}

}  // namespace
}  // namespace pcdist::testing

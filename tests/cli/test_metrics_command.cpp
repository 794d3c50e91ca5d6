// `pcdist metrics`: lists every metric of metric_specs() with every option, its flag and default, and the
// listed flags are the ones `pcdist distance` and `pcdist sensitivity` accept.

#include <gtest/gtest.h>

#include <set>

#include <nlohmann/json.hpp>

#include "pcdist/metrics/metric_spec.hpp"
#include "support/run_cli.hpp"

namespace {

using pcdist::testing::run_cli;

TEST(MetricsCommand, JsonListsEverySpecWithItsOptions) {
  const auto run = run_cli("metrics --format json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  const auto& specs = pcdist::metrics::metric_specs();
  ASSERT_EQ(j.size(), specs.size());
  for (std::size_t i = 0; i < specs.size(); ++i) {
    EXPECT_EQ(j[i]["name"], specs[i].name);
    EXPECT_EQ(j[i]["equal_sizes"].get<bool>(), specs[i].equal_sizes);
    ASSERT_EQ(j[i]["options"].size(), specs[i].options.size()) << specs[i].name;
    for (std::size_t k = 0; k < specs[i].options.size(); ++k) {
      const auto& o = specs[i].options[k];
      EXPECT_EQ(j[i]["options"][k]["flag"], "--" + o.cli_flag);
      const auto& listed = j[i]["options"][k]["default"];  // a choice is listed as its word, the rest as JSON numbers
      EXPECT_EQ(pcdist::metrics::to_string(
                    pcdist::metrics::parse_option_value(o, listed.is_string() ? listed.get<std::string>() : listed.dump())),
                pcdist::metrics::to_string(o.default_value))
          << o.name;
    }
  }
}

TEST(MetricsCommand, EveryListedFlagIsAcceptedByTheMetricCommands) {
  // every flag at its default on one command line: a command that did not know a flag would exit 2
  const auto j = nlohmann::json::parse(run_cli("metrics --format json").out);
  std::string all, all_but_seed;
  std::set<std::string> seen;
  for (const auto& spec : j) {
    for (const auto& o : spec["options"]) {
      const std::string flag = o["flag"];
      // Sinkhorn at its default 0.1 m blur takes ~1600 iterations on the 2048-point example (8 s, ten times
      // that under the sanitizers): a flag is accepted whatever its value, so a short budget here
      const std::string value = flag == "--sinkhorn-max-iterations" ? std::string("50") : o["default"].dump();
      const std::string text = " " + flag + " " + value;
      if (!seen.insert(flag).second) continue;
      all += text;
      if (flag != "--seed") all_but_seed += text;  // sensitivity's own --seed seeds the whole sweep
    }
  }
  EXPECT_NE(all.find("--emd-gap"), std::string::npos);
  const auto d = run_cli("distance --example --metric all,emd_exact" + all);
  EXPECT_EQ(d.exit_code, 0) << d.err;
  const auto s = run_cli("sensitivity --perturbation jitter --simulate --points 64 --levels 2 --repeats 1 --metrics cd" +
                         all_but_seed + " --out /dev/null");
  EXPECT_EQ(s.exit_code, 0) << s.err;
}

TEST(MetricsCommand, MarkdownAndTableNameEveryMetricAndBadFormatExits2) {
  const auto md = run_cli("metrics --format markdown"), table = run_cli("metrics");
  ASSERT_EQ(md.exit_code, 0);
  ASSERT_EQ(table.exit_code, 0);
  for (const auto& spec : pcdist::metrics::metric_specs()) {
    EXPECT_NE(md.out.find("`" + spec.name + "`"), std::string::npos) << spec.name;
    EXPECT_NE(table.out.find(spec.name + " — "), std::string::npos) << spec.name;
  }
  const auto bad = run_cli("metrics --format yaml");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--format must be table, json or markdown"), std::string::npos) << bad.err;
}

}  // namespace

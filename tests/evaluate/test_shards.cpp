// Shards of a data-set evaluation: round-robin ownership, the keys a shard must have (named when missing),
// the partition check, and the merge, which must equal dataset_report over all scans in name order.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pcdist/evaluate/dataset_report.hpp"
#include "pcdist/evaluate/shards.hpp"

namespace pcdist::evaluate {
namespace {

using nlohmann::json;

json header() {
  return dataset_header("method", "pred", "gt", "", 50, 7, json{{"tau_m", {0.1}}});
}

json scan(const std::string& name, double cd) { return {{"name", name}, {"cd", cd}}; }

json shard(int index, int count, std::vector<json> scans, std::size_t total) {
  return {{"kind", kEvaluateShardKind}, {"shard", Shard{index, count}.to_json()}, {"data_set_scans", total},
          {"header", header()},         {"settings", {{"tau", "0.1"}}},          {"scans", std::move(scans)}};
}

/// The message of what `f` throws as std::invalid_argument ("" when it does not throw).
template <class F>
std::string invalid_argument_of(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Shards, RoundRobinOwnership) {
  const Shard s{2, 3};
  std::vector<std::size_t> owned;
  for (std::size_t k = 0; k < 8; ++k)
    if (s.owns(k)) owned.push_back(k);
  EXPECT_EQ(owned, (std::vector<std::size_t>{1, 4, 7}));
  EXPECT_NO_THROW(validate_shard({3, 3}));
  EXPECT_THROW(validate_shard({0, 3}), std::invalid_argument);
  EXPECT_THROW(validate_shard({4, 3}), std::invalid_argument);
}

TEST(Shards, MergeIsTheReportOfAllScansByName) {
  // scans a..e in name order; shard 1 of 2 holds a, c, e and shard 2 b, d (given in another order)
  const std::vector<json> shards = {shard(2, 2, {scan("d", 4.0), scan("b", 2.0)}, 5),
                                    shard(1, 2, {scan("a", 1.0), scan("c", 3.0), scan("e", 5.0)}, 5)};
  const json merged = merge_evaluation_shards(shards, {"s2", "s1"});
  const json expected = dataset_report(header(), {scan("a", 1.0), scan("b", 2.0), scan("c", 3.0), scan("d", 4.0), scan("e", 5.0)});
  EXPECT_EQ(merged, expected);
  EXPECT_DOUBLE_EQ(merged["mean"]["cd"].get<double>(), 3.0);  // (1 + 2 + 3 + 4 + 5) / 5
  EXPECT_EQ(merged["count"], 5);
}

TEST(Shards, MissingKeysAreNamed) {
  json no_bootstrap = shard(1, 1, {scan("a", 1.0)}, 1);
  no_bootstrap["header"].erase("bootstrap");
  EXPECT_NE(invalid_argument_of([&] { check_evaluation_shard_keys(no_bootstrap, "f.json"); })
                .find("f.json: a shard needs \"bootstrap\""),
            std::string::npos);
  json no_settings = shard(1, 1, {scan("a", 1.0)}, 1);
  no_settings.erase("settings");
  EXPECT_NE(invalid_argument_of([&] { (void)merge_evaluation_shards({no_settings}, {"g.json"}); })
                .find("g.json: a shard needs \"settings\""),
            std::string::npos);
  json no_count = shard(1, 1, {scan("a", 1.0)}, 1);
  no_count["shard"].erase("count");
  EXPECT_NE(invalid_argument_of([&] { check_shard_keys(no_count, "h.json"); }).find("h.json: a shard needs \"count\""),
            std::string::npos);
}

TEST(Shards, RefusesWhatIsNotOneWholeRun) {
  const json s1 = shard(1, 2, {scan("a", 1.0)}, 2), s2 = shard(2, 2, {scan("b", 2.0)}, 2);
  EXPECT_NE(invalid_argument_of([&] { check_shard_partition({s1}, {"s1"}); }).find("missing shard(s) 2 of 2"), std::string::npos);
  EXPECT_NE(invalid_argument_of([&] { check_shard_partition({s1, s1}, {"s1", "again"}); }).find("again: shard 1/2 given twice"),
            std::string::npos);
  json other = s2;
  other["settings"]["tau"] = "0.2";
  EXPECT_NE(invalid_argument_of([&] { (void)merge_evaluation_shards({s1, other}, {"s1", "other"}); })
                .find("other: its \"settings\" differs from s1's"),
            std::string::npos);
  const json twice = shard(2, 2, {scan("a", 1.0)}, 2);
  EXPECT_NE(invalid_argument_of([&] { (void)merge_evaluation_shards({s1, twice}, {"s1", "twice"}); }).find("scan a is in two shards"),
            std::string::npos);
  const json short_run = shard(2, 2, {}, 2);
  EXPECT_NE(invalid_argument_of([&] { (void)merge_evaluation_shards({s1, short_run}, {"s1", "short"}); })
                .find("the shards hold 1 scans, the data set has 2"),
            std::string::npos);
}

}  // namespace
}  // namespace pcdist::evaluate

#include "pcdist/evaluate/dataset_summary.hpp"

#include <gtest/gtest.h>

namespace pcdist::evaluate {
namespace {

TEST(DatasetSummary, MeansEveryNumberAndSkipsArraysAndNulls) {
  const std::vector<nlohmann::json> scans{
      {{"cd", 1.0}, {"fscore", {{"0.1", {{"f", 0.5}}}}}, {"dropped", nullptr}, {"per_ring", {1, 2}}, {"name", "a"}},
      {{"cd", 3.0}, {"fscore", {{"0.1", {{"f", 0.7}}}}}, {"dropped", 0.25}, {"per_ring", {3}}, {"name", "b"}}};
  const auto s = summarize_scans(scans, 1000, 1);
  EXPECT_DOUBLE_EQ(s.mean["cd"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(s.mean["fscore"]["0.1"]["f"].get<double>(), 0.6);
  EXPECT_DOUBLE_EQ(s.mean["dropped"].get<double>(), 0.25);  // only the scan that has it
  EXPECT_FALSE(s.mean.contains("per_ring"));
  EXPECT_FALSE(s.mean.contains("name"));
  EXPECT_DOUBLE_EQ(s.ci95["cd"][0].get<double>(), 1.0);  // n = 2: the interval spans both values
  EXPECT_DOUBLE_EQ(s.ci95["cd"][1].get<double>(), 3.0);
  EXPECT_THROW(summarize_scans({}), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::evaluate

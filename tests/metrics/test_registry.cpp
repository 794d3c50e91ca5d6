// Tests for pcdist::metrics::evaluate_metric (the metrics by name): each name gives what the metric's
// own function gives with the same options, settings reach the metric, and bad names are refused.

#include "pcdist/metrics/registry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "pcdist/metrics/auction_emd.hpp"
#include "pcdist/metrics/chamfer.hpp"
#include "pcdist/metrics/emd_exact.hpp"
#include "pcdist/metrics/hausdorff.hpp"
#include "pcdist/metrics/sinkhorn.hpp"
#include "pcdist/metrics/sliced_gromov_wasserstein.hpp"
#include "pcdist/metrics/sliced_wasserstein.hpp"
#include "support/clouds.hpp"

namespace {

using namespace pcdist;
using namespace pcdist::metrics;
using pcdist::testing::clustered_cloud;
using pcdist::testing::uniform_cloud;

TEST(MetricRegistry, EveryNameGivesTheMetricItself) {
  const Cloud x = uniform_cloud(90, 1), y = clustered_cloud(90, 2);
  MetricSettings s;
  s.projections = 17;
  s.p = 2;
  s.seed = 9;
  s.emd_relative_gap = 1e-4;
  s.sinkhorn_epsilon = 0.02;
  s.sinkhorn_tolerance = 1e-7;
  EXPECT_EQ(evaluate_metric("cd", x, y, s).value, chamfer(x, y).value);
  EXPECT_EQ(evaluate_metric("hd", x, y, s).value, hausdorff(x, y).value);
  EXPECT_EQ(evaluate_metric("emd", x, y, s).value, auction_emd(x, y, {.relative_gap = 1e-4}).value);
  EXPECT_EQ(evaluate_metric("emd_exact", x, y, s).value, emd_exact(x, y).value);
  EXPECT_EQ(evaluate_metric("sinkhorn", x, y, s).value, sinkhorn(x, y, {.epsilon = 0.02, .tolerance = 1e-7}).value);
  EXPECT_EQ(evaluate_metric("swd", x, y, s).value, sliced_wasserstein(x, y, {.projections = 17, .p = 2, .seed = 9}).value);
  EXPECT_EQ(evaluate_metric("sgw", x, y, s).value, sliced_gromov_wasserstein(x, y, {.projections = 17, .seed = 9}).value);
}

TEST(MetricRegistry, ParamsRecordTheSettingsUsed) {
  const Cloud x = uniform_cloud(60, 3), y = uniform_cloud(60, 4);
  const MetricEvaluation swd = evaluate_metric("swd", x, y, {.projections = 12, .p = 1, .seed = 4});
  EXPECT_EQ(swd.params["projections"], 12);
  EXPECT_EQ(swd.params["seed"], 4);
  // Sinkhorn's default eps: relative_epsilon x squared bbox diagonal, reported with its source.
  const MetricEvaluation rel = evaluate_metric("sinkhorn", x, y, {.sinkhorn_relative_epsilon = 1e-2});
  EXPECT_EQ(rel.params["epsilon_source"], "relative_epsilon * bbox_diagonal^2");
  EXPECT_DOUBLE_EQ(rel.params["epsilon"].get<double>(), sinkhorn(x, y, {.relative_epsilon = 1e-2}).epsilon);
  const MetricEvaluation abs = evaluate_metric("sinkhorn", x, y, {.sinkhorn_epsilon = 0.05});
  EXPECT_EQ(abs.params["epsilon_source"], "absolute");
  EXPECT_DOUBLE_EQ(abs.params["epsilon"].get<double>(), 0.05);
  EXPECT_EQ(abs.status, Status::converged);
}

TEST(MetricRegistry, NamesAndSizeRequirements) {
  const auto& known = known_metric_names();
  for (const auto& name : default_metric_names()) EXPECT_NE(std::find(known.begin(), known.end(), name), known.end());
  EXPECT_EQ(default_metric_names().size(), 6u);
  EXPECT_EQ(known.size(), 7u);
  for (const std::string name : {"emd", "emd_exact", "sgw"}) EXPECT_TRUE(needs_equal_sizes(name)) << name;
  for (const std::string name : {"cd", "hd", "sinkhorn", "swd"}) EXPECT_FALSE(needs_equal_sizes(name)) << name;
}

TEST(MetricRegistry, MetricListsExpandAllAndDropDuplicates) {
  EXPECT_EQ(expand_metric_list("all"), default_metric_names());
  EXPECT_EQ(expand_metric_list("swd,cd,swd"), (std::vector<std::string>{"swd", "cd"}));
  std::vector<std::string> all_and_exact = default_metric_names();
  all_and_exact.push_back("emd_exact");
  EXPECT_EQ(expand_metric_list("all,emd_exact,cd"), all_and_exact);
  EXPECT_EQ(expand_metric_list("nope"), (std::vector<std::string>{"nope"}));  // checked by the caller
  EXPECT_TRUE(expand_metric_list("").empty());
}

TEST(MetricRegistry, UnknownNameAndBadInputAreRefused) {
  const Cloud x = uniform_cloud(10, 5);
  try {
    evaluate_metric("chamfer", x, x);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown metric 'chamfer'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cd, hd, emd"), std::string::npos) << e.what();
  }
  EXPECT_THROW(evaluate_metric("emd", x, uniform_cloud(11, 6)), std::invalid_argument);  // needs #X == #Y
  EXPECT_THROW(evaluate_metric("swd", x, x, {.projections = 0}), std::invalid_argument);
}

}  // namespace

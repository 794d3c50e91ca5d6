// Tests for the metric specs (metric_spec.hpp): each spec gives what the metric's own function gives with
// the same options, options are validated and reach the metric, both gradients agree with central finite
// differences (an independent oracle of d value / dX and d value / dY), and bad names/options are refused.

#include "pcdist/metrics/metric_spec.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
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
#include "support/message_of.hpp"

namespace {

using namespace pcdist;
using namespace pcdist::metrics;
using pcdist::testing::clustered_cloud;
using pcdist::testing::message_of;
using pcdist::testing::uniform_cloud;

MetricOptions opts(std::map<std::string, OptionValue> v) { return MetricOptions(std::move(v)); }

TEST(MetricSpec, EverySpecGivesTheMetricItself) {
  const Cloud x = uniform_cloud(90, 1), y = clustered_cloud(90, 2);
  EXPECT_EQ(find_metric("cd").evaluate(x, y).value, chamfer(x, y).value);
  EXPECT_EQ(find_metric("cd").evaluate(x, y, opts({{"squared", false}})).value, chamfer(x, y, {.squared = false}).value);
  EXPECT_EQ(find_metric("hd").evaluate(x, y).value, hausdorff(x, y).value);
  EXPECT_EQ(find_metric("emd").evaluate(x, y, opts({{"relative_gap", 1e-4}})).value,
            auction_emd(x, y, {.relative_gap = 1e-4}).value);
  EXPECT_EQ(find_metric("emd_exact").evaluate(x, y).value, emd_exact(x, y).value);
  EXPECT_EQ(find_metric("sinkhorn").evaluate(x, y, opts({{"epsilon", 0.02}, {"tolerance", 1e-7}})).value,
            sinkhorn(x, y, {.epsilon = 0.02, .tolerance = 1e-7}).value);
  const auto sk = sinkhorn(x, y, {.epsilon = 0.02, .debiased = true});
  EXPECT_EQ(find_metric("sinkhorn").evaluate(x, y, opts({{"epsilon", 0.02}, {"debiased", true}})).value, sk.divergence);
  EXPECT_EQ(find_metric("sinkhorn").evaluate(x, y, opts({{"epsilon", 0.02}, {"regularized", true}})).value,
            sinkhorn(x, y, {.epsilon = 0.02}).regularized_value);
  EXPECT_EQ(find_metric("swd").evaluate(x, y, opts({{"projections", std::int64_t{17}}, {"p", std::int64_t{2}}, {"seed", std::int64_t{9}}})).value,
            sliced_wasserstein(x, y, {.projections = 17, .p = 2, .seed = 9}).value);
  EXPECT_EQ(find_metric("sgw").evaluate(x, y, opts({{"projections", std::int64_t{17}}, {"seed", std::int64_t{9}}})).value,
            sliced_gromov_wasserstein(x, y, {.projections = 17, .seed = 9}).value);
}

TEST(MetricSpec, ParamsRecordTheOptionsUsed) {
  const Cloud x = uniform_cloud(40, 3), y = uniform_cloud(40, 4);
  const auto swd = find_metric("swd").evaluate(x, y, opts({{"projections", std::int64_t{12}}, {"seed", std::int64_t{4}}}));
  auto param = [](const MetricOutput& o, const std::string& name) {
    for (const auto& p : o.params)
      if (p.name == name) return p.value;
    ADD_FAILURE() << "no param " << name;
    return OptionValue{};
  };
  EXPECT_EQ(std::get<std::int64_t>(param(swd, "projections")), 12);
  EXPECT_EQ(std::get<std::int64_t>(param(swd, "p")), 1);  // the default
  const auto blur = find_metric("sinkhorn").evaluate(x, y, opts({{"blur", 0.2}}));
  EXPECT_EQ(std::get<std::string>(param(blur, "epsilon_source")), "2 blur^2");
  EXPECT_EQ(std::get<double>(param(blur, "blur")), 0.2);
  EXPECT_EQ(std::get<double>(param(blur, "epsilon")), 2.0 * 0.2 * 0.2);
  const auto abs = find_metric("sinkhorn").evaluate(x, y, opts({{"epsilon", 0.05}}));
  EXPECT_DOUBLE_EQ(std::get<double>(param(abs, "epsilon")), 0.05);
  EXPECT_EQ(std::get<std::string>(param(abs, "epsilon_source")), "epsilon");
}

// Sinkhorn's regulariser through the spec: blur b is epsilon 2 b^2 exactly, the default is blur 0.1,
// relative_epsilon (the former bounding-box default) is an unknown option, and blur with epsilon is refused.
TEST(MetricSpecSinkhornBlur, BlurDefaultUnknownRelativeAndAlternatives) {
  const Cloud x = uniform_cloud(50, 31), y = uniform_cloud(45, 32);
  const MetricSpec& sk = find_metric("sinkhorn");
  EXPECT_EQ(sk.evaluate(x, y, opts({{"blur", 0.15}, {"debiased", true}})).value,
            sk.evaluate(x, y, opts({{"epsilon", 2.0 * 0.15 * 0.15}, {"debiased", true}})).value);
  EXPECT_EQ(std::get<double>(sk.option("blur")->default_value), 0.1);
  EXPECT_NEAR(sk.evaluate(x, y).value, sk.evaluate(x, y, opts({{"epsilon", 0.02}})).value, 1e-9);
  try {
    (void)sk.resolve({{"relative_epsilon", 1e-3}});
    ADD_FAILURE() << "relative_epsilon accepted";
  } catch (const pcdist::metrics::OptionError& e) {
    EXPECT_TRUE(e.is_unknown());
    EXPECT_NE(std::string(e.what()).find("pcdist::metrics::sinkhorn: unknown option 'relative_epsilon'"), std::string::npos)
        << e.what();
  }
  for (const double bad : {0.0, -0.1}) {
    try {
      (void)sk.resolve({{"blur", bad}});
      ADD_FAILURE() << "blur " << bad << " accepted";
    } catch (const pcdist::metrics::OptionError& e) {
      EXPECT_EQ(e.option(), "blur");
      EXPECT_NE(e.reason().find("must be > 0"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW((void)sk.resolve({{"blur", std::numeric_limits<double>::infinity()}}), pcdist::metrics::OptionError);
  EXPECT_THROW((void)sk.resolve({{"blur", std::nan("")}}), pcdist::metrics::OptionError);
  // alternatives: both given (epsilon > 0) is refused where the given keys are known; resolve (which also
  // sees resolved maps, every option present) refuses both away from their defaults
  const std::map<std::string, OptionValue> both{{"blur", 0.1}, {"epsilon", 0.05}};
  try {
    sk.refuse_alternatives(both);
    ADD_FAILURE() << "blur with epsilon accepted";
  } catch (const pcdist::metrics::OptionError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("sinkhorn"), std::string::npos) << what;
    EXPECT_NE(what.find("'epsilon'"), std::string::npos) << what;
    EXPECT_NE(what.find("'blur'"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(sk.refuse_alternatives({{"blur", 0.3}, {"epsilon", 0.0}}));  // epsilon 0: "use blur"
  EXPECT_NO_THROW(sk.refuse_alternatives({{"blur", 0.3}, {"epsilon", std::int64_t{0}}}));
  EXPECT_NO_THROW((void)sk.resolve(both));  // blur at its default: epsilon wins
  EXPECT_THROW((void)sk.resolve({{"blur", 0.3}, {"epsilon", 0.05}}), pcdist::metrics::OptionError);
  EXPECT_NO_THROW((void)sk.resolve(sk.resolve({{"epsilon", 0.05}}).values()));  // a resolved map passes again
}

TEST(MetricSpec, TheListHasEveryMetricOnceWithDefaultsThatValidate) {
  std::set<std::string> names;
  for (const auto& spec : metric_specs()) {
    EXPECT_TRUE(names.insert(spec.name).second) << spec.name;
    EXPECT_FALSE(spec.title.empty() || spec.definition.empty()) << spec.name;
    EXPECT_NO_THROW((void)spec.resolve({})) << spec.name;
    for (const auto& o : spec.options) EXPECT_FALSE(o.help.empty() || o.cli_flag.empty()) << spec.name << "." << o.name;
  }
  EXPECT_EQ(names, (std::set<std::string>{"cd", "hd", "emd", "emd_exact", "sinkhorn", "swd", "sgw"}));
  EXPECT_EQ(default_metric_names(), (std::vector<std::string>{"cd", "hd", "emd", "sinkhorn", "swd", "sgw"}));
  for (const std::string name : {"emd", "emd_exact", "sgw"}) EXPECT_TRUE(find_metric(name).equal_sizes) << name;
  for (const std::string name : {"cd", "hd", "sinkhorn", "swd"}) EXPECT_FALSE(find_metric(name).equal_sizes) << name;
  // metrics that share a CLI flag agree on its type
  std::map<std::string, OptionType> flag_types;
  for (const auto& spec : metric_specs())
    for (const auto& o : spec.options) {
      const auto [it, fresh] = flag_types.emplace(o.cli_flag, o.type);
      EXPECT_TRUE(fresh || it->second == o.type) << o.cli_flag;
    }
}

TEST(MetricSpec, ExpandsMetricLists) {
  EXPECT_EQ(expand_metric_list("all"), default_metric_names());
  EXPECT_EQ(expand_metric_list("swd,cd,swd"), (std::vector<std::string>{"swd", "cd"}));
  std::vector<std::string> all_and_exact = default_metric_names();
  all_and_exact.push_back("emd_exact");
  EXPECT_EQ(expand_metric_list("all,emd_exact"), all_and_exact);
}

TEST(MetricSpec, RefusesUnknownNamesAndBadOptionsNamingThem) {
  const Cloud x = uniform_cloud(10, 5);
  EXPECT_NE(message_of<std::invalid_argument>([&] { (void)find_metric("chamfer"); }).find("unknown metric 'chamfer' (known: cd, hd"), std::string::npos);
  const auto& swd = find_metric("swd");
  EXPECT_EQ(message_of<std::invalid_argument>([&] { (void)swd.resolve({{"projections", std::int64_t{0}}}); }),
            "pcdist::metrics::swd: option 'projections' must be >= 1 and <= 2147483647, got 0");
  EXPECT_NE(message_of<std::invalid_argument>([&] { (void)swd.resolve({{"p", std::int64_t{3}}}); }).find("option 'p' must be one of 1, 2, got 3"),
            std::string::npos);
  EXPECT_NE(message_of<std::invalid_argument>([&] { (void)swd.resolve({{"projections", 2.5}}); }).find("must be an integer"), std::string::npos);
  EXPECT_NE(message_of<std::invalid_argument>([&] { (void)swd.resolve({{"gap", 1.0}}); }).find("unknown option 'gap' (options: projections, p, seed)"),
            std::string::npos);
  EXPECT_NE(message_of<std::invalid_argument>([&] { (void)find_metric("emd").resolve({{"relative_gap", 0.0}}); }).find("must be > 0"), std::string::npos);
  EXPECT_NE(message_of<std::invalid_argument>([&] { (void)find_metric("hd").resolve({{"squared", true}}); }).find("(options: none)"), std::string::npos);
  // an integer is a valid real; the metric's own input checks still apply
  EXPECT_NO_THROW((void)find_metric("emd").resolve({{"relative_gap", std::int64_t{1}}}));
  EXPECT_THROW((void)find_metric("emd").evaluate(x, uniform_cloud(11, 6)), std::invalid_argument);  // needs #X == #Y
  EXPECT_THROW((void)find_metric("cd").evaluate(x, Cloud(0, 3)), std::invalid_argument);
}

TEST(MetricSpec, ParsesOptionTextByType) {
  const auto& sk = find_metric("sinkhorn");
  EXPECT_EQ(parse_option_value(*sk.option("debiased"), "true"), OptionValue(true));
  EXPECT_EQ(parse_option_value(*sk.option("max_iterations"), "200"), OptionValue(std::int64_t{200}));
  EXPECT_EQ(parse_option_value(*sk.option("epsilon"), "1e-3"), OptionValue(1e-3));
  EXPECT_THROW(parse_option_value(*sk.option("max_iterations"), "2.5"), std::invalid_argument);
  EXPECT_THROW(parse_option_value(*sk.option("epsilon"), "abc"), std::invalid_argument);
  EXPECT_THROW(parse_option_value(*sk.option("debiased"), "maybe"), std::invalid_argument);
  EXPECT_EQ(to_string(OptionValue(1e-3)), "0.001");
}

/// Central differences of spec.evaluate in double around float coordinates (h = 1e-3, where float
/// rounding of the coordinates stays below ~1e-4 of the difference).
void expect_gradients_match_finite_differences(const std::string& name, const MetricOptions& options, double tol,
                                               Eigen::Index y_points = 12) {
  const auto& spec = find_metric(name);
  const Cloud x = uniform_cloud(12, 21), y = clustered_cloud(y_points, 22);
  const auto out = spec.evaluate(x, y, options, {.gradient_x = true, .gradient_y = true});
  ASSERT_EQ(out.gradient_x.rows(), x.rows()) << name;
  ASSERT_EQ(out.gradient_y.rows(), y.rows()) << name;
  const float h = 1e-3f;
  for (int side = 0; side < 2; ++side) {
    for (Eigen::Index i = 0; i < std::min<Eigen::Index>(12, y_points); i += 5) {
      for (int d = 0; d < 3; ++d) {
        Cloud xp = x, xm = x, yp = y, ym = y;
        (side == 0 ? xp : yp)(i, d) += h;
        (side == 0 ? xm : ym)(i, d) -= h;
        const double fd = (spec.evaluate(xp, yp, options).value - spec.evaluate(xm, ym, options).value) /
                          (double((side == 0 ? xp : yp)(i, d)) - double((side == 0 ? xm : ym)(i, d)));
        const double g = (side == 0 ? out.gradient_x : out.gradient_y)(i, d);
        EXPECT_NEAR(g, fd, tol) << name << (side == 0 ? " dX" : " dY") << " row " << i << " dim " << d;
      }
    }
  }
}

TEST(MetricSpec, BothGradientsMatchFiniteDifferences) {
  expect_gradients_match_finite_differences("cd", {}, 1e-3);
  expect_gradients_match_finite_differences("cd", opts({{"squared", false}}), 1e-3);
  expect_gradients_match_finite_differences("hd", {}, 1e-3);
  expect_gradients_match_finite_differences("emd", opts({{"relative_gap", 1e-9}}), 1e-3);
  expect_gradients_match_finite_differences("emd_exact", {}, 1e-3);
  expect_gradients_match_finite_differences("swd", opts({{"projections", std::int64_t{30}}, {"seed", std::int64_t{3}}}), 1e-3);
  expect_gradients_match_finite_differences("cd", {}, 1e-3, 9);
  expect_gradients_match_finite_differences("sgw", opts({{"projections", std::int64_t{30}}, {"seed", std::int64_t{3}}}), 1e-3);
  const auto sk = [](bool debiased) {
    return opts({{"epsilon", 0.05}, {"tolerance", 1e-10}, {"regularized", true}, {"debiased", debiased}});
  };
  expect_gradients_match_finite_differences("sinkhorn", sk(false), 2e-3);
  expect_gradients_match_finite_differences("sinkhorn", sk(true), 2e-3);
  expect_gradients_match_finite_differences("sinkhorn", sk(true), 2e-3, 9);
  auto multiscale = [&](bool debiased) {
    auto o = sk(debiased);
    o.set("solver", std::string("multiscale"));
    return o;
  };
  expect_gradients_match_finite_differences("sinkhorn", multiscale(false), 2e-3, 9);
  expect_gradients_match_finite_differences("sinkhorn", multiscale(true), 2e-3);
}

/// d/dY from the one solve equals d/dX of the problem with X and Y exchanged (OT_eps and S_eps are
/// symmetric), on both Sinkhorn solvers and a cloud large enough for the multiscale blocks to matter.
TEST(MetricSpec, SinkhornGradientYEqualsTheSwappedProblemsGradientX) {
  const auto& spec = find_metric("sinkhorn");
  const Cloud x = uniform_cloud(700, 31), y = clustered_cloud(500, 32);
  for (const char* solver : {"dense", "multiscale"}) {
    for (bool debiased : {false, true}) {
      const MetricOptions o = opts({{"epsilon", 0.01}, {"tolerance", 1e-9}, {"regularized", true},
                                    {"debiased", debiased}, {"solver", std::string(solver)}});
      const auto both = spec.evaluate(x, y, o, {.gradient_x = true, .gradient_y = true});
      const auto swapped = spec.evaluate(y, x, o, {.gradient_x = true});
      ASSERT_EQ(both.gradient_y.rows(), y.rows());
      const double scale = swapped.gradient_x.cast<double>().cwiseAbs().maxCoeff();
      const double diff = (both.gradient_y.cast<double>() - swapped.gradient_x.cast<double>()).cwiseAbs().maxCoeff();
      EXPECT_LE(diff, 1e-4 * scale) << solver << (debiased ? " debiased" : "");
      EXPECT_NEAR(both.value, swapped.value, 1e-7 * std::abs(both.value)) << solver;
    }
  }
}

/// details asks the same computation for its by-products: the value, status and params do not change,
/// and every option (here the Sinkhorn solver) reaches the solver.
TEST(MetricSpec, DetailsLeaveTheValueAndParamsAsTheyAre) {
  const Cloud x = uniform_cloud(40, 41), y = uniform_cloud(40, 42);
  for (const auto& spec : metric_specs()) {
    const auto plain = spec.evaluate(x, y);
    const auto detailed = spec.evaluate(x, y, {}, {.details = true});
    EXPECT_EQ(detailed.value, plain.value) << spec.name;
    EXPECT_EQ(detailed.status, plain.status) << spec.name;
    ASSERT_EQ(detailed.params.size(), plain.params.size()) << spec.name;
    for (std::size_t k = 0; k < plain.params.size(); ++k) {
      EXPECT_EQ(detailed.params[k].name, plain.params[k].name) << spec.name;
      EXPECT_EQ(detailed.params[k].value, plain.params[k].value) << spec.name << " " << plain.params[k].name;
    }
    const auto& d = detailed.details;
    EXPECT_FALSE(d.indices.empty() && d.vectors.empty() && d.matrices.empty()) << spec.name << " keeps nothing";
    EXPECT_TRUE(plain.details.indices.empty() && plain.details.vectors.empty() && plain.details.matrices.empty());
  }
  for (const char* solver : {"dense", "multiscale"}) {
    const auto out = find_metric("sinkhorn").evaluate(x, y, opts({{"solver", std::string(solver)}}), {.details = true});
    const auto used = std::find_if(out.params.begin(), out.params.end(), [](const MetricParam& p) { return p.name == "solver_used"; });
    ASSERT_NE(used, out.params.end());
    EXPECT_EQ(std::get<std::string>(used->value), solver);
  }
}

/// An option that fails validation says which option it was (the CLI names its flag from it).
TEST(MetricSpec, OptionErrorsCarryTheOptionName) {
  try {
    (void)find_metric("swd").resolve({{"projections", std::int64_t{0}}});
    FAIL() << "projections = 0 accepted";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.metric(), "swd");
    EXPECT_EQ(e.option(), "projections");
    EXPECT_FALSE(e.is_unknown());
    EXPECT_EQ(std::string(e.what()), "pcdist::metrics::swd: option 'projections' " + e.reason());
  }
  try {
    (void)find_metric("cd").resolve({{"square", true}});
    FAIL() << "unknown option accepted";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.option(), "square");
    EXPECT_TRUE(e.is_unknown());
  }
}

TEST(MetricSpec, GradientsAreFilledOnlyWhenAsked) {
  const Cloud x = uniform_cloud(20, 1), y = uniform_cloud(20, 2);
  for (const auto& spec : metric_specs()) {
    const auto none = spec.evaluate(x, y);
    EXPECT_EQ(none.gradient_x.rows(), 0) << spec.name;
    EXPECT_EQ(none.gradient_y.rows(), 0) << spec.name;
    const auto only_y = spec.evaluate(x, y, {}, {.gradient_y = true});
    EXPECT_EQ(only_y.gradient_x.rows(), 0) << spec.name;
    EXPECT_EQ(only_y.gradient_y.rows(), 20) << spec.name;
    EXPECT_EQ(only_y.value, none.value) << spec.name;
  }
}

}  // namespace

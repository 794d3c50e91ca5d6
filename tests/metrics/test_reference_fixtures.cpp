/// @file test_reference_fixtures.cpp
/// Independent validation of every metric against POT 0.8.2 / scipy values stored in
/// tests/reference/fixtures/*.json (written by tests/reference/generate_fixtures.py; see the
/// schema at the top of that script and tests/reference/README.md). The fixtures are committed:
/// a missing or malformed file is a test failure, never a skip.
///
/// Tolerances (relative unless stated) and why:
///  - kExact = 1e-9 (cd, hd, emd_exact, swd on the stored directions). Each coordinate in the
///    fixture is the exact double value of a float32, so C++ and Python see the identical
///    points; both sides accumulate in double, so only summation order differs (~1e-15
///    relative). 1e-9 leaves room for blocked / OpenMP reductions but would catch a cost,
///    projection or distance computed in float (~1e-7 relative) or a wrong neighbour / pairing.
///    (Measured against main up to 2a1263c: largest deviation 1.8e-14.)
///  - kSgw = 1e-8: as kExact, but pcdist evaluates C(u, v) through power sums of the centred
///    projections (up to 4th powers) where the reference is a brute-force O(n^2) sum; the
///    expansion cancels terms of size ~|u|^4 against a result that can be ~10^3-10^4 times
///    smaller (metre-scale lidar patches), costing up to ~1e-12 relative. 1e-8 is still far
///    below any error in the formula (a wrong branch or normalisation is O(1)). (Measured: 1.8e-14.)
///  - kSinkhorn = 1e-8: POT ran to an L1 marginal error < 1e-11; pcdist runs to tolerance
///    kSinkhornTolerance = 1e-10 (L1 column marginal). Measured with POT on these pairs, the
///    relative error of <P, C> is at most ~4x the L1 marginal error (lidar_384_192, eps 0.1),
///    i.e. <= ~4e-10 here; 1e-8 gives 25x margin and is still 10^4 below the effect of a wrong
///    epsilon or cost (an eps off by 1% moves the value by > 1e-4). (pcdist run to 1e-12 agrees
///    with POT to ~3e-12, so the remaining difference is convergence, not precision.)
///  - auction EMD is not compared for equality: the header guarantees
///    value - gap_bound <= exact <= value, so the test checks exact <= value <= exact + gap_bound
///    (each side with kExact slack for summation order), and gap_bound <= relative_gap * value.
///  - Monte Carlo SWD (random directions, L = 4000): pcdist's own random directions and POT's
///    are independent estimators with the same L, so their difference has standard error
///    ~ sqrt(2) * se (se estimated by the generator from POT's per-direction values); the test
///    allows kMonteCarloSigmas = 4 of those (two-sided false-failure rate ~6e-5 per check).

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pcdist/cloud.hpp"
#include "pcdist/metrics/auction_emd.hpp"
#include "pcdist/metrics/chamfer.hpp"
#include "pcdist/metrics/emd_exact.hpp"
#include "pcdist/metrics/ground_cost.hpp"
#include "pcdist/metrics/hausdorff.hpp"
#include "pcdist/metrics/nearest_neighbors.hpp"
#include "pcdist/metrics/sinkhorn.hpp"
#include "pcdist/metrics/sliced_gromov_wasserstein.hpp"
#include "pcdist/metrics/sliced_wasserstein.hpp"
#include "pcdist/metrics/status.hpp"

namespace {

using nlohmann::json;
namespace pm = pcdist::metrics;

constexpr double kExact = 1e-9;
constexpr double kSgw = 1e-8;
constexpr double kSinkhorn = 1e-8;
constexpr double kSinkhornTolerance = 1e-10;
constexpr double kMonteCarloSigmas = 4.0;
constexpr std::uint64_t kMonteCarloSeed = 20240611;

/// Every committed fixture; the directory must hold exactly these.
constexpr std::array<const char*, 6> kPairs = {
    "uniform_256", "clustered_128", "lidar_400", "uniform_300_170", "lidar_384_192", "mixed_64",
};

const std::string kFixtureDir = PCDIST_SOURCE_DIR "/tests/reference/fixtures";

struct Fixture {
  std::string name;
  json data;
  pcdist::Cloud x, y;
  pcdist::Directions directions;
  bool equal_size() const { return x.rows() == y.rows(); }
};

pcdist::Cloud cloud_from(const json& rows, const std::string& what) {
  if (!rows.is_array() || rows.empty()) throw std::runtime_error(what + ": not a non-empty array");
  pcdist::Cloud cloud(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!rows[i].is_array() || rows[i].size() != 3)
      throw std::runtime_error(what + ": row " + std::to_string(i) + " is not 3 numbers");
    for (std::size_t k = 0; k < 3; ++k) {
      const double value = rows[i][k].get<double>();
      const auto f = static_cast<float>(value);
      // The generator promises the exact double of a float32: the cast must be lossless.
      if (static_cast<double>(f) != value)
        throw std::runtime_error(what + ": row " + std::to_string(i) + " is not a float32 value");
      cloud(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = f;
    }
  }
  return cloud;
}

/// Loads tests/reference/fixtures/<name>.json; a missing or malformed file fails the test.
std::optional<Fixture> load(const std::string& name) {
  const std::string path = kFixtureDir + "/" + name + ".json";
  std::ifstream in(path);
  if (!in) {
    ADD_FAILURE() << "reference fixture missing: " << path
                  << " (committed; regenerate with /usr/bin/python3 tests/reference/generate_fixtures.py)";
    return std::nullopt;
  }
  try {
    Fixture f;
    f.name = name;
    f.data = json::parse(in);
    if (f.data.at("schema") != "pcdist-reference-fixture/1")
      throw std::runtime_error("unexpected schema " + f.data.at("schema").dump());
    if (f.data.at("pair") != name) throw std::runtime_error("pair field is " + f.data.at("pair").dump());
    f.x = cloud_from(f.data.at("x"), "x");
    f.y = cloud_from(f.data.at("y"), "y");
    if (f.x.rows() != f.data.at("n").get<Eigen::Index>() || f.y.rows() != f.data.at("m").get<Eigen::Index>())
      throw std::runtime_error("n / m do not match the clouds");
    const json& d = f.data.at("directions");
    f.directions.resize(static_cast<Eigen::Index>(d.size()), 3);
    for (std::size_t l = 0; l < d.size(); ++l)
      for (std::size_t k = 0; k < 3; ++k)
        f.directions(static_cast<Eigen::Index>(l), static_cast<Eigen::Index>(k)) = d.at(l).at(k).get<double>();
    if (f.directions.rows() == 0) throw std::runtime_error("no directions");
    return f;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "reference fixture " << path << " is malformed: " << e.what();
    return std::nullopt;
  }
}

std::string describe(double actual, double expected) {
  std::ostringstream s;
  s << std::setprecision(17) << "pcdist " << actual << " vs reference " << expected << " (relative error "
    << std::setprecision(3) << (expected != 0.0 ? std::abs(actual - expected) / std::abs(expected) : actual)
    << ")";
  return s.str();
}

void expect_relative(double actual, double expected, double relative, const std::string& what) {
  EXPECT_LE(std::abs(actual - expected), relative * std::abs(expected)) << what << ": " << describe(actual, expected);
}

const char* search_name(pm::NeighborSearch s) {
  switch (s) {
    case pm::NeighborSearch::automatic: return "automatic";
    case pm::NeighborSearch::kd_tree: return "kd_tree";
    case pm::NeighborSearch::brute_force: return "brute_force";
    case pm::NeighborSearch::morton_blocks: return "morton_blocks";
  }
  return "?";
}

constexpr std::array<pm::NeighborSearch, 4> kSearches = {pm::NeighborSearch::automatic, pm::NeighborSearch::kd_tree,
                                                         pm::NeighborSearch::brute_force, pm::NeighborSearch::morton_blocks};

struct CostCase {
  pm::GroundCost cost;
  const char* key;
};
constexpr std::array<CostCase, 2> kCosts = {CostCase{pm::GroundCost::euclidean, "euclidean"},
                                            CostCase{pm::GroundCost::squared_euclidean, "squared_euclidean"}};

}  // namespace

TEST(ReferenceFixtures, AllCommittedAndWellFormed) {
  ASSERT_TRUE(std::filesystem::is_directory(kFixtureDir)) << "missing fixture directory " << kFixtureDir;
  std::set<std::string> on_disk;
  for (const auto& entry : std::filesystem::directory_iterator(kFixtureDir))
    if (entry.path().extension() == ".json") on_disk.insert(entry.path().stem().string());
  const std::set<std::string> expected(kPairs.begin(), kPairs.end());
  EXPECT_EQ(on_disk, expected) << "tests/reference/fixtures and kPairs disagree";
  int equal_size = 0, monte_carlo = 0;
  for (const char* name : kPairs) {
    SCOPED_TRACE(name);
    const auto f = load(name);
    if (!f) continue;
    EXPECT_EQ(f->data.at("versions").at("pot"), "0.8.2");
    EXPECT_TRUE(f->data.contains("cd") && f->data.contains("hd") && f->data.contains("sinkhorn") &&
                f->data.contains("swd"));
    // Metrics defined through a bijection are present exactly when n == m.
    EXPECT_EQ(f->data.contains("emd_exact"), f->equal_size());
    EXPECT_EQ(f->data.contains("sgw"), f->equal_size());
    equal_size += f->equal_size() ? 1 : 0;
    monte_carlo += f->data.contains("swd_monte_carlo") ? 1 : 0;
    for (Eigen::Index l = 0; l < f->directions.rows(); ++l)
      EXPECT_NEAR(f->directions.row(l).norm(), 1.0, 1e-12) << "direction " << l;
  }
  EXPECT_GE(equal_size, 3);
  EXPECT_GE(monte_carlo, 1);
}

TEST(ReferenceFixtures, Chamfer) {
  for (const char* name : kPairs) {
    SCOPED_TRACE(name);
    const auto f = load(name);
    if (!f) continue;
    for (const bool squared : {true, false}) {
      const json& ref = f->data.at("cd").at(squared ? "squared" : "plain");
      for (const auto search : kSearches) {
        const std::string what = std::string(name) + " cd " + (squared ? "squared" : "plain") + " " +
                                 search_name(search);
        pm::ChamferOptions options;
        options.squared = squared;
        options.search = search;
        const auto r = pm::chamfer(f->x, f->y, options);
        EXPECT_EQ(r.status, pm::Status::converged) << what;
        expect_relative(r.value, ref.at("value").get<double>(), kExact, what + " value");
        expect_relative(r.forward, ref.at("forward").get<double>(), kExact, what + " forward");
        expect_relative(r.backward, ref.at("backward").get<double>(), kExact, what + " backward");
      }
    }
  }
}

TEST(ReferenceFixtures, Hausdorff) {
  for (const char* name : kPairs) {
    SCOPED_TRACE(name);
    const auto f = load(name);
    if (!f) continue;
    const json& ref = f->data.at("hd");
    for (const auto search : kSearches) {
      const std::string what = std::string(name) + " hd " + search_name(search);
      pm::HausdorffOptions options;
      options.search = search;
      const auto r = pm::hausdorff(f->x, f->y, options);
      expect_relative(r.value, ref.at("value").get<double>(), kExact, what + " value");
      expect_relative(r.forward, ref.at("forward").get<double>(), kExact, what + " forward");
      expect_relative(r.backward, ref.at("backward").get<double>(), kExact, what + " backward");
      // The reported attaining pair must realise the value.
      ASSERT_GE(r.x_index, 0) << what;
      ASSERT_GE(r.y_index, 0) << what;
      ASSERT_LT(r.x_index, f->x.rows()) << what;
      ASSERT_LT(r.y_index, f->y.rows()) << what;
      const double d =
          (f->x.row(r.x_index).cast<double>() - f->y.row(r.y_index).cast<double>()).norm();
      expect_relative(d, ref.at("value").get<double>(), kExact, what + " attaining pair distance");
    }
  }
}

TEST(ReferenceFixtures, EmdExact) {
  for (const char* name : kPairs) {
    SCOPED_TRACE(name);
    const auto f = load(name);
    if (!f) continue;
    for (const auto& c : kCosts) {
      pm::EmdExactOptions options;
      options.cost = c.cost;
      options.keep_assignment = true;
      if (!f->equal_size()) {
        EXPECT_THROW(pm::emd_exact(f->x, f->y, options), std::invalid_argument) << name << " n != m";
        continue;
      }
      const std::string what = std::string(name) + " emd_exact " + c.key;
      const auto r = pm::emd_exact(f->x, f->y, options);
      EXPECT_EQ(r.status, pm::Status::converged) << what;
      expect_relative(r.value, f->data.at("emd_exact").at(c.key).get<double>(), kExact, what);
      ASSERT_EQ(r.assignment.size(), static_cast<std::size_t>(f->x.rows())) << what;
      std::vector<std::int32_t> sorted = r.assignment;
      std::sort(sorted.begin(), sorted.end());
      for (std::size_t i = 0; i < sorted.size(); ++i)
        ASSERT_EQ(sorted[i], static_cast<std::int32_t>(i)) << what << ": assignment is not a bijection";
    }
  }
}

TEST(ReferenceFixtures, AuctionEmdWithinItsGapOfExact) {
  for (const char* name : kPairs) {
    SCOPED_TRACE(name);
    const auto f = load(name);
    if (!f) continue;
    for (const auto& c : kCosts) {
      for (const double relative_gap : {1e-3, 1e-5}) {
        pm::AuctionEmdOptions options;
        options.cost = c.cost;
        options.relative_gap = relative_gap;
        options.keep_assignment = true;
        if (!f->equal_size()) {
          EXPECT_THROW(pm::auction_emd(f->x, f->y, options), std::invalid_argument) << name << " n != m";
          continue;
        }
        std::ostringstream w;
        w << name << " auction_emd " << c.key << " relative_gap " << relative_gap;
        const std::string what = w.str();
        const double exact = f->data.at("emd_exact").at(c.key).get<double>();
        const auto r = pm::auction_emd(f->x, f->y, options);
        EXPECT_EQ(r.status, pm::Status::converged) << what;
        EXPECT_GE(r.value, exact * (1.0 - kExact)) << what << ": below the optimum, " << describe(r.value, exact);
        EXPECT_LE(r.value - r.gap_bound, exact * (1.0 + kExact))
            << what << ": optimum outside [value - gap_bound, value], " << describe(r.value, exact)
            << ", gap_bound " << r.gap_bound;
        EXPECT_GE(r.gap_bound, 0.0) << what;
        EXPECT_LE(r.gap_bound, relative_gap * r.value * (1.0 + 1e-12)) << what << ": gap_bound " << r.gap_bound;
        // The reported value is the mean cost of the reported bijection.
        ASSERT_EQ(r.assignment.size(), static_cast<std::size_t>(f->x.rows())) << what;
        std::vector<bool> used(static_cast<std::size_t>(f->y.rows()), false);
        double sum = 0.0;
        for (Eigen::Index i = 0; i < f->x.rows(); ++i) {
          const std::int32_t j = r.assignment[static_cast<std::size_t>(i)];
          ASSERT_GE(j, 0) << what;
          ASSERT_LT(j, f->y.rows()) << what;
          ASSERT_FALSE(used[static_cast<std::size_t>(j)]) << what << ": not a bijection (" << j << " twice)";
          used[static_cast<std::size_t>(j)] = true;
          const double d2 = (f->x.row(i).cast<double>() - f->y.row(j).cast<double>()).squaredNorm();
          sum += c.cost == pm::GroundCost::euclidean ? std::sqrt(d2) : d2;
        }
        expect_relative(r.value, sum / static_cast<double>(f->x.rows()), kExact, what + " value vs its assignment");
      }
    }
  }
}

TEST(ReferenceFixtures, Sinkhorn) {
  for (const char* name : kPairs) {
    SCOPED_TRACE(name);
    const auto f = load(name);
    if (!f) continue;
    const json& cases = f->data.at("sinkhorn");
    ASSERT_FALSE(cases.empty());
    for (const json& c : cases) {
      const double eps = c.at("epsilon").get<double>();
      const double expected = c.at("value").get<double>();
      for (const bool scaling : {true, false}) {
        std::ostringstream w;
        w << name << " sinkhorn eps " << eps << (scaling ? " with" : " without") << " eps scaling";
        const std::string what = w.str();
        pm::SinkhornOptions options;
        options.epsilon = eps;  // absolute; the C++ default (relative to extent^2) differs from POT's reg
        options.epsilon_scaling = scaling;
        options.tolerance = kSinkhornTolerance;
        options.max_iterations = 200000;
        const auto r = pm::sinkhorn(f->x, f->y, options);
        EXPECT_EQ(r.status, pm::Status::converged) << what << " after " << r.iterations << " iterations";
        EXPECT_EQ(r.epsilon, eps) << what;
        EXPECT_LE(r.marginal_error, kSinkhornTolerance) << what;
        expect_relative(r.value, expected, kSinkhorn, what);
      }
    }
  }
}

TEST(ReferenceFixtures, SlicedWassersteinOnStoredDirections) {
  for (const char* name : kPairs) {
    SCOPED_TRACE(name);
    const auto f = load(name);
    if (!f) continue;
    for (const int p : {1, 2}) {
      const std::string what = std::string(name) + " swd p=" + std::to_string(p);
      pm::SlicedWassersteinOptions options;
      options.p = p;
      options.directions = f->directions;
      const auto r = pm::sliced_wasserstein(f->x, f->y, options);
      EXPECT_EQ(r.iterations, f->directions.rows()) << what;
      expect_relative(r.value, f->data.at("swd").at(p == 1 ? "p1" : "p2").get<double>(), kExact, what);
    }
  }
}

TEST(ReferenceFixtures, SlicedWassersteinRandomDirectionsMonteCarlo) {
  int checked = 0;
  for (const char* name : kPairs) {
    SCOPED_TRACE(name);
    const auto f = load(name);
    if (!f || !f->data.contains("swd_monte_carlo")) continue;
    const json& mc = f->data.at("swd_monte_carlo");
    for (const int p : {1, 2}) {
      const json& ref = mc.at(p == 1 ? "p1" : "p2");
      pm::SlicedWassersteinOptions options;
      options.p = p;
      options.projections = mc.at("projections").get<int>();
      options.seed = kMonteCarloSeed;
      const auto r = pm::sliced_wasserstein(f->x, f->y, options);
      const double expected = ref.at("value").get<double>();
      const double allowed = kMonteCarloSigmas * std::sqrt(2.0) * ref.at("standard_error").get<double>();
      EXPECT_LE(std::abs(r.value - expected), allowed)
          << name << " swd p=" << p << " L=" << options.projections << " random directions: "
          << describe(r.value, expected) << ", allowed " << allowed << " (" << kMonteCarloSigmas
          << " standard errors of the difference)";
      ++checked;
    }
  }
  EXPECT_GE(checked, 2);
}

TEST(ReferenceFixtures, SlicedGromovWasserstein) {
  for (const char* name : kPairs) {
    SCOPED_TRACE(name);
    const auto f = load(name);
    if (!f) continue;
    pm::SlicedGromovWassersteinOptions options;
    options.directions = f->directions;
    if (!f->equal_size()) {
      EXPECT_THROW(pm::sliced_gromov_wasserstein(f->x, f->y, options), std::invalid_argument) << name << " n != m";
      continue;
    }
    const auto r = pm::sliced_gromov_wasserstein(f->x, f->y, options);
    EXPECT_EQ(r.iterations, f->directions.rows()) << name;
    expect_relative(r.value, f->data.at("sgw").get<double>(), kSgw, std::string(name) + " sgw");
  }
}

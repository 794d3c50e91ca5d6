/// @file test_assignment_at_size.cpp
/// Independent validation at size: emd_exact (cold and warm start), auction_emd and the
/// float Sinkhorn kernel at its default settings against scipy / POT values for n = 1024, 2048, 4096
/// (uniform, clustered, simulated lidar patch). Fixtures: tests/reference/fixtures/assignment_at_size/
/// <pair>.f32 (X then Y, float32 little-endian) and <pair>.json, written by
/// tests/reference/generate_assignment_fixtures.py (schema at its top; tests/reference/README.md).
/// They are committed: a missing, truncated or altered file is a test failure, never a skip.
///
/// Tolerances and why (measured values in tests/reference/README.md):
///  - kExact = 1e-9 relative (emd_exact, cold and warm): the C++ reads the very float32 coordinates
///    scipy used and both compute costs in double; an optimal value is unique even where optimal
///    assignments tie, so only rounding and summation order differ (~1e-15). A suboptimal
///    assignment at these sizes costs >= ~1e-7 relative (one wrongly swapped pair among 4096).
///  - auction_emd is approximate by contract: exact <= value <= exact + gap_bound, each side with
///    kExact slack, and gap_bound <= relative_gap * value.
///  - Sinkhorn defaults (float kernel, tolerance 1e-5 L1): kSinkhornDefault = 2e-4 relative; at
///    tolerance 1e-7 (still the float kernel) kSinkhornTight = 1e-5; why at the constants. uniform_1024 and clustered_1024 only.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pcdist/cloud.hpp"
#include "pcdist/metrics/auction_emd.hpp"
#include "pcdist/metrics/emd_exact.hpp"
#include "pcdist/metrics/ground_cost.hpp"
#include "pcdist/metrics/sinkhorn.hpp"
#include "pcdist/metrics/status.hpp"

namespace {

using nlohmann::json;
namespace pm = pcdist::metrics;

constexpr double kExact = 1e-9;
/// Sinkhorn at the defaults stops at an L1 column marginal error <= 1e-5 (rows exact); the value's error
/// follows the marginal error, but not tightly: measured against POT (converged to < 1e-11) on the 1024
/// pairs, |value - POT| / POT = 0.45 x (uniform) to 4.9 x (clustered) the marginal error reached at
/// tolerance 1e-5 (4.4e-6, 4.9e-5), and 1.7 x to 19 x at tolerance 1e-7 (1.7e-7, 1.9e-6): the clustered
/// pair converges slowly (POT needed 10k iterations, uniform 1.7k), so a small marginal error leaves more
/// value error. Tolerances: kSinkhornDefault = 2e-4 (4x the worst measured), kSinkhornTight = 1e-5 (5x).
/// Both are far below what a wrong eps does: the float path run at 1.01 x eps (tried locally) is off by 2.8e-3.
constexpr double kSinkhornDefault = 2e-4;
constexpr double kSinkhornTight = 1e-5;

constexpr std::array<const char*, 9> kPairs = {
    "uniform_1024", "clustered_1024", "lidar_1024", "uniform_2048", "clustered_2048",
    "lidar_2048",   "uniform_4096",   "clustered_4096", "lidar_4096",
};
/// Cold-start JV at n = 4096 costs ~5-30 s per pair and cost (Release, measured on the 2-core dev box):
/// those run as the separate instantiation Large/AssignmentAtSizeCold.* so a quick run can leave them out.
constexpr std::array<const char*, 6> kUpTo2048 = {"uniform_1024", "clustered_1024", "lidar_1024",
                                                  "uniform_2048", "clustered_2048", "lidar_2048"};
constexpr std::array<const char*, 3> kLarge = {"uniform_4096", "clustered_4096", "lidar_4096"};
/// POT's log-domain Sinkhorn is the expensive oracle (~0.2 s per iteration at n = 1024 on the dev box):
/// references exist for these pairs only (lidar_1024 had not converged after > 10 CPU-minutes).
constexpr std::array<const char*, 2> kSinkhornPairList = {"uniform_1024", "clustered_1024"};
const std::set<std::string> kSinkhornPairs(kSinkhornPairList.begin(), kSinkhornPairList.end());

const std::string kDir = PCDIST_SOURCE_DIR "/tests/reference/fixtures/assignment_at_size";

std::uint32_t crc32(const std::vector<char>& bytes) {
  std::uint32_t table[256];
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  std::uint32_t c = 0xFFFFFFFFU;
  for (const char b : bytes) c = table[(c ^ static_cast<std::uint8_t>(b)) & 0xFFU] ^ (c >> 8);
  return c ^ 0xFFFFFFFFU;
}

struct Fixture {
  std::string name;
  json data;
  pcdist::Cloud x, y;
  Eigen::Index n() const { return x.rows(); }
};

/// Loads <name>.json and its .f32 points; a missing or malformed file fails the test.
std::optional<Fixture> load(const std::string& name) {
  static_assert(std::endian::native == std::endian::little, "the .f32 fixtures are little-endian");
  const std::string path = kDir + "/" + name + ".json";
  try {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("missing (committed; regenerate with /usr/bin/python3 "
                                      "tests/reference/generate_assignment_fixtures.py)");
    Fixture f;
    f.name = name;
    f.data = json::parse(in);
    if (f.data.at("schema") != "pcdist-assignment-fixture/1")
      throw std::runtime_error("unexpected schema " + f.data.at("schema").dump());
    if (f.data.at("pair") != name) throw std::runtime_error("pair field is " + f.data.at("pair").dump());
    const auto n = f.data.at("n").get<Eigen::Index>();
    const json& points = f.data.at("points");
    std::ifstream raw(kDir + "/" + points.at("file").get<std::string>(), std::ios::binary);
    if (!raw) throw std::runtime_error("missing points file " + points.at("file").dump());
    const std::vector<char> bytes((std::istreambuf_iterator<char>(raw)), std::istreambuf_iterator<char>());
    if (bytes.size() != static_cast<std::size_t>(24 * n) || points.at("bytes").get<std::size_t>() != bytes.size())
      throw std::runtime_error("points file has " + std::to_string(bytes.size()) + " bytes, expected 24 n");
    if (crc32(bytes) != points.at("crc32").get<std::uint32_t>())
      throw std::runtime_error("points file crc32 differs from the generator's: not the oracle's points");
    f.x.resize(n, 3);
    f.y.resize(n, 3);
    std::memcpy(f.x.data(), bytes.data(), static_cast<std::size_t>(12 * n));
    std::memcpy(f.y.data(), bytes.data() + 12 * n, static_cast<std::size_t>(12 * n));
    return f;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "assignment fixture " << path << ": " << e.what();
    return std::nullopt;
  }
}

std::string describe(double actual, double expected) {
  std::ostringstream s;
  s << std::setprecision(17) << "pcdist " << actual << " vs reference " << expected << " (relative error "
    << std::setprecision(3) << std::abs(actual - expected) / std::abs(expected) << ")";
  return s.str();
}

struct CostCase {
  pm::GroundCost cost;
  const char* key;
};
constexpr std::array<CostCase, 2> kCosts = {CostCase{pm::GroundCost::euclidean, "euclidean"},
                                            CostCase{pm::GroundCost::squared_euclidean, "squared_euclidean"}};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// (1/n) sum_i c(x_i, y_phi(i)) after checking that phi is a bijection.
double assignment_cost(const Fixture& f, const std::vector<std::int32_t>& phi, pm::GroundCost cost,
                       const std::string& what) {
  EXPECT_EQ(phi.size(), static_cast<std::size_t>(f.n())) << what;
  if (phi.size() != static_cast<std::size_t>(f.n())) return std::nan("");
  std::vector<bool> used(phi.size(), false);
  double sum = 0.0;
  for (Eigen::Index i = 0; i < f.n(); ++i) {
    const std::int32_t j = phi[static_cast<std::size_t>(i)];
    const bool ok = j >= 0 && j < f.n() && !used[static_cast<std::size_t>(j)];
    EXPECT_TRUE(ok) << what << ": not a bijection at row " << i;
    if (!ok) return std::nan("");
    used[static_cast<std::size_t>(j)] = true;
    const double d2 = (f.x.row(i).cast<double>() - f.y.row(j).cast<double>()).squaredNorm();
    sum += cost == pm::GroundCost::euclidean ? std::sqrt(d2) : d2;
  }
  return sum / static_cast<double>(f.n());
}

class AssignmentAtSize : public ::testing::TestWithParam<const char*> {};
class AssignmentAtSizeCold : public ::testing::TestWithParam<const char*> {};
/// The pairs with a POT Sinkhorn reference (kSinkhornPairList): no instance skips.
class AssignmentAtSizeSinkhorn : public ::testing::TestWithParam<const char*> {};

void check_emd_exact(const Fixture& f, bool warm) {
  for (const auto& c : kCosts) {
    const std::string what = f.name + " emd_exact " + c.key + (warm ? " warm" : " cold") + " start";
    pm::EmdExactOptions options;
    options.cost = c.cost;
    options.warm_start = warm;
    options.keep_assignment = true;
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = pm::emd_exact(f.x, f.y, options);
    const double secs = seconds_since(t0);
    const double expected = f.data.at("emd_exact").at(c.key).at("value").get<double>();
    EXPECT_EQ(r.status, pm::Status::converged) << what;
    EXPECT_LE(std::abs(r.value - expected), kExact * expected) << what << ": " << describe(r.value, expected);
    const double own = assignment_cost(f, r.assignment, c.cost, what);
    EXPECT_LE(std::abs(r.value - own), kExact * expected) << what << ": value vs its assignment " << describe(r.value, own);
    std::cout << "[ measure  ] " << what << ": rel. error " << std::setprecision(3)
              << std::abs(r.value - expected) / expected << ", " << r.iterations << " augmenting paths, "
              << std::setprecision(3) << secs << " s\n";
  }
}

}  // namespace

TEST(AssignmentAtSizeFixtures, AllCommittedAndWellFormed) {
  ASSERT_TRUE(std::filesystem::is_directory(kDir)) << "missing fixture directory " << kDir;
  std::set<std::string> on_disk, expected;
  for (const auto& entry : std::filesystem::directory_iterator(kDir)) on_disk.insert(entry.path().filename().string());
  for (const char* name : kPairs) {
    expected.insert(std::string(name) + ".json");
    expected.insert(std::string(name) + ".f32");
  }
  EXPECT_EQ(on_disk, expected) << kDir << " and kPairs disagree";
  for (const char* name : kPairs) {
    SCOPED_TRACE(name);
    const auto f = load(name);
    if (!f) continue;
    EXPECT_EQ(f->data.at("versions").at("pot"), "0.8.2");
    for (const auto& c : kCosts) {
      const json& e = f->data.at("emd_exact").at(c.key);
      // the generator's own cross-checks (asserted there): POT's network simplex agrees and its duals
      // certify scipy's assignment to within a rounding-level gap
      EXPECT_LE(e.at("pot_relative_difference").get<double>(), 1e-12);
      EXPECT_LE(e.at("certified_gap").get<double>(), 1e-10 * e.at("value").get<double>()) << c.key;
    }
    EXPECT_EQ(f->data.at("sinkhorn").is_object(), kSinkhornPairs.count(name) == 1) << "POT Sinkhorn reference";
    if (kSinkhornPairs.count(name) == 1 && f->data.at("sinkhorn").is_object()) {
      EXPECT_LT(f->data.at("sinkhorn").at("marginal_error_l1").get<double>(), 1e-11);
    }
  }
}

TEST_P(AssignmentAtSizeCold, EmdExactColdStart) {
  const auto f = load(GetParam());
  if (f) check_emd_exact(*f, false);
}

TEST_P(AssignmentAtSize, EmdExactWarmStart) {
  const auto f = load(GetParam());
  if (f) check_emd_exact(*f, true);
}

TEST_P(AssignmentAtSize, AuctionDefaultWithinGap) {
  const auto f = load(GetParam());
  if (!f) return;
  for (const auto& c : kCosts) {
    const std::string what = f->name + " auction_emd " + c.key + " default options";
    pm::AuctionEmdOptions options;
    options.cost = c.cost;
    options.keep_assignment = true;
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = pm::auction_emd(f->x, f->y, options);
    const double secs = seconds_since(t0);
    const double exact = f->data.at("emd_exact").at(c.key).at("value").get<double>();
    EXPECT_EQ(r.status, pm::Status::converged) << what;
    EXPECT_GE(r.value, exact * (1.0 - kExact)) << what << ": below the optimum, " << describe(r.value, exact);
    EXPECT_LE(r.value, (exact + r.gap_bound) * (1.0 + kExact))
        << what << ": optimum outside [value - gap_bound, value], " << describe(r.value, exact) << ", gap_bound "
        << r.gap_bound;
    EXPECT_GE(r.gap_bound, 0.0) << what;
    EXPECT_LE(r.gap_bound, options.relative_gap * r.value * (1.0 + 1e-12)) << what << ": gap_bound " << r.gap_bound;
    const double own = assignment_cost(*f, r.assignment, c.cost, what);
    EXPECT_LE(std::abs(r.value - own), kExact * exact) << what << ": value vs its assignment " << describe(r.value, own);
    std::cout << "[ measure  ] " << what << ": (value - exact) / exact " << std::setprecision(3)
              << (r.value - exact) / exact << ", gap_bound / value " << r.gap_bound / r.value << ", " << secs
              << " s\n";
  }
}

TEST_P(AssignmentAtSizeSinkhorn, FloatKernelAtTheFixtureEpsilon) {
  const auto f = load(GetParam());
  if (!f) return;
  const json& ref = f->data.at("sinkhorn");
  ASSERT_TRUE(ref.is_object()) << f->name << ": listed in kSinkhornPairList but has no POT Sinkhorn reference";
  // The reference was made (generate_assignment_fixtures.py) at eps = 1e-3 x the squared bbox diagonal,
  // the metric's default then; that eps is recorded in the fixture and passed here as an absolute
  // epsilon, with the default tolerance 1e-5: metrics/src/sinkhorn.cpp runs it on the float kernel.
  const pm::SinkhornOptions defaults;
  ASSERT_EQ(defaults.tolerance, 1e-5);
  ASSERT_EQ(ref.at("relative_epsilon").get<double>(), 1e-3);
  const double expected = ref.at("value").get<double>();
  for (const double tolerance : {1e-5, 1e-7}) {  // the default, and the tightest the float kernel runs at
    pm::SinkhornOptions options;
    options.epsilon = ref.at("epsilon").get<double>();
    options.tolerance = tolerance;
    std::ostringstream w;
    w << f->name << " sinkhorn at eps 1e-3 x diagonal^2" << (tolerance == defaults.tolerance ? "" : ", tolerance 1e-7");
    const std::string what = w.str();
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = pm::sinkhorn(f->x, f->y, options);
    const double secs = seconds_since(t0);
    EXPECT_EQ(r.status, pm::Status::converged) << what << " after " << r.iterations << " iterations";
    EXPECT_EQ(r.epsilon, options.epsilon) << what;
    EXPECT_LE(r.marginal_error, tolerance) << what;
    const double allowed = tolerance == defaults.tolerance ? kSinkhornDefault : kSinkhornTight;
    EXPECT_LE(std::abs(r.value - expected), allowed * expected) << what << ": " << describe(r.value, expected);
    std::cout << "[ measure  ] " << what << ": rel. error " << std::setprecision(3)
              << std::abs(r.value - expected) / expected << ", marginal error " << r.marginal_error << ", "
              << r.iterations << " iterations, " << secs << " s\n";
  }
}

namespace {
std::string pair_name(const ::testing::TestParamInfo<const char*>& p) { return std::string(p.param); }
}  // namespace

INSTANTIATE_TEST_SUITE_P(Pairs, AssignmentAtSize, ::testing::ValuesIn(kPairs), pair_name);
INSTANTIATE_TEST_SUITE_P(Pairs, AssignmentAtSizeCold, ::testing::ValuesIn(kUpTo2048), pair_name);
INSTANTIATE_TEST_SUITE_P(Large, AssignmentAtSizeCold, ::testing::ValuesIn(kLarge), pair_name);
INSTANTIATE_TEST_SUITE_P(Pairs, AssignmentAtSizeSinkhorn, ::testing::ValuesIn(kSinkhornPairList), pair_name);

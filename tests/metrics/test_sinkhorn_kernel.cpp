// Tests for the private streaming kernel of Sinkhorn (metrics/src/sinkhorn_kernel.hpp) against
// std::exp2 and direct long-double sums: the vectorised exponential, the lane-wise sum, and the
// one-pass log-sum-exp's contract (exact under a valid bound, -infinity under a loose one).

#include "../../metrics/src/sinkhorn_kernel.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace {

using namespace pcdist::metrics::detail;

TEST(SinkhornKernel, Exp2FloatIsWithinAFewUlpsAndClampsAtMinus120) {
  double worst = 0.0;
  for (int i = 0; i <= 200000; ++i) {
    const float t = -120.0f + 121.0f * static_cast<float>(i) / 200000.0f;  // [-120, 1]
    const double exact = std::exp2(static_cast<double>(t));
    worst = std::max(worst, std::abs(static_cast<double>(exp2_nonpositive(t)) / exact - 1.0));
  }
  EXPECT_LT(worst, 3.0 * std::numeric_limits<float>::epsilon());
  EXPECT_EQ(exp2_nonpositive(-500.0f), std::exp2(-120.0f));  // clamped, still a normal number
  EXPECT_EQ(exp2_nonpositive(0.0f), 1.0f);
}

TEST(SinkhornKernel, Exp2DoubleIsAccurateDownToItsClamp) {
  double worst = 0.0;
  for (int i = 0; i <= 100000; ++i) {
    const double t = -1000.0 * static_cast<double>(i) / 100000.0;
    worst = std::max(worst, std::abs(exp2_nonpositive(t) / std::exp2(t) - 1.0));
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(SinkhornKernel, LaneSumMatchesSerialSumForAnySize) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (const long size : {0L, 1L, 15L, 16L, 17L, 511L, 512L, 1037L, 4096L}) {
    std::vector<float> v(static_cast<std::size_t>(size));
    long double exact = 0.0L;
    for (float& x : v) {
      x = u(rng);
      exact += x;
    }
    const double got = lane_sum<float>(size, [&](long k) { return v[static_cast<std::size_t>(k)]; });
    EXPECT_NEAR(got, static_cast<double>(exact), 1e-6 * static_cast<double>(exact) + 1e-12) << size;
  }
}

// A row seen from p against 1037 column points with random offsets: the two-pass and one-pass
// log2-sum-exp2 against the long-double value.
struct RowCase {
  std::vector<float> x, y, z, col;
  Row<float> row{};
  long double exact = 0.0L;
};

RowCase make_case(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> coord(-0.5f, 0.5f), offset(-30.0f, 30.0f);
  RowCase c;
  const long m = 1037;
  for (long k = 0; k < m; ++k) {
    c.x.push_back(coord(rng));
    c.y.push_back(coord(rng));
    c.z.push_back(coord(rng));
    c.col.push_back(offset(rng));
  }
  c.row = {coord(rng), coord(rng), coord(rng), 400.0f};  // l = log2(e) / eps, eps' ~ 3.6e-3
  long double mx = -std::numeric_limits<long double>::infinity();
  std::vector<long double> s(static_cast<std::size_t>(m));
  for (long k = 0; k < m; ++k) {
    const long double dx = c.row.x - c.x[k], dy = c.row.y - c.y[k], dz = c.row.z - c.z[k];
    s[k] = c.col[k] - c.row.l * (dx * dx + dy * dy + dz * dz);
    mx = std::max(mx, s[k]);
  }
  long double sum = 0.0L;
  for (const long double v : s) sum += std::exp2(v - mx);
  c.exact = mx + std::log2(sum);
  return c;
}

TEST(SinkhornKernel, OnePassEqualsTwoPassUnderAValidBoundAndRefusesALooseOne) {
  for (std::uint32_t seed = 0; seed < 5; ++seed) {
    RowCase c = make_case(seed);
    const Columns<float> q{{c.x.data(), c.y.data(), c.z.data(), static_cast<long>(c.x.size())}, c.col.data()};
    std::vector<float> buf(c.x.size());
    const auto exact = static_cast<double>(c.exact);
    EXPECT_NEAR(log2_sum_exp2(c.row, q, buf.data()), exact, 1e-4) << seed;
    for (const double slack : {0.0, 5.0, 40.0}) {  // the bound may exceed the result by up to 2 x 28
      EXPECT_NEAR(log2_sum_exp2_below(c.row, q, static_cast<float>(exact + slack)), exact, 1e-4) << seed;
    }
    EXPECT_EQ(log2_sum_exp2_below(c.row, q, static_cast<float>(exact + 80.0)),
              -std::numeric_limits<double>::infinity()) << seed;
  }
}

}  // namespace

// Tests for the auction's bid kernels (metrics/src/auction_bid_scan.hpp) against a sort of every value:
// the vector kernel (whatever lanes this build has) and the scalar one return the best slot, the best
// and the second best value of c(q, y_j) + p_j, ties to the lowest slot. Small integer coordinates
// make many ties and keep every difference and square exact, so the oracle's values are bit for bit
// those of the kernels.

#include "../../metrics/src/auction_bid_scan.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>
#include <vector>

namespace {

using pcdist::metrics::auction::Bid;
using pcdist::metrics::auction::merge_bid;
using pcdist::metrics::auction::scan_run;
using pcdist::metrics::auction::scan_scalar;

template <typename T>
struct Objects {
  std::vector<T> x, y, z, p;
};

/// `count` slots, the last `padding` of them padding (price +inf), coordinates in [-3, 3], prices in [0, 2].
template <typename T>
Objects<T> make_objects(std::int32_t count, std::int32_t padding, std::mt19937& rng) {
  std::uniform_int_distribution<int> coord(-3, 3), price(0, 2);
  Objects<T> o;
  for (std::int32_t j = 0; j < count; ++j) {
    o.x.push_back(static_cast<T>(coord(rng)));
    o.y.push_back(static_cast<T>(coord(rng)));
    o.z.push_back(static_cast<T>(coord(rng)));
    o.p.push_back(j < count - padding ? static_cast<T>(price(rng)) : std::numeric_limits<T>::infinity());
  }
  return o;
}

/// The bid by sorting (value, slot) pairs: the first pair, and the value of the second.
template <typename T, bool Squared>
Bid<T> sorted_bid(const Objects<T>& o, std::int32_t begin, std::int32_t end, T qx, T qy, T qz) {
  std::vector<std::pair<T, std::int32_t>> v;
  for (std::int32_t j = begin; j < end; ++j) {
    const auto s = static_cast<std::size_t>(j);
    const T dx = o.x[s] - qx, dy = o.y[s] - qy, dz = o.z[s] - qz;
    const T d2 = dx * dx + dy * dy + dz * dz;  // exact: small integers
    v.emplace_back((Squared ? d2 : std::sqrt(d2)) + o.p[s], j);
  }
  std::sort(v.begin(), v.end());
  return {v[0].second, v[0].first, v.size() > 1 ? v[1].first : std::numeric_limits<T>::infinity()};
}

template <typename T, bool Squared>
void expect_kernels_match_sorting() {
  std::mt19937 rng(20261223);
  std::uniform_int_distribution<int> coord(-4, 4);
  for (const std::int32_t count : {32, 64, 96, 160, 1024}) {
    for (const std::int32_t padding : {0, 5, 31}) {
      const Objects<T> o = make_objects<T>(count, padding, rng);
      for (int query = 0; query < 20; ++query) {
        const T qx = static_cast<T>(coord(rng)), qy = static_cast<T>(coord(rng)), qz = static_cast<T>(coord(rng));
        const Bid<T> want = sorted_bid<T, Squared>(o, 0, count, qx, qy, qz);
        for (const bool scalar : {false, true}) {
          const Bid<T> got = scan_run<T, Squared>(o.x.data(), o.y.data(), o.z.data(), o.p.data(), count, qx, qy, qz, scalar);
          ASSERT_EQ(got.j, want.j) << "count " << count << " scalar " << scalar;
          ASSERT_EQ(got.w1, want.w1);
          ASSERT_EQ(got.w2, want.w2);
        }
        // chunks of 16 merged from the last to the first: a tie still goes to the lowest slot
        Bid<T> merged{-1, std::numeric_limits<T>::infinity(), std::numeric_limits<T>::infinity()};
        for (std::int32_t b = count - 16; b >= 0; b -= 16) {
          const auto s = static_cast<std::size_t>(b);
          Bid<T> chunk = scan_run<T, Squared>(o.x.data() + s, o.y.data() + s, o.z.data() + s, o.p.data() + s, 16, qx, qy, qz, false);
          chunk.j += b;
          EXPECT_EQ(chunk.j, (sorted_bid<T, Squared>(o, b, b + 16, qx, qy, qz).j));
          merge_bid(merged, chunk);
        }
        ASSERT_EQ(merged.j, want.j);
        ASSERT_EQ(merged.w1, want.w1);
        ASSERT_EQ(merged.w2, want.w2);
      }
    }
  }
}

TEST(AuctionBidScan, FloatEuclideanMatchesSorting) { expect_kernels_match_sorting<float, false>(); }
TEST(AuctionBidScan, FloatSquaredMatchesSorting) { expect_kernels_match_sorting<float, true>(); }
TEST(AuctionBidScan, DoubleEuclideanMatchesSorting) { expect_kernels_match_sorting<double, false>(); }
TEST(AuctionBidScan, DoubleSquaredMatchesSorting) { expect_kernels_match_sorting<double, true>(); }

TEST(AuctionBidScan, ScalarKernelOnOneObjectHasNoSecondBest) {
  const float x[] = {1.0f}, y[] = {2.0f}, z[] = {2.0f}, p[] = {0.5f};
  const Bid<float> b = scan_scalar<float, false>(x, y, z, p, 1, 0.0f, 0.0f, 0.0f);
  EXPECT_EQ(b.j, 0);
  EXPECT_EQ(b.w1, 3.5f);
  EXPECT_EQ(b.w2, std::numeric_limits<float>::infinity());
}

}  // namespace

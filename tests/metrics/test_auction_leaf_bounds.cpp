// Tests for the auction's leaf and block bounds (metrics/src/auction_leaf_bounds.hpp) against brute
// force: every object's value c(q, y) + p is at least its leaf's bound, candidates() lists exactly the
// leaves whose (brute-force) bound is at most the cut, in increasing order, and the minimum prices
// follow raised prices as a full recomputation does.

#include "../../metrics/src/auction_leaf_bounds.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace {

using pcdist::metrics::auction::LeafBounds;

/// Objects in leaves of `per_leaf` slots along a random walk (compact leaves, as the kd-tree's), with
/// random prices; 37 leaves: three blocks, the last one partial.
struct Layout {
  std::vector<float> x, y, z, price;
  LeafBounds<float, false> bounds;
  std::int32_t per_leaf = 20, leaves = 37;

  explicit Layout(std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<float> step(0.0f, 0.3f);
    std::uniform_real_distribution<float> unit(0.0f, 2.0f);
    float p[3] = {0.0f, 0.0f, 0.0f};
    for (std::int32_t l = 0; l < leaves; ++l) {
      float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
      for (std::int32_t k = 0; k < per_leaf; ++k) {
        for (float& c : p) c += step(rng);
        x.push_back(p[0]);
        y.push_back(p[1]);
        z.push_back(p[2]);
        price.push_back(unit(rng));
        for (int a = 0; a < 3; ++a) {
          lo[a] = std::min(lo[a], p[a]);
          hi[a] = std::max(hi[a], p[a]);
        }
      }
      bounds.add_leaf(l * per_leaf, (l + 1) * per_leaf, lo, hi);
    }
    bounds.finish(x.size());
    bounds.refresh(price);
  }

  float value(std::size_t s, const float* q) const {
    const float dx = x[s] - q[0], dy = y[s] - q[1], dz = z[s] - q[2];
    return std::sqrt(dx * dx + dy * dy + dz * dz) + price[s];
  }
  /// The smallest value over a leaf (an upper bound on nothing; the bound must stay below it).
  float leaf_minimum_value(std::size_t l, const float* q) const {
    float m = 1e30f;
    for (std::int32_t s = bounds.begin(l); s < bounds.end(l); ++s) m = std::min(m, value(static_cast<std::size_t>(s), q));
    return m;
  }
};

TEST(AuctionLeafBounds, CandidatesAreTheLeavesWhoseBoundIsBelowTheCutInOrder) {
  Layout layout(5);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<float> where(-3.0f, 3.0f);
  int listed_count = 0, pruned_count = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const float q[3] = {where(rng), where(rng), where(rng)};
    const float cut = 1.0f + 0.05f * static_cast<float>(trial % 60);
    const std::size_t skip = static_cast<std::size_t>(trial) % layout.bounds.leaf_count();
    const auto& got = layout.bounds.candidates(q[0], q[1], q[2], cut, skip);
    for (std::size_t k = 1; k < got.size(); ++k) {
      ASSERT_TRUE(got[k - 1].bound < got[k].bound || (got[k - 1].bound == got[k].bound && got[k - 1].leaf < got[k].leaf));
    }
    // every leaf that may hold a value <= cut is a candidate (skip aside): the pruning is exact
    for (std::size_t l = 0; l < layout.bounds.leaf_count(); ++l) {
      const bool listed = std::any_of(got.begin(), got.end(), [&](const auto& c) { return c.leaf == static_cast<std::int32_t>(l); });
      if (l == skip) {
        EXPECT_FALSE(listed);
        continue;
      }
      if (layout.leaf_minimum_value(l, q) <= cut) {
        EXPECT_TRUE(listed) << "trial " << trial << " leaf " << l;
      }
      (listed ? listed_count : pruned_count) += 1;
    }
    // and each bound is a true lower bound of its leaf's values
    for (const auto& c : got) {
      EXPECT_LE(c.bound, cut);
      EXPECT_LE(c.bound, layout.leaf_minimum_value(static_cast<std::size_t>(c.leaf), q));
    }
  }
  // the cuts prune some leaves and keep others (the test sees both cases)
  EXPECT_GT(listed_count, 500);
  EXPECT_GT(pruned_count, 500);
}

TEST(AuctionLeafBounds, RaisedPricesKeepTheMinimaOfAFullRecomputation) {
  Layout layout(6);
  Layout fresh(6);  // the same layout, refreshed from scratch after every raise
  std::mt19937_64 rng(10);
  std::uniform_int_distribution<std::size_t> slot(0, layout.price.size() - 1);
  std::uniform_real_distribution<float> rise(0.0f, 0.5f), where(-3.0f, 3.0f);
  for (int trial = 0; trial < 2000; ++trial) {
    const std::size_t s = slot(rng);
    const float old_price = layout.price[s];
    layout.price[s] += rise(rng);
    layout.bounds.raised(static_cast<std::int32_t>(s), old_price, layout.price);
    fresh.price = layout.price;
    fresh.bounds.refresh(fresh.price);
    const float q[3] = {where(rng), where(rng), where(rng)};
    const auto& a = layout.bounds.candidates(q[0], q[1], q[2], 2.5f, 0);
    const auto& b = fresh.bounds.candidates(q[0], q[1], q[2], 2.5f, 0);
    ASSERT_EQ(a.size(), b.size()) << "trial " << trial;
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k].leaf, b[k].leaf);
      EXPECT_EQ(a[k].bound, b[k].bound);
    }
  }
}

TEST(AuctionLeafBounds, LikelyBestLeafHoldsALowBound) {
  Layout layout(7);
  const float q[3] = {layout.x[333], layout.y[333], layout.z[333]};  // an object of leaf 16
  const std::size_t l = layout.bounds.likely_best_leaf(q[0], q[1], q[2]);
  ASSERT_LT(l, layout.bounds.leaf_count());
  // its leaf holds the query, so its bound is at most the smallest price of that leaf
  const auto& all = layout.bounds.candidates(q[0], q[1], q[2], 1e30f, layout.bounds.leaf_count() + 1);
  ASSERT_EQ(all.size(), layout.bounds.leaf_count());  // an infinite cut lists every leaf, no padding
  const auto it = std::find_if(all.begin(), all.end(), [&](const auto& c) { return c.leaf == static_cast<std::int32_t>(l); });
  ASSERT_NE(it, all.end());
  float block_best = 1e30f;  // the lowest leaf bound within l's block
  for (const auto& c : all) {
    if (static_cast<std::size_t>(c.leaf) / 16 == l / 16) block_best = std::min(block_best, c.bound);
  }
  EXPECT_EQ(it->bound, block_best);
}

}  // namespace

// Tests for the auction's chunk, leaf and block bounds (metrics/src/auction_leaf_bounds.hpp) against
// brute force: tree_order's aligned groups are subtrees, every bound is at most the smallest value
// c(q, y) + p of its group, visit_near_leaves visits every leaf that may hold a value at most the cut,
// and the minimum prices follow raised prices as a full recomputation does.

#include "../../metrics/src/auction_leaf_bounds.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

namespace {

using pcdist::metrics::auction::kChunk;
using pcdist::metrics::auction::kLeafSlots;
using pcdist::metrics::auction::LeafBounds;
using pcdist::metrics::auction::tree_order;

/// n objects in three Gaussian clusters, in tree order, with random prices (padding slots +inf).
struct Layout {
  std::vector<float> x, y, z, price;
  LeafBounds<float, false> bounds;

  Layout(std::int32_t n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> spread(0.0, 1.0);
    std::vector<double> c(static_cast<std::size_t>(3 * n));
    for (std::int32_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) c[static_cast<std::size_t>(3 * i + k)] = spread(rng) + 6.0 * (i % 3) * (k == 0);
    std::vector<std::int32_t> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    tree_order(c, order, 0, n);
    const std::size_t slots = static_cast<std::size_t>((n + kLeafSlots - 1) / kLeafSlots * kLeafSlots);
    x.assign(slots, 0.0f);
    y = x;
    z = x;
    price.assign(slots, std::numeric_limits<float>::infinity());
    std::uniform_real_distribution<float> unit(0.0f, 2.0f);
    for (std::int32_t s = 0; s < n; ++s) {
      const auto j = static_cast<std::size_t>(order[static_cast<std::size_t>(s)]);
      x[static_cast<std::size_t>(s)] = static_cast<float>(c[3 * j]);
      y[static_cast<std::size_t>(s)] = static_cast<float>(c[3 * j + 1]);
      z[static_cast<std::size_t>(s)] = static_cast<float>(c[3 * j + 2]);
      price[static_cast<std::size_t>(s)] = unit(rng);
    }
    bounds.build(x, y, z, n);
    bounds.refresh(price);
  }

  float value(std::size_t s, const float* q) const {
    const float dx = x[s] - q[0], dy = y[s] - q[1], dz = z[s] - q[2];
    return std::sqrt(dx * dx + dy * dy + dz * dz) + price[s];
  }
  float minimum_value(std::int32_t s0, std::int32_t s1, const float* q) const {
    float m = std::numeric_limits<float>::infinity();
    for (std::int32_t s = s0; s < s1; ++s) m = std::min(m, value(static_cast<std::size_t>(s), q));
    return m;
  }
  std::vector<std::size_t> visited(const float* q, float cut, std::size_t skip) const {
    std::vector<std::size_t> leaves;
    bounds.visit_near_leaves(
        q[0], q[1], q[2], skip, [&](float bound) { return bound <= cut; }, [&](std::size_t l) { leaves.push_back(l); });
    return leaves;
  }
};

TEST(AuctionLeafBounds, TreeOrderSplitsOnChunksIntoCompactGroups) {
  // 16 x 16 grid points shuffled: each aligned chunk of 16 is then a 4 x 4 square (spread 3 x 3)
  std::vector<double> c;
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 16; ++j) c.insert(c.end(), {static_cast<double>(i), static_cast<double>(j), 0.0});
  std::vector<std::int32_t> order(256);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937_64(3));
  tree_order(c, order, 0, 256);
  for (int chunk = 0; chunk < 16; ++chunk) {
    double lo[2] = {1e9, 1e9}, hi[2] = {-1e9, -1e9};
    for (int r = chunk * kChunk; r < (chunk + 1) * kChunk; ++r)
      for (int k = 0; k < 2; ++k) {
        lo[k] = std::min(lo[k], c[static_cast<std::size_t>(3 * order[static_cast<std::size_t>(r)] + k)]);
        hi[k] = std::max(hi[k], c[static_cast<std::size_t>(3 * order[static_cast<std::size_t>(r)] + k)]);
      }
    EXPECT_EQ(hi[0] - lo[0], 3.0) << "chunk " << chunk;
    EXPECT_EQ(hi[1] - lo[1], 3.0) << "chunk " << chunk;
  }
  std::vector<std::int32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::int32_t i = 0; i < 256; ++i) EXPECT_EQ(sorted[static_cast<std::size_t>(i)], i);  // a permutation
}

TEST(AuctionLeafBounds, VisitsEveryLeafThatMayHoldAValueBelowTheCut) {
  Layout layout(5000, 5);  // 40 leaves in 3 blocks, the last leaf and block partial
  ASSERT_EQ(layout.bounds.leaf_count(), 40u);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<float> where(-3.0f, 15.0f);
  int visited_count = 0, pruned_count = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const float q[3] = {where(rng), where(rng) - 6.0f, where(rng) - 6.0f};
    const float cut = 1.0f + 0.1f * static_cast<float>(trial % 60);
    const std::size_t skip = static_cast<std::size_t>(trial) % layout.bounds.leaf_count();
    const std::vector<std::size_t> visited = layout.visited(q, cut, skip);
    EXPECT_TRUE(std::is_sorted(visited.begin(), visited.end()));
    for (std::size_t l = 0; l < layout.bounds.leaf_count(); ++l) {
      const bool was = std::find(visited.begin(), visited.end(), l) != visited.end();
      if (l == skip) {
        EXPECT_FALSE(was);
        continue;
      }
      const float lowest = layout.minimum_value(layout.bounds.begin(l), layout.bounds.end(l), q);
      if (lowest <= cut) {
        EXPECT_TRUE(was) << "trial " << trial << " leaf " << l;
      }
      (was ? visited_count : pruned_count) += 1;
      // the chunk bounds are lower bounds of their chunks' values
      alignas(64) float chunk_bound[16];
      layout.bounds.chunk_bounds(l, q[0], q[1], q[2], chunk_bound);
      for (std::int32_t k = 0; k < 8; ++k) {
        const std::int32_t s0 = layout.bounds.begin(l) + k * kChunk;
        EXPECT_LE(chunk_bound[k], layout.minimum_value(s0, s0 + kChunk, q)) << "leaf " << l << " chunk " << k;
      }
    }
  }
  // the cuts prune some leaves and keep others (the test sees both cases)
  EXPECT_GT(visited_count, 300);
  EXPECT_GT(pruned_count, 300);
}

TEST(AuctionLeafBounds, RaisedPricesKeepTheMinimaOfAFullRecomputation) {
  Layout layout(3000, 6);
  Layout fresh(3000, 6);  // the same layout, refreshed from scratch after every raise
  std::mt19937_64 rng(10);
  std::uniform_int_distribution<std::size_t> slot(0, 2999);
  std::uniform_real_distribution<float> rise(0.0f, 0.5f), where(-3.0f, 15.0f);
  for (int trial = 0; trial < 2000; ++trial) {
    const std::size_t s = slot(rng);
    const float old_price = layout.price[s];
    layout.price[s] += rise(rng);
    layout.bounds.raised(static_cast<std::int32_t>(s), old_price, layout.price);
    fresh.price = layout.price;
    fresh.bounds.refresh(fresh.price);
    const float q[3] = {where(rng), where(rng) - 6.0f, where(rng) - 6.0f};
    ASSERT_EQ(layout.visited(q, 2.5f, 0), fresh.visited(q, 2.5f, 0)) << "trial " << trial;
    const std::size_t l = s / kLeafSlots;
    alignas(64) float a[16], b[16];
    layout.bounds.chunk_bounds(l, q[0], q[1], q[2], a);
    fresh.bounds.chunk_bounds(l, q[0], q[1], q[2], b);
    for (int k = 0; k < 8; ++k) ASSERT_EQ(a[k], b[k]) << "trial " << trial;
  }
}

TEST(AuctionLeafBounds, LikelyBestLeafIsANearLeaf) {
  Layout layout(5000, 7);
  const float q[3] = {layout.x[1333], layout.y[1333], layout.z[1333]};
  const std::size_t l = layout.bounds.likely_best_leaf(q[0], q[1], q[2]);
  ASSERT_LT(l, layout.bounds.leaf_count());
  // the first guess of the bid scan (only its speed depends on it): a leaf near the query, and with an
  // infinite cut every leaf is visited
  const float mine = layout.minimum_value(layout.bounds.begin(l), layout.bounds.end(l), q);
  EXPECT_LE(mine, layout.minimum_value(0, 5000, q) + 6.0f);  // a near leaf, not an arbitrary one
  EXPECT_EQ(layout.visited(q, std::numeric_limits<float>::infinity(), layout.bounds.leaf_count()).size(),
            layout.bounds.leaf_count());
}

}  // namespace

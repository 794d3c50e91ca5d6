#include "pcdist/metrics/argsort.hpp"

#include <algorithm>
#include <numeric>
#include <random>

#include <gtest/gtest.h>

namespace pcdist::metrics {
namespace {

std::vector<std::uint32_t> stable_argsort(const std::vector<float>& keys) {
  std::vector<std::uint32_t> order(keys.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return keys[a] < keys[b]; });
  return order;
}

TEST(RadixArgsort, EqualsStableSortOnMixedSignsDuplicatesAndZeros) {
  std::mt19937 rng(1);
  for (std::size_t n : {0u, 1u, 7u, 255u, 256u, 1000u, 4096u, 20000u}) {
    std::vector<float> keys(n);
    std::normal_distribution<float> g(0.0f, 100.0f);
    for (std::size_t i = 0; i < n; ++i) {
      keys[i] = (i % 5 == 0) ? std::round(g(rng)) : g(rng);  // many duplicates
      if (i % 17 == 0) keys[i] = (i % 2) ? -0.0f : 0.0f;      // -0 and +0 compare equal
    }
    std::vector<std::uint32_t> order;
    std::vector<std::uint64_t> scratch;
    radix_argsort(keys, order, scratch);
    EXPECT_EQ(order, stable_argsort(keys)) << "n=" << n;
  }
}

TEST(RadixArgsort, HandlesTinyAndHugeMagnitudes) {
  std::vector<float> keys;
  for (int i = 0; i < 600; ++i) {
    const float v = std::ldexp(1.0f, (i * 7) % 250 - 125) * ((i % 3) ? 1.0f : -1.0f);
    keys.push_back(v);
  }
  std::vector<std::uint32_t> order;
  std::vector<std::uint64_t> scratch;
  radix_argsort(keys, order, scratch);
  EXPECT_EQ(order, stable_argsort(keys));
}

}  // namespace
}  // namespace pcdist::metrics

#include "pcdist/metrics/argsort.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include <gtest/gtest.h>

namespace pcdist::metrics {
namespace {

// The oracle: std::stable_sort of the indices by key.
std::vector<std::uint32_t> stable_argsort(const std::vector<double>& keys) {
  std::vector<std::uint32_t> order(keys.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return keys[a] < keys[b]; });
  return order;
}

std::vector<std::uint32_t> radix(const std::vector<double>& keys) {
  std::vector<std::uint32_t> order;
  std::vector<std::uint64_t> scratch;
  radix_argsort(keys, order, scratch);
  return order;
}

TEST(RadixArgsort, EqualsStableSortOnMixedSignsDuplicatesAndZeros) {
  std::mt19937 rng(1);
  for (std::size_t n : {0u, 1u, 7u, 255u, 256u, 1000u, 4096u, 20000u}) {
    std::vector<double> keys(n);
    std::normal_distribution<double> g(0.0, 100.0);
    for (std::size_t i = 0; i < n; ++i) {
      keys[i] = (i % 5 == 0) ? std::round(g(rng)) : g(rng);  // many duplicates
      if (i % 17 == 0) keys[i] = (i % 2) ? -0.0 : 0.0;        // -0 and +0 compare equal
    }
    EXPECT_EQ(radix(keys), stable_argsort(keys)) << "n=" << n;
  }
}

TEST(RadixArgsort, HandlesTinyAndHugeMagnitudes) {
  std::vector<double> keys;
  for (int i = 0; i < 600; ++i) keys.push_back(std::ldexp(1.0, (i * 7) % 250 - 125) * ((i % 3) ? 1.0 : -1.0));
  EXPECT_EQ(radix(keys), stable_argsort(keys));
}

TEST(RadixArgsort, ExactWhereKeysCrowdIntoOneBin) {
  // one far outlier squeezes the other keys into a few of the 2^22 bins, where they differ by far less
  // than a bin's width: the runs of a bin must still come out in value order (and stably)
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1e-9);
  std::vector<double> keys(5000);
  for (std::size_t i = 0; i < keys.size(); ++i) keys[i] = (i % 7 == 0) ? std::round(u(rng) * 1e10) * 1e-10 : u(rng);
  keys[1234] = 1e6;
  EXPECT_EQ(radix(keys), stable_argsort(keys));
  keys[1234] = std::numeric_limits<double>::max();  // the span overflows to infinity: one bin
  keys[99] = -std::numeric_limits<double>::max();
  EXPECT_EQ(radix(keys), stable_argsort(keys));
}

TEST(RadixArgsort, AllEqualKeysKeepTheirOrder) {
  const std::vector<double> keys(1000, 3.5);
  EXPECT_EQ(radix(keys), stable_argsort(keys));
}

}  // namespace
}  // namespace pcdist::metrics

#include "pcdist/metrics/argsort.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <numeric>

namespace pcdist::metrics {
namespace {

/// Monotone map float -> uint32: flips all bits of negatives, the sign bit of positives.
std::uint32_t order_preserving_bits(float value) {
  const auto bits = std::bit_cast<std::uint32_t>(value == 0.0f ? 0.0f : value);  // -0 == +0
  return (bits & 0x80000000u) ? ~bits : (bits | 0x80000000u);
}

constexpr int kDigitBits = 11;
constexpr std::uint32_t kBuckets = 1u << kDigitBits;

}  // namespace

void radix_argsort(const std::vector<float>& keys, std::vector<std::uint32_t>& order,
                   std::vector<std::uint64_t>& scratch) {
  const std::size_t n = keys.size();
  order.resize(n);
  if (n < 256) {
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
    return;
  }
  // Records: key image in the high 32 bits, index in the low 32 bits.
  scratch.resize(2 * n);
  std::uint64_t* src = scratch.data();
  std::uint64_t* dst = scratch.data() + n;
  std::array<std::array<std::uint32_t, kBuckets>, 3> counts{};
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t k = order_preserving_bits(keys[i]);
    src[i] = (static_cast<std::uint64_t>(k) << 32) | static_cast<std::uint64_t>(i);
    ++counts[0][k & (kBuckets - 1)];
    ++counts[1][(k >> kDigitBits) & (kBuckets - 1)];
    ++counts[2][k >> (2 * kDigitBits)];
  }
  for (int pass = 0; pass < 3; ++pass) {
    auto& count = counts[pass];
    const int shift = 32 + pass * kDigitBits;
    // a digit shared by every key leaves the order unchanged: skip the pass
    const std::uint32_t first_digit = static_cast<std::uint32_t>(src[0] >> shift) & (kBuckets - 1);
    if (count[first_digit] == n) continue;
    std::uint32_t offset = 0;
    for (auto& c : count) {
      const std::uint32_t here = c;
      c = offset;
      offset += here;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const auto digit = static_cast<std::uint32_t>(src[i] >> shift) & (kBuckets - 1);
      dst[count[digit]++] = src[i];
    }
    std::swap(src, dst);
  }
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(src[i] & 0xFFFFFFFFu);
}

}  // namespace pcdist::metrics

#include "pcdist/metrics/argsort.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace pcdist::metrics {
namespace {

constexpr int kDigitBits = 11;
constexpr std::uint32_t kBuckets = 1u << kDigitBits;
constexpr std::uint32_t kMaxBin = kBuckets * kBuckets - 1;  // bins 0 .. 2^22 - 1: two radix passes
constexpr std::size_t kInsertionRun = 16;                   // longer runs of one bin: std::sort

/// Sorts the records [begin, end) of one bin by (keys[index], index): the exact, stable order.
void sort_bin(std::uint64_t* begin, std::uint64_t* end, const std::vector<double>& keys) {
  auto less = [&](std::uint64_t a, std::uint64_t b) {
    const auto ia = static_cast<std::uint32_t>(a), ib = static_cast<std::uint32_t>(b);
    return keys[ia] < keys[ib] || (keys[ia] == keys[ib] && ia < ib);
  };
  if (static_cast<std::size_t>(end - begin) > kInsertionRun) {
    std::sort(begin, end, less);
    return;
  }
  for (std::uint64_t* p = begin + 1; p < end; ++p) {
    const std::uint64_t record = *p;
    std::uint64_t* q = p;
    for (; q > begin && less(record, q[-1]); --q) *q = q[-1];
    *q = record;
  }
}

/// {min, max} of keys (n >= 4), with four independent accumulators each: std::minmax_element's single chain
/// of compares was a fifth of the sort's time.
std::pair<double, double> key_range(const std::vector<double>& keys) {
  double lo[4] = {keys[0], keys[0], keys[0], keys[0]}, hi[4] = {keys[0], keys[0], keys[0], keys[0]};
  const std::size_t n = keys.size(), body = n / 4 * 4;
  for (std::size_t i = 0; i < body; i += 4) {
    for (int k = 0; k < 4; ++k) {
      lo[k] = std::min(lo[k], keys[i + k]);
      hi[k] = std::max(hi[k], keys[i + k]);
    }
  }
  for (std::size_t i = body; i < n; ++i) {
    lo[0] = std::min(lo[0], keys[i]);
    hi[0] = std::max(hi[0], keys[i]);
  }
  return {std::min({lo[0], lo[1], lo[2], lo[3]}), std::max({hi[0], hi[1], hi[2], hi[3]})};
}

}  // namespace

void radix_argsort(const std::vector<double>& keys, std::vector<std::uint32_t>& order,
                   std::vector<std::uint64_t>& scratch) {
  const std::size_t n = keys.size();
  order.resize(n);
  std::iota(order.begin(), order.end(), 0u);
  if (n < 256) {
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
    return;
  }
  const auto [lo, hi] = key_range(keys);
  const double span = hi - lo;
  if (!std::isfinite(span)) {  // a span beyond double range
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
    return;
  }
  if (!(span > 0.0)) return;  // all equal: the identity is the stable order
  // bin(v) = floor((v - lo) * scale): monotone in v (each operation rounds monotonically), so sorting by bin
  // and then each bin by value is the exact order
  const double scale = static_cast<double>(kMaxBin) / span;
  // records: bin in the high 32 bits, index in the low 32 bits
  scratch.resize(2 * n);
  std::uint64_t* src = scratch.data();
  std::uint64_t* dst = scratch.data() + n;
  std::array<std::array<std::uint32_t, kBuckets>, 2> counts{};
  for (std::size_t i = 0; i < n; ++i) {
    const auto bin = static_cast<std::uint32_t>(std::min<double>(std::floor((keys[i] - lo) * scale), kMaxBin));
    src[i] = (static_cast<std::uint64_t>(bin) << 32) | static_cast<std::uint64_t>(i);
    ++counts[0][bin & (kBuckets - 1)];
    ++counts[1][bin >> kDigitBits];
  }
  for (int pass = 0; pass < 2; ++pass) {
    auto& count = counts[pass];
    const int shift = 32 + pass * kDigitBits;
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
  // records sharing a bin are in index order (the passes are stable); put each such run in value order
  for (std::size_t r0 = 0; r0 < n;) {
    std::size_t r1 = r0 + 1;
    while (r1 < n && (src[r1] >> 32) == (src[r0] >> 32)) ++r1;
    if (r1 - r0 > 1) sort_bin(src + r0, src + r1, keys);
    r0 = r1;
  }
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(src[i] & 0xFFFFFFFFu);
}

}  // namespace pcdist::metrics

#pragma once
/// @file argsort.hpp
/// Stable argsort of float keys by LSD radix sort — the inner loop of the sliced metrics.

#include <cstdint>
#include <vector>

namespace pcdist::metrics {

/// Fills `order` with the permutation that sorts `keys` ascending: keys[order[0]] <= keys[order[1]] ...
/// Stable (equal keys keep their input order). Keys must not be NaN.
/// @param keys     n values
/// @param order    resized to n
/// @param scratch  reusable buffer (avoids allocation in loops)
/// @note O(n): three 11-bit passes over order-preserving integer images of the floats (passes where
///   every key has the same digit are skipped); std::sort below 256 keys. Thread safe for distinct buffers.
void radix_argsort(const std::vector<float>& keys, std::vector<std::uint32_t>& order,
                   std::vector<std::uint64_t>& scratch);

}  // namespace pcdist::metrics

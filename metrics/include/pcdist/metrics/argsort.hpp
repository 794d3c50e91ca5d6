#pragma once
/// @file argsort.hpp
/// Stable argsort of double keys by LSD radix sort — the inner loop of the sliced metrics.

#include <cstdint>
#include <vector>

namespace pcdist::metrics {

/// Fills `order` with the permutation that sorts `keys` ascending: keys[order[0]] <= keys[order[1]] ...
/// Stable (equal keys keep their input order). Keys must not be NaN.
/// @param keys     n values
/// @param order    resized to n
/// @param scratch  reusable buffer (avoids allocation in loops)
/// @note Exact, and O(n) unless many keys crowd into one bin: two 11-bit LSD passes over the bins
///   floor((v - min) / (max - min) (2^22 - 1)), which are monotone in v, then each run of records sharing a
///   bin is put in (value, index) order (insertion sort; std::sort above 16). std::stable_sort below 256
///   keys or where max - min overflows. Thread safe for distinct buffers.
void radix_argsort(const std::vector<double>& keys, std::vector<std::uint32_t>& order,
                   std::vector<std::uint64_t>& scratch);

}  // namespace pcdist::metrics

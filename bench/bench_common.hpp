#pragma once
// Shared pieces of pcdist_bench: the two kinds of input, the thread setting, and the registration helper
// that gives every benchmark the same name shape:
//
//   BM_<metric>[_gradient]/<input>/threads:<T>/N:<N>
//
// <input> is `random` (N points uniform in the unit cube, seeds 1 and 2), `patch` (a real-scan-like
// pair: the N-point low-resolution patch and the N dropped-ring points of the same region, cut from a
// simulated HDL-64E street scan, normalised; no external data) or `scan` (two whole simulated scans,
// subsampled to N; N = 131072: whole scans, see kWholeScan). <T> is the OpenMP thread count, set with
// omp_set_num_threads before the timed loop (not Google Benchmark's ->Threads(), which would run T copies
// in parallel). The thread count is part of the family name, not an argument, so that every
// (metric, input, threads) family gets its own complexity fit (<name>_BigO, <name>_RMS): Google
// Benchmark fits over all runs of a family and drops the arguments from the fit's name.

#include <benchmark/benchmark.h>
#include <omp.h>

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "pcdist/cloud.hpp"

namespace pcdist::bench {

enum class Input { random, patch, scan };

inline const char* input_name(Input input) {
  return input == Input::random ? "random" : input == Input::patch ? "patch" : "scan";
}

/// n points uniform in the unit cube from `seed` (std::mt19937_64; the same generator as the tests).
Cloud uniform_cloud(Eigen::Index n, std::uint64_t seed);

/// The benchmark pair (X, Y) of n points each; cached, so only the first call per (input, n) pays.
/// patch: X = normalized low patch (kept rings), Y = the full patch's n dropped-ring points, normalised
/// the same way (lidar::extract_patch on lidar::simulate_street(hdl64_sensor(), 7), patch 0).
const std::pair<Cloud, Cloud>& clouds(Input input, Eigen::Index n);

/// scan: two whole simulated HDL-64E street scans (seeds 3 and 4: 129253 and 127990 points, metres, not
/// normalised), each a seeded random subset of min(n, the smaller scan) points: N = 131072 is the whole
/// scans, equalised to the smaller size.
inline constexpr std::int64_t kWholeScan = 131072;

/// Sizes 256, 512, ..., max_n (from min_n).
std::vector<std::int64_t> sizes_up_to(std::int64_t max_n, std::int64_t min_n = 256);

/// One family per (input, threads): name BM_<metric>/<input>/threads:<T>, argument N, complexity fit.
/// `body(state, x, y)` runs the timed loop and sets counters. OpenMP threads are set before the loop
/// and reset to 1 afterwards.
using Body = std::function<void(benchmark::State&, const Cloud&, const Cloud&)>;
struct Family {
  std::string metric;                     ///< e.g. "cd", "cd_gradient"
  std::vector<std::int64_t> sizes;
  std::vector<int> threads = {1, 2};      ///< {1} for single-threaded metrics
  std::vector<Input> inputs = {Input::random, Input::patch};
  Body body;
  int repetitions = 0;                    ///< 0: --benchmark_repetitions decides; 1 for the slow families
  std::int64_t max_n_2_threads = 0;       ///< largest N with 2 threads (0: same sizes as 1 thread)
};
void register_family(const Family& family);

}  // namespace pcdist::bench

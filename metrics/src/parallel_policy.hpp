#pragma once
/// @file parallel_policy.hpp
/// When the metric solvers open an OpenMP parallel region (internal header). Each cut-off is the
/// problem size below which one thread beats the cost of the region (waking the other threads under
/// OMP_WAIT_POLICY=passive, per-thread buffers); every solver gives the same result on any thread
/// count, so these only decide speed.

#include <cstdint>

namespace pcdist::metrics::parallel {

/// Sinkhorn passes, dense (sinkhorn.cpp) and multiscale (sinkhorn_multiscale.cpp): a pass over fewer
/// kernel entries (cost evaluations, n m or the entries of the cell lists) runs on one thread.
/// Measured with pcdist_bench on this 2-core machine (2026-12-13): 1024 random points 0.126 s on one
/// thread, 0.158 s on two; 2048 points 0.47 s vs 0.35 s.
inline constexpr std::int64_t kSinkhornMinKernelEntries = std::int64_t{1} << 21;

/// Nearest-neighbour brute force (nearest_neighbors.cpp) and the early-break directed Hausdorff search
/// (directed_hausdorff.cpp): fewer x-y pairs (n m) than this run on one thread (set with the brute-force
/// pass, 2026-12-12: about 2000 x 2000 points).
inline constexpr double kSearchMinPairs = 4.0e6;

/// Sliced Wasserstein and sliced Gromov-Wasserstein: fewer projected points L (n + m) than this run
/// on one thread (about 1 ms of projection and sorting, 2026-12-12).
inline constexpr double kSlicedMinProjectedPoints = 2.0e5;

/// Auction EMD: the dual scan after each phase (one bid scan per person, prices only read) runs on all
/// threads from this many points (set with the asynchronous bidders, pcdist_bench BM_emd on simulated
/// whole scans, 2026-12-21).
inline constexpr std::int32_t kAuctionDualScanMinPoints = 8192;

}  // namespace pcdist::metrics::parallel

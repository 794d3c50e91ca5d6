#pragma once
/// @file jitter.hpp
/// Gaussian jitter: independent noise on every coordinate (the paper's "jitter" sensitivity curve).

#include <cstdint>

#include "pcdist/cloud.hpp"

namespace pcdist::perturb {

struct JitterOptions {
  double sigma = 0.01;        ///< standard deviation per coordinate, cloud units (metres); >= 0
  double clip_sigmas = 0.0;   ///< > 0: clamp each noise sample to [-k sigma, k sigma] (PointNet style); 0: no clip
  std::uint64_t seed = 0;
};

/// X'_ik = X_ik + e_ik, e_ik ~ N(0, sigma^2) i.i.d., optionally clamped to |e_ik| <= clip_sigmas * sigma.
/// @param cloud  N by 3
/// @return N by 3, row i is row i of the input moved (sigma = 0 returns the input unchanged)
/// @throws std::invalid_argument on an empty cloud, NaN/Inf, sigma < 0 or clip_sigmas < 0
/// @note O(N), serial, deterministic from the seed on every thread count. Noise drawn in double by
///   the polar method (random.hpp), coordinate order x, y, z per row.
Cloud jitter(const Cloud& cloud, const JitterOptions& options = {});

}  // namespace pcdist::perturb

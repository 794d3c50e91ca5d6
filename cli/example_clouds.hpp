#pragma once
// The built-in example pair of `pcdist distance --example`: no files needed.

#include "pcdist/cloud.hpp"

namespace pcdist::cli {

/// A deterministic lidar-like patch (2048 points): 16 scan lines across a gently sloped road
/// with a box-shaped obstacle, metres, sensor frame.
Cloud example_patch();

/// example_patch() with N(0, 0.02^2) jitter on every coordinate (seed 1): "the same scene, noisier".
Cloud example_patch_jittered();

}  // namespace pcdist::cli

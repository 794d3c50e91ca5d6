#pragma once
/// @file ringed_scan.hpp
/// A test scan: N x 3 points and the ring id of each point.

#include <vector>

#include "pcdist/cloud.hpp"

namespace pcdist::testing {

struct RingedScan {
  Cloud points;           ///< N x 3
  std::vector<int> ring;  ///< N ring ids
};

}  // namespace pcdist::testing

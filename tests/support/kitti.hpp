#pragma once
/// @file kitti.hpp
/// Where the real KITTI sample scans are: $PCDIST_KITTI_DIR, else ../shared/data/kitti next to the repository.

#include <cstdlib>
#include <filesystem>

namespace pcdist::testing {

inline std::filesystem::path kitti_dir() {
  if (const char* env = std::getenv("PCDIST_KITTI_DIR")) return env;
  return std::filesystem::path(PCDIST_SOURCE_DIR) / ".." / "shared" / "data" / "kitti";
}

/// kitti_dir() / name, or an empty path when the file is absent (the caller skips, naming kitti_dir()).
inline std::filesystem::path kitti_scan(const char* name) {
  const auto p = kitti_dir() / name;
  return std::filesystem::exists(p) ? p : std::filesystem::path{};
}

}  // namespace pcdist::testing

#pragma once
/// @file kitti.hpp
/// Where the real KITTI sample scans are: $PCDIST_KITTI_DIR, else ../shared/data/kitti next to the repository,
/// and PCDIST_REQUIRE_KITTI, the one way a test that needs them skips.

#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <string>

#include <gtest/gtest.h>

namespace pcdist::testing {

inline std::filesystem::path kitti_dir() {
  if (const char* env = std::getenv("PCDIST_KITTI_DIR")) return env;
  return std::filesystem::path(PCDIST_SOURCE_DIR) / ".." / "shared" / "data" / "kitti";
}

/// kitti_dir() / name, or an empty path when the file is absent.
inline std::filesystem::path kitti_scan(const char* name) {
  const auto p = kitti_dir() / name;
  return std::filesystem::exists(p) ? p : std::filesystem::path{};
}

/// Why a test that needs these scans cannot run: "" when every one is in kitti_dir().
inline std::string missing_kitti(std::initializer_list<const char*> names) {
  for (const char* name : names) {
    if (!std::filesystem::exists(kitti_dir() / name)) {
      return std::string("KITTI scan ") + name + " not found in " + kitti_dir().string() +
             " (set PCDIST_KITTI_DIR to the folder holding 000000.bin ... 000007.bin)";
    }
  }
  return "";
}

}  // namespace pcdist::testing

/// Skips the test, saying why, when one of the named KITTI scans is absent; fails it instead when the
/// folder kitti_dir() exists (as in CI, where ../shared/data/kitti is present): there a skip would hide
/// a wrong path or a missing file, and the test must run.
#define PCDIST_REQUIRE_KITTI(...)                                                                   \
  do {                                                                                              \
    const std::string pcdist_kitti_why = ::pcdist::testing::missing_kitti({__VA_ARGS__});           \
    if (!pcdist_kitti_why.empty()) {                                                                \
      if (std::filesystem::is_directory(::pcdist::testing::kitti_dir()))                            \
        FAIL() << pcdist_kitti_why << "; the folder exists, so this test must not skip";            \
      GTEST_SKIP() << pcdist_kitti_why;                                                             \
    }                                                                                               \
  } while (0)

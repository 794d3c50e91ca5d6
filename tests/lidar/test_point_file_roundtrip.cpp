// Point files: writing then reading gives identical float32 points and extras, for every writer.
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lidar/test_point_file_support.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "support/clouds.hpp"

namespace pcdist::lidar {
namespace {

using pcdist::testing::error_of;
using pcdist::testing::expect_contains;
using pcdist::testing::TempDir;

/// n points with awkward float32 values (tiny, huge, negative, many digits) and two extras.
PointFile awkward_file(Eigen::Index n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::uniform_int_distribution<int> e(-30, 30);
  PointFile f;
  f.points.resize(n, 3);
  f.extras.resize(n, 2);
  f.extra_names = {"intensity", "ring"};
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) f.points(i, k) = std::ldexp(u(rng), e(rng));
    f.extras(i, 0) = u(rng) * 1e-20f;
    f.extras(i, 1) = static_cast<float>(i % 64);
  }
  f.points(0, 0) = std::numeric_limits<float>::max();
  f.points(0, 1) = std::numeric_limits<float>::denorm_min();
  f.points(0, 2) = -0.0f;
  f.extras(0, 0) = std::numeric_limits<float>::quiet_NaN();  // extras may hold NaN
  return f;
}

void expect_identical(const PointFile& a, const PointFile& b) {
  ASSERT_EQ(a.points.rows(), b.points.rows());
  ASSERT_EQ(a.extras.cols(), b.extras.cols());
  for (Eigen::Index i = 0; i < a.points.rows(); ++i) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(std::signbit(a.points(i, k)), std::signbit(b.points(i, k))) << i << "," << k;
      ASSERT_EQ(a.points(i, k), b.points(i, k)) << i << "," << k;
    }
    for (Eigen::Index k = 0; k < a.extras.cols(); ++k) {
      if (std::isnan(a.extras(i, k))) {
        ASSERT_TRUE(std::isnan(b.extras(i, k))) << i << "," << k;
      } else {
        ASSERT_EQ(a.extras(i, k), b.extras(i, k)) << i << "," << k;
      }
    }
  }
}

class PointFileRoundTrip : public ::testing::TestWithParam<const char*> {};

TEST_P(PointFileRoundTrip, WriteThenReadIsIdentical) {
  TempDir dir;
  const auto path = dir / (std::string("r.") + GetParam());
  const PointFile original = awkward_file(1000, 7);
  write_point_file(path, original);
  const PointFile back = read_point_file(path, {.bin_fields = 5});
  expect_identical(original, back);
  if (std::string(GetParam()) != "bin") {
    EXPECT_EQ(back.extra_names, original.extra_names);
  }
}

TEST_P(PointFileRoundTrip, WithoutExtras) {
  TempDir dir;
  const auto path = dir / (std::string("p.") + GetParam());
  PointFile original;
  original.points = pcdist::testing::uniform_cloud(257, 3, 100.0f);
  write_point_file(path, original);
  const PointFile back = read_point_file(path, {.bin_fields = 3});
  expect_identical(original, back);
  EXPECT_TRUE(back.extra_names.empty());
}

INSTANTIATE_TEST_SUITE_P(Writers, PointFileRoundTrip, ::testing::Values("bin", "ply", "xyz"));

TEST(PointFileWrite, ExplicitFormatOverridesTheExtension) {
  TempDir dir;
  PointFile f;
  f.points = pcdist::testing::uniform_cloud(5, 1);
  write_point_file(dir / "out.dat", f, FileFormat::ply);
  EXPECT_EQ(read_point_file(dir / "out.dat", {.format = FileFormat::ply}).points, f.points);
}

TEST(PointFileWrite, ErrorsNameTheFile) {
  TempDir dir;
  PointFile f;
  f.points = pcdist::testing::uniform_cloud(5, 1);
  expect_contains(error_of([&] { write_point_file(dir / "a.pcd", f); }),
                  {"a.pcd: writing pcd files is not supported"});
  expect_contains(error_of([&] { write_point_file(dir / "missing" / "a.ply", f); }),
                  {"missing/a.ply: cannot open for writing: No such file or directory"});
  expect_contains(error_of<std::invalid_argument>([&] { write_point_file(dir / "a.las", f); }),
                  {"a.las: unknown point-file extension"});
  f.extra_names = {"i"};
  f.extras.resize(4, 1);
  expect_contains(error_of<std::invalid_argument>([&] { write_point_file(dir / "a.bin", f); }),
                  {"a.bin: extras have 4 rows but there are 5 points"});
}

TEST(PointFileWrite, ExtraNamesWithSpacesStayReadable) {
  TempDir dir;
  PointFile f;
  f.points = pcdist::testing::uniform_cloud(3, 1);
  f.extra_names = {"laser id", ""};
  f.extras = Eigen::MatrixXf::Ones(3, 2);
  for (const char* leaf : {"s.ply", "s.xyz"}) {
    write_point_file(dir / leaf, f);
    EXPECT_EQ(read_point_file(dir / leaf).extra_names, (std::vector<std::string>{"laser_id", "col4"})) << leaf;
  }
}

// 100k-point scans must read quickly (a loose bound: this also runs in Debug and under sanitizers).
TEST(PointFileSpeed, HundredThousandPointsReadQuickly) {
  TempDir dir;
  const PointFile f = awkward_file(100000, 11);
  for (const char* ext : {"bin", "ply", "xyz"}) {
    const auto path = dir / (std::string("big.") + ext);
    write_point_file(path, f);
    const auto t0 = std::chrono::steady_clock::now();
    const PointFile back = read_point_file(path, {.bin_fields = 5});
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(back.points.rows(), 100000);
    EXPECT_LT(s, 2.0) << ext;
    RecordProperty(std::string("read_seconds_") + ext, std::to_string(s));
  }
}

}  // namespace
}  // namespace pcdist::lidar

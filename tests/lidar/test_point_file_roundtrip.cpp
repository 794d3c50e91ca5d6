// Point files: for every writer (.bin .ply .pcd .xyz) reading back gives the same float32 points and extras
// bit for bit — .xyz included, since it prints the shortest decimal that reads back as the same float32 —
// and the ring ids travel as the "ring" extra that assign_rings uses. .bin's layout is checked byte by byte.
#include <chrono>
#include <cstring>
#include <fstream>
#include <iterator>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lidar/test_point_file_support.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/rings.hpp"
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

/// Every writer, by extension.
constexpr const char* kWriters[] = {"bin", "ply", "pcd", "xyz"};

std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The float32 values of a file of raw little-endian records (the test machines are little endian).
std::vector<float> raw_floats(const std::filesystem::path& path) {
  const std::string bytes = file_bytes(path);
  std::vector<float> values(bytes.size() / 4);
  std::memcpy(values.data(), bytes.data(), values.size() * 4);
  EXPECT_EQ(bytes.size() % 4, 0u) << path;
  return values;
}

class PointFileRoundTrip : public ::testing::TestWithParam<const char*> {
 protected:
  std::string ext() const { return GetParam(); }
};

TEST_P(PointFileRoundTrip, WriteThenReadIsIdentical) {
  TempDir dir;
  const auto path = dir / ("r." + ext());
  const PointFile original = awkward_file(1000, 7);  // extras intensity, ring: nuScenes' 5-float layout
  write_point_file(path, original, {.bin_fields = 5});
  const PointFile back = read_point_file(path, {.bin_fields = 5});
  expect_identical(original, back);
  EXPECT_EQ(back.extra_names, original.extra_names);
}

TEST_P(PointFileRoundTrip, WithoutExtras) {
  TempDir dir;
  const auto path = dir / ("p." + ext());
  PointFile original;
  original.points = pcdist::testing::uniform_cloud(257, 3, 100.0f);
  write_point_file(path, original, {.bin_fields = 3});
  const PointFile back = read_point_file(path, {.bin_fields = 3});
  expect_identical(original, back);
  EXPECT_TRUE(back.extra_names.empty());
}

// Default options both ways: what every command does. Formats with named columns keep every extra;
// .bin keeps x y z reflectance.
TEST_P(PointFileRoundTrip, DefaultOptionsKeepReflectanceAndRing) {
  TempDir dir;
  const auto path = dir / ("d." + ext());
  PointFile original = awkward_file(300, 9);
  original.extra_names = {"reflectance", "ring"};
  write_point_file(path, original);
  const PointFile back = read_point_file(path);
  if (ext() == "bin") {
    EXPECT_EQ(back.extra_names, (std::vector<std::string>{"reflectance"}));
    expect_identical(PointFile{original.points, {"reflectance"}, original.extras.leftCols(1)}, back);
  } else {
    EXPECT_EQ(back.extra_names, original.extra_names);
    expect_identical(original, back);
  }
}

// Ring ids written by ply/pcd/xyz (and .bin of 5 floats) come back as the "ring" extra, and
// assign_rings(automatic) takes them (the points are not in firing order: it would give other rings).
TEST_P(PointFileRoundTrip, RingColumnIsWhatAssignRingsUses) {
  TempDir dir;
  const auto path = dir / ("ring." + ext());
  PointFile original;
  original.points = pcdist::testing::uniform_cloud(200, 5, 30.0f);
  original.extra_names = {"ring"};
  original.extras.resize(200, 1);
  std::vector<int> ids(200);
  for (int i = 0; i < 200; ++i) {
    ids[static_cast<std::size_t>(i)] = 2 * ((i * 7) % 23);  // even ids only, as decimate writes them
    original.extras(i, 0) = static_cast<float>(ids[static_cast<std::size_t>(i)]);
  }
  write_point_file(path, original, {.bin_fields = 5});
  const RingAssignment rings = assign_rings(read_point_file(path, {.bin_fields = 5}), RingSource::automatic);
  EXPECT_EQ(rings.ring, ids);
  EXPECT_EQ(rings.rings, 45);  // max id + 1
  EXPECT_NE(rings_from_firing_order(original.points).ring, ids);
}

INSTANTIATE_TEST_SUITE_P(Writers, PointFileRoundTrip, ::testing::ValuesIn(kWriters));

TEST(PointFileWriteBin, DefaultIsKittiLayoutWithReflectanceOrZero) {
  TempDir dir;
  PointFile f;
  f.points.resize(2, 3);
  f.points << 1.0f, 2.0f, 3.0f, -4.0f, 5.5f, 6.0f;
  f.extra_names = {"ring", "intensity", "column"};
  f.extras.resize(2, 3);
  f.extras << 7.0f, 0.25f, 100.0f, 9.0f, 0.75f, 200.0f;
  write_point_file(dir / "k.bin", f);  // "intensity" stands for KITTI's reflectance
  EXPECT_EQ(raw_floats(dir / "k.bin"), (std::vector<float>{1, 2, 3, 0.25f, -4, 5.5f, 6, 0.75f}));
  f.extra_names = {"ring", "reflectance", "column"};
  write_point_file(dir / "r.bin", f);
  EXPECT_EQ(raw_floats(dir / "r.bin"), (std::vector<float>{1, 2, 3, 0.25f, -4, 5.5f, 6, 0.75f}));
  f.extra_names = {"ring", "a", "b"};  // no reflectance: 0
  write_point_file(dir / "z.bin", f);
  EXPECT_EQ(raw_floats(dir / "z.bin"), (std::vector<float>{1, 2, 3, 0, -4, 5.5f, 6, 0}));
}

TEST(PointFileWriteBin, FieldCountPicksTheFieldsByName) {
  TempDir dir;
  PointFile f;
  f.points.resize(1, 3);
  f.points << 1.0f, 2.0f, 3.0f;
  f.extra_names = {"col5", "ring", "reflectance", "col3", "col4"};
  f.extras.resize(1, 5);
  f.extras << 50.0f, 8.0f, 0.5f, 30.0f, 40.0f;
  write_point_file(dir / "3.bin", f, {.bin_fields = 3});
  EXPECT_EQ(raw_floats(dir / "3.bin"), (std::vector<float>{1, 2, 3}));
  write_point_file(dir / "5.bin", f, {.bin_fields = 5});  // nuScenes: x y z intensity ring
  EXPECT_EQ(raw_floats(dir / "5.bin"), (std::vector<float>{1, 2, 3, 0.5f, 8}));
  write_point_file(dir / "6.bin", f, {.bin_fields = 6});  // col3 col4 col5, as read_point_file names them
  EXPECT_EQ(raw_floats(dir / "6.bin"), (std::vector<float>{1, 2, 3, 30, 40, 50}));
  f.extra_names = {"intensity", "a", "b", "c", "d"};
  expect_contains(error_of<std::invalid_argument>([&] { write_point_file(dir / "n.bin", f, {.bin_fields = 5}); }),
                  {"n.bin: a .bin of 5 floats per point needs an extra 'ring'", "[intensity a b c d]"});
  for (const int bad : {2, 4097}) {
    expect_contains(error_of<std::invalid_argument>([&] { write_point_file(dir / "b.bin", f, {.bin_fields = bad}); }),
                    {"b.bin: bin_fields must be between 3 and 4096"});
  }
}

TEST(PointFileWritePcd, BinaryHeaderAsPclWritesIt) {
  TempDir dir;
  PointFile f;
  f.points.resize(2, 3);
  f.points << 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f;
  f.extra_names = {"intensity", "ring"};
  f.extras.resize(2, 2);
  f.extras << 0.5f, 3.0f, 0.25f, 4.0f;
  write_point_file(dir / "a.pcd", f);
  const std::string bytes = file_bytes(dir / "a.pcd");
  const std::string header =
      "# .PCD v0.7 - Point Cloud Data file format, written by pcdist\n"
      "VERSION 0.7\nFIELDS x y z intensity ring\nSIZE 4 4 4 4 4\nTYPE F F F F F\nCOUNT 1 1 1 1 1\n"
      "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA binary\n";
  ASSERT_EQ(bytes.size(), header.size() + 2 * 5 * 4);
  EXPECT_EQ(bytes.substr(0, header.size()), header);
  std::vector<float> data(10);
  std::memcpy(data.data(), bytes.data() + header.size(), 40);
  EXPECT_EQ(data, (std::vector<float>{1, 2, 3, 0.5f, 3, 4, 5, 6, 0.25f, 4}));
}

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
  expect_contains(error_of([&] { write_point_file(dir / "a.npy", f); }),
                  {"a.npy: writing npy files is not supported"});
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
  f.extra_names = {"laser id", "", "a#b"};
  f.extras = Eigen::MatrixXf::Ones(3, 3);
  for (const char* leaf : {"s.ply", "s.pcd", "s.xyz"}) {
    write_point_file(dir / leaf, f);
    EXPECT_EQ(read_point_file(dir / leaf).extra_names, (std::vector<std::string>{"laser_id", "col4", "a_b"})) << leaf;
  }
  f.extra_names = {"_", "x", "ring"};  // PCL's padding name; a second "x" stays an extra
  write_point_file(dir / "p.pcd", f);
  EXPECT_EQ(read_point_file(dir / "p.pcd").extra_names, (std::vector<std::string>{"col3", "x", "ring"}));
}

// 100k-point scans must read quickly (a loose bound: this also runs in Debug and under sanitizers).
TEST(PointFileSpeed, HundredThousandPointsReadQuickly) {
  TempDir dir;
  const PointFile f = awkward_file(100000, 11);
  for (const char* ext : kWriters) {
    const auto path = dir / (std::string("big.") + ext);
    write_point_file(path, f, {.bin_fields = 5});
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

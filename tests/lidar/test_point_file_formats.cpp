// Point files: hand-written .ply, .pcd and .npy files with known contents, and their error cases.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <lzf.h>

#include "lidar/test_point_file_support.hpp"
#include "pcdist/lidar/point_file.hpp"

namespace pcdist::lidar {
namespace {

using pcdist::testing::append;
using pcdist::testing::error_of;
using pcdist::testing::expect_contains;
using pcdist::testing::TempDir;
using pcdist::testing::write_bytes;
using Names = std::vector<std::string>;

// ---- .ply ----------------------------------------------------------------------------------------

TEST(PointFilePly, ReadsAsciiWithExtrasAndIgnoresFaces) {
  TempDir dir;
  write_bytes(dir / "a.ply",
              "ply\r\n"
              "format ascii 1.0\r\n"
              "comment made by hand\r\n"
              "element vertex 3\r\n"
              "property float x\r\n"
              "property float y\r\n"
              "property double z\r\n"
              "property uchar red\r\n"
              "property int16 t\r\n"
              "element face 1\r\n"
              "property list uchar int vertex_indices\r\n"
              "end_header\r\n"
              "0 0 0 255 -3\r\n"
              "1.5 2 -3.25 7 4\r\n"
              "\r\n"
              "4 5 6 0 0\r\n"
              "3 0 1 2\r\n");
  const PointFile f = read_point_file(dir / "a.ply");
  ASSERT_EQ(f.points.rows(), 3);
  EXPECT_EQ(f.points(1, 0), 1.5f);
  EXPECT_EQ(f.points(1, 2), -3.25f);
  EXPECT_EQ(f.points(2, 1), 5.0f);
  EXPECT_EQ(f.extra_names, (Names{"red", "t"}));
  EXPECT_EQ(f.extras(0, 0), 255.0f);
  EXPECT_EQ(f.extras(0, 1), -3.0f);
  EXPECT_EQ(f.extras(1, 0), 7.0f);
}

TEST(PointFilePly, ReadsBinaryWithEveryTypeAndSkipsElementsBefore) {
  TempDir dir;
  std::string s =
      "ply\nformat binary_little_endian 1.0\n"
      "element camera 2\nproperty float f\nproperty list uint8 float k\n"
      "element vertex 2\n"
      "property int8 a\nproperty double x\nproperty uint8 b\nproperty float32 y\nproperty short c\n"
      "property ushort d\nproperty float z\nproperty int e\nproperty uint g\nproperty float64 h\n"
      "element face 1\nproperty list uchar int vertex_indices\n"
      "end_header\n";
  // camera: f, list (2 floats) ; f, list (0 floats)
  append(s, 9.0f);
  append(s, std::uint8_t{2});
  append(s, 1.0f);
  append(s, 2.0f);
  append(s, 9.0f);
  append(s, std::uint8_t{0});
  for (int i = 0; i < 2; ++i) {
    append(s, std::int8_t(-5 - i));
    append(s, 1.25 + i);
    append(s, std::uint8_t(200 + i));
    append(s, -2.5f - static_cast<float>(i));
    append(s, std::int16_t(-300));
    append(s, std::uint16_t(60000));
    append(s, 8.0f + static_cast<float>(i));
    append(s, std::int32_t(-70000));
    append(s, std::uint32_t(4000000000u));
    append(s, 0.5);
  }
  append(s, std::uint8_t{3});  // a face (ignored)
  for (std::int32_t v : {0, 1, 1}) append(s, v);
  write_bytes(dir / "b.ply", s);
  const PointFile f = read_point_file(dir / "b.ply");
  ASSERT_EQ(f.points.rows(), 2);
  EXPECT_EQ(f.points(0, 0), 1.25f);
  EXPECT_EQ(f.points(0, 1), -2.5f);
  EXPECT_EQ(f.points(0, 2), 8.0f);
  EXPECT_EQ(f.points(1, 0), 2.25f);
  EXPECT_EQ(f.points(1, 2), 9.0f);
  EXPECT_EQ(f.extra_names, (Names{"a", "b", "c", "d", "e", "g", "h"}));
  ASSERT_EQ(f.extras.cols(), 7);
  EXPECT_EQ(f.extras(1, 0), -6.0f);
  EXPECT_EQ(f.extras(1, 1), 201.0f);
  EXPECT_EQ(f.extras(0, 2), -300.0f);
  EXPECT_EQ(f.extras(0, 3), 60000.0f);
  EXPECT_EQ(f.extras(0, 4), -70000.0f);
  EXPECT_EQ(f.extras(0, 5), 4000000000.0f);
  EXPECT_EQ(f.extras(1, 6), 0.5f);
}

/// `value`'s bytes, most significant first (a big-endian file's layout), appended to s.
template <class T>
void append_big_endian(std::string& s, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  for (std::size_t i = sizeof(T); i-- > 0;) s += bytes[i];
}

TEST(PointFilePly, ReadsBinaryBigEndian) {
  // every property type, a list-bearing element before the vertices; the bytes written here by hand
  TempDir dir;
  std::string s =
      "ply\nformat binary_big_endian 1.0\n"
      "element camera 1\nproperty list uint16 float k\n"
      "element vertex 2\n"
      "property double x\nproperty float y\nproperty float z\nproperty short c\nproperty uint g\nproperty uchar r\n"
      "end_header\n";
  append_big_endian(s, std::uint16_t{2});  // the camera's list: 2 floats
  append_big_endian(s, 1.0f);
  append_big_endian(s, 2.0f);
  for (int i = 0; i < 2; ++i) {
    append_big_endian(s, 1.25 + i);
    append_big_endian(s, -2.5f - static_cast<float>(i));
    append_big_endian(s, 1.0e6f);  // a map-frame height, all of its bytes matter
    append_big_endian(s, std::int16_t(-300 - i));
    append_big_endian(s, std::uint32_t(4000000000u));
    s += static_cast<char>(7 + i);
  }
  write_bytes(dir / "be.ply", s);
  const PointFile f = read_point_file(dir / "be.ply");
  ASSERT_EQ(f.points.rows(), 2);
  EXPECT_EQ(f.points(0, 0), 1.25f);
  EXPECT_EQ(f.points(1, 0), 2.25f);
  EXPECT_EQ(f.points(1, 1), -3.5f);
  EXPECT_EQ(f.points(0, 2), 1.0e6f);
  EXPECT_EQ(f.extra_names, (Names{"c", "g", "r"}));
  EXPECT_EQ(f.extras(1, 0), -301.0f);
  EXPECT_EQ(f.extras(0, 1), 4000000000.0f);
  EXPECT_EQ(f.extras(1, 2), 8.0f);
  // truncated: named like the little-endian reader names it
  write_bytes(dir / "short.ply", s.substr(0, s.size() - 5));
  expect_contains(error_of([&] { read_point_file(dir / "short.ply"); }), {"short.ply: byte ", "only"});
}

std::string binary_ply_header(int count) {
  return "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(count) +
         "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
}

TEST(PointFilePly, HeaderThatLiesAboutTheCountIsAnError) {
  TempDir dir;
  std::string s = binary_ply_header(3);
  const std::size_t data_start = s.size();
  for (int i = 0; i < 2 * 3; ++i) append(s, 1.0f);
  write_bytes(dir / "lie.ply", s);
  expect_contains(error_of([&] { read_point_file(dir / "lie.ply"); }),
                  {"lie.ply: byte " + std::to_string(data_start) + ": ", "3 vertices", "24 bytes of data"});
  write_bytes(dir / "lie2.ply",
              "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
              "end_header\n1 2 3\n4 5 6\n");
  expect_contains(error_of([&] { read_point_file(dir / "lie2.ply"); }),
                  {"lie2.ply: line 10: ", "end of file after 2 of 3"});
}

TEST(PointFilePly, MalformedHeadersNameTheLineAndReason) {
  TempDir dir;
  const auto path = dir / "m.ply";
  const auto check = [&](const std::string& text, std::initializer_list<std::string_view> parts) {
    write_bytes(path, text);
    expect_contains(error_of([&] { read_point_file(path); }), parts);
  };
  const std::string fmt_line = "ply\nformat binary_little_endian 1.0\n";
  check(fmt_line + "element vertex 1\nproperty float128 x\nend_header\n",
        {"m.ply: line 4: ", "unknown property type", "'float128'"});
  check(fmt_line + "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                   "property list uchar int n\nend_header\n",
        {"m.ply: line 7: ", "list property 'n' on the vertex element is not supported"});
  check(fmt_line + "element vertex 1\nproperty float x\nproperty float y\nend_header\n",
        {"m.ply: line 3: ", "no 'z' property"});
  check(fmt_line + "element vertex 1\nproperty int x\nproperty float y\nproperty float z\nend_header\n",
        {"m.ply: line 4: ", "'x' must be float or double"});
  check(fmt_line + "element vertex 1\nproperty float x\n", {"m.ply: line 5: ", "end of file before 'end_header'"});
  check("PLY\n", {"m.ply: line 1: ", "not a PLY file"});
  check("", {"m.ply: line 1: ", "not a PLY file"});
  check(fmt_line + "element face 1\nproperty list uchar int i\nend_header\n", {"m.ply: ", "no 'vertex' element"});
  check("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
        "end_header\n1 2\n",
        {"m.ply: line 8: ", "vertex 0: expected 3 values, got 2"});
  check("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty uchar z2\n"
        "property float z\nend_header\n1 2 300 4\n",
        {"m.ply: line 9: ", "property 'z2'", "'300'"});
  check(fmt_line + "element vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
        {"m.ply: ", "empty cloud"});
}

TEST(PointFilePly, TruncatedBinaryIsAnError) {
  TempDir dir;
  std::string s = binary_ply_header(2);
  for (int i = 0; i < 5; ++i) append(s, 1.0f);
  write_bytes(dir / "t.ply", s);
  expect_contains(error_of([&] { read_point_file(dir / "t.ply"); }), {"t.ply: byte ", "2 vertices", "20 bytes"});
}

TEST(PointFilePly, NanCoordinateNamesThePointIndex) {
  TempDir dir;
  write_bytes(dir / "n.ply",
              "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
              "end_header\n1 2 3\nnan 0 0\n");
  expect_contains(error_of([&] { read_point_file(dir / "n.ply"); }), {"n.ply: point 1: ", "non-finite", "x"});
}

// ---- .pcd ----------------------------------------------------------------------------------------

TEST(PointFilePcd, ReadsAscii) {
  TempDir dir;
  write_bytes(dir / "a.pcd",
              "# .PCD v0.7 - Point Cloud Data file format\n"
              "VERSION 0.7\n"
              "FIELDS x y z intensity normal\n"
              "SIZE 4 4 4 2 4\n"
              "TYPE F F F U F\n"
              "COUNT 1 1 1 1 2\n"
              "WIDTH 2\n"
              "HEIGHT 1\n"
              "VIEWPOINT 0 0 0 1 0 0 0\n"
              "POINTS 2\n"
              "DATA ascii\n"
              "1 2 3 100 0.5 -0.5\n"
              "-4 5.5 6 65535 1 2\n");
  const PointFile f = read_point_file(dir / "a.pcd");
  ASSERT_EQ(f.points.rows(), 2);
  EXPECT_EQ(f.points(1, 0), -4.0f);
  EXPECT_EQ(f.points(1, 1), 5.5f);
  EXPECT_EQ(f.extra_names, (Names{"intensity", "normal_0", "normal_1"}));
  EXPECT_EQ(f.extras(0, 0), 100.0f);
  EXPECT_EQ(f.extras(0, 2), -0.5f);
  EXPECT_EQ(f.extras(1, 0), 65535.0f);
}

TEST(PointFilePcd, ReadsBinaryWithFieldsInAnyOrderAndPadding) {
  TempDir dir;
  std::string s =
      "VERSION .7\nFIELDS ring z _ x y t\nSIZE 2 8 1 4 4 8\nTYPE U F I F F I\nCOUNT 1 1 3 1 1 1\n"
      "WIDTH 1\nHEIGHT 2\nPOINTS 2\nDATA binary\n";
  for (int i = 0; i < 2; ++i) {
    append(s, std::uint16_t(10 + i));
    append(s, 3.5 + i);
    s += "pad";
    append(s, 1.0f + static_cast<float>(i));
    append(s, -2.0f);
    append(s, std::int64_t(-7));
  }
  s += "trailing bytes are ignored";
  write_bytes(dir / "b.pcd", s);
  const PointFile f = read_point_file(dir / "b.pcd");
  ASSERT_EQ(f.points.rows(), 2);
  EXPECT_EQ(f.points(0, 0), 1.0f);
  EXPECT_EQ(f.points(0, 1), -2.0f);
  EXPECT_EQ(f.points(0, 2), 3.5f);
  EXPECT_EQ(f.points(1, 0), 2.0f);
  EXPECT_EQ(f.points(1, 2), 4.5f);
  EXPECT_EQ(f.extra_names, (Names{"ring", "t"}));
  EXPECT_EQ(f.extras(1, 0), 11.0f);
  EXPECT_EQ(f.extras(1, 1), -7.0f);
}

const char* kPcdHead = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";

TEST(PointFilePcd, PointsCountTheDataDoesNotHoldIsAnError) {
  TempDir dir;
  std::string s = std::string(kPcdHead) + "WIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA binary\n";
  const std::size_t start = s.size();
  for (int i = 0; i < 6; ++i) append(s, 1.0f);
  write_bytes(dir / "lie.pcd", s);
  expect_contains(error_of([&] { read_point_file(dir / "lie.pcd"); }),
                  {"lie.pcd: byte " + std::to_string(start) + ": ", "POINTS 3", "24 bytes"});
  write_bytes(dir / "lie2.pcd", std::string(kPcdHead) + "WIDTH 3\nPOINTS 3\nDATA ascii\n1 2 3\n");
  expect_contains(error_of([&] { read_point_file(dir / "lie2.pcd"); }),
                  {"lie2.pcd: line 9: ", "end of file after 1 of the 3 POINTS"});
  write_bytes(dir / "wh.pcd", std::string(kPcdHead) + "WIDTH 3\nHEIGHT 2\nPOINTS 3\nDATA ascii\n1 2 3\n");
  expect_contains(error_of([&] { read_point_file(dir / "wh.pcd"); }),
                  {"wh.pcd: line 8: ", "POINTS 3 differs from WIDTH x HEIGHT = 3 x 2"});
}

/// A DATA binary_compressed file as PCL writes it: the header, then uint32 compressed and uncompressed
/// sizes and the LZF-compressed field-major block (every x, then every y, ...), built here by hand.
std::string compressed_pcd(const std::string& header, const std::string& field_major) {
  std::string packed(field_major.size() + 64, '\0');
  const unsigned int size = lzf_compress(field_major.data(), static_cast<unsigned int>(field_major.size()), packed.data(),
                                         static_cast<unsigned int>(packed.size()));
  packed.resize(size);
  std::string out = header;
  for (std::uint32_t v : {static_cast<std::uint32_t>(size), static_cast<std::uint32_t>(field_major.size())})
    for (int b = 0; b < 4; ++b) out += static_cast<char>((v >> (8 * b)) & 0xff);
  return out + packed;
}

template <class T>
std::string bytes_of(const std::vector<T>& values) {
  return std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}

TEST(PointFilePcd, BinaryCompressedReadsAsPclWritesIt) {
  // 300 points (long enough for LZF back-references): x y z float, intensity uint16, ring uint8, and a
  // PCL padding field; field-major, as PCL's binary_compressed writer lays it out
  const std::size_t n = 300;
  std::vector<float> x(n), y(n), z(n);
  std::vector<std::uint16_t> intensity(n);
  std::vector<std::uint8_t> ring(n), pad(n, 0xAB);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = 0.5f * static_cast<float>(i);
    y[i] = -2.0f + 0.01f * static_cast<float>(i % 17);
    z[i] = 1.25f;
    intensity[i] = static_cast<std::uint16_t>(i * 7 % 1000);
    ring[i] = static_cast<std::uint8_t>(i % 32);
  }
  const std::string header = fmt::format(
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity ring _\nSIZE 4 4 4 2 1 1\nTYPE F F F U U U\nCOUNT 1 1 1 1 1 1\n"
      "WIDTH {}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {}\nDATA binary_compressed\n", n, n);
  TempDir dir;
  write_bytes(dir / "c.pcd", compressed_pcd(header, bytes_of(x) + bytes_of(y) + bytes_of(z) + bytes_of(intensity) +
                                                        bytes_of(ring) + bytes_of(pad)));
  const PointFile f = read_point_file(dir / "c.pcd");
  ASSERT_EQ(f.points.rows(), static_cast<Eigen::Index>(n));
  ASSERT_EQ(f.extra_names, (std::vector<std::string>{"intensity", "ring"}));
  for (std::size_t i = 0; i < n; ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    EXPECT_EQ(f.points(r, 0), x[i]);
    EXPECT_EQ(f.points(r, 1), y[i]);
    EXPECT_EQ(f.points(r, 2), z[i]);
    EXPECT_EQ(f.extras(r, 0), static_cast<float>(intensity[i]));
    EXPECT_EQ(f.extras(r, 1), static_cast<float>(ring[i]));
  }
}

TEST(PointFilePcd, BadCompressedDataSaysWhatIsWrong) {
  const std::string header = std::string(kPcdHead) + "WIDTH 2\nPOINTS 2\nDATA binary_compressed\n";
  const std::string block = bytes_of(std::vector<float>{1, 2, 3, 4, 5, 6});
  TempDir dir;
  auto error = [&](const std::string& bytes) {
    write_bytes(dir / "c.pcd", bytes);
    return error_of([&] { read_point_file(dir / "c.pcd"); });
  };
  expect_contains(error(header + std::string("\x10\0\0", 3)), {"c.pcd: byte ", "needs its two 4-byte sizes"});
  const std::string good = compressed_pcd(header, block);
  expect_contains(error(good.substr(0, good.size() - 3)), {"c.pcd: byte ", "more than the"});
  std::string wrong_size = good;
  wrong_size[header.size() + 4] = 20;  // uncompressed 20 bytes, not 2 x 12
  expect_contains(error(wrong_size), {"uncompressed size 20 is not POINTS 2 x 12 bytes per point"});
  std::string corrupt = good;
  for (std::size_t i = header.size() + 8; i < corrupt.size(); ++i) corrupt[i] = static_cast<char>(0xff);
  expect_contains(error(corrupt), {"does not decompress to the announced size"});
  EXPECT_NO_THROW(read_point_file((write_bytes(dir / "ok.pcd", good), dir / "ok.pcd")));
}

TEST(PointFilePcd, MalformedHeadersNameTheLineAndReason) {
  TempDir dir;
  const auto path = dir / "m.pcd";
  const auto check = [&](const std::string& text, std::initializer_list<std::string_view> parts) {
    write_bytes(path, text);
    expect_contains(error_of([&] { read_point_file(path); }), parts);
  };
  check("FIELDS x y z\nSIZE 4 4\n", {"m.pcd: line 2: ", "SIZE has 2 values but FIELDS (line 1) has 3"});
  check("FIELDS x y z\nSIZE 4 4 4\nTYPE F F X\nWIDTH 1\nDATA ascii\n1 2 3\n",
        {"m.pcd: line 3: ", "unsupported TYPE X"});
  check("FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nDATA ascii\n1 2\n", {"m.pcd: line 1: ", "no 'z' field"});
  check(std::string(kPcdHead) + "WIDTH 1\n", {"m.pcd: line 6: ", "end of file before the DATA line"});
  check(std::string(kPcdHead) + "WIDTH 1\nDATA ascii\n1 2 x\n", {"m.pcd: line 7: ", "point 0", "'x'"});
  check(std::string(kPcdHead) + "WIDTH 1\nDATA ascii\n1 2 3 4\n", {"m.pcd: line 7: ", "expected 3 values, got 4"});
  check(std::string(kPcdHead) + "WIDTH 1\nFOO 1\nDATA ascii\n1 2 3\n", {"m.pcd: line 6: ", "unknown PCD header"});
  check("", {"m.pcd: line 1: ", "end of file before the DATA line"});
  check(std::string(kPcdHead) + "WIDTH 1\nDATA ascii\n1 2 nan\n", {"m.pcd: point 0: ", "non-finite", "z"});
}

// ---- .npy ----------------------------------------------------------------------------------------

std::string npy(const std::string& dict, int major = 1) {
  std::string header = dict;
  const std::size_t pre = major == 1 ? 10 : 12;
  while ((pre + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string s = "\x93NUMPY";
  s += static_cast<char>(major);
  s += '\0';
  if (major == 1) append(s, static_cast<std::uint16_t>(header.size()));
  else append(s, static_cast<std::uint32_t>(header.size()));
  return s + header;
}

TEST(PointFileNpy, ReadsFloat32AndFloat64VersionOneAndTwo) {
  TempDir dir;
  std::string a = npy("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 4), }");
  for (float v : {1.0f, 2.0f, 3.0f, 0.5f, 4.0f, 5.0f, 6.0f, 0.25f}) append(a, v);
  write_bytes(dir / "a.npy", a);
  const PointFile f = read_point_file(dir / "a.npy");
  ASSERT_EQ(f.points.rows(), 2);
  EXPECT_EQ(f.points(1, 2), 6.0f);
  EXPECT_EQ(f.extra_names, (Names{"col3"}));
  EXPECT_EQ(f.extras(1, 0), 0.25f);

  std::string b = npy("{\"descr\":\"<f8\",\"fortran_order\":False,\"shape\":(1,3)}", 2);
  for (double v : {-1.5, 2.0, 1e-3}) append(b, v);
  write_bytes(dir / "b.npy", b);
  const PointFile g = read_point_file(dir / "b.npy");
  ASSERT_EQ(g.points.rows(), 1);
  EXPECT_EQ(g.points(0, 0), -1.5f);
  EXPECT_EQ(g.points(0, 2), 1e-3f);
  EXPECT_TRUE(g.extra_names.empty());
}

TEST(PointFileNpy, UnsupportedHeadersNameTheReason) {
  TempDir dir;
  const auto path = dir / "m.npy";
  const auto check = [&](const std::string& bytes, std::initializer_list<std::string_view> parts) {
    write_bytes(path, bytes);
    expect_contains(error_of([&] { read_point_file(path); }), parts);
  };
  const std::string data(1024, '\0');
  check(npy("{'descr': '<i4', 'fortran_order': False, 'shape': (2, 3), }") + data,
        {"m.npy: byte 10: ", "dtype '<i4' is not supported"});
  check(npy("{'descr': '>f4', 'fortran_order': False, 'shape': (2, 3), }") + data, {"dtype '>f4'"});
  check(npy("{'descr': '<f4', 'fortran_order': True, 'shape': (2, 3), }") + data,
        {"m.npy: byte 10: ", "fortran_order True is not supported"});
  check(npy("{'descr': '<f4', 'fortran_order': False, 'shape': (6,), }") + data,
        {"m.npy: byte 10: ", "shape (6,) is not (N, K) with K >= 3"});
  check(npy("{'descr': '<f4', 'fortran_order': False, 'shape': (3, 2), }") + data, {"shape (3, 2)"});
  check(npy("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3, 1), }") + data, {"shape (2, 3, 1)"});
  check("NUMPY", {"m.npy: byte 0: ", "not a .npy file"});
  // a TULIP-style 64 x 1024 range image is refused, not read as 64 points
  check(npy("{'descr': '<f4', 'fortran_order': False, 'shape': (64, 1024), }") + std::string(64 * 1024 * 4, '\0'),
        {"m.npy: byte 10: ", "shape (64, 1024) has 1024 columns", "looks like a range image"});
  check(npy("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 17), }") + std::string(2 * 17 * 4, '\0'),
        {"has 17 columns"});
  std::string v3 = npy("{'descr': '<f4', 'fortran_order': False, 'shape': (1, 3), }", 2);
  v3[6] = 3;
  check(v3 + data, {"m.npy: byte 6: ", "version 3.0 is not supported"});
  check(npy("{'descr': '<f4', 'fortran_order': False, 'shape': (1, x), }") + data,
        {"m.npy: byte ", "expected a non-negative integer in the shape"});
}

TEST(PointFileNpy, ShapeThatLiesAboutTheCountIsAnError) {
  TempDir dir;
  std::string s = npy("{'descr': '<f4', 'fortran_order': False, 'shape': (100, 3), }");
  const std::size_t start = s.size();
  for (int i = 0; i < 3 * 99 + 2; ++i) append(s, 1.0f);
  write_bytes(dir / "lie.npy", s);
  expect_contains(error_of([&] { read_point_file(dir / "lie.npy"); }),
                  {"lie.npy: byte " + std::to_string(start) + ": ", "shape (100, 3)", "1196 bytes"});
  std::string t = npy("{'descr': '<f4', 'fortran_order': False, 'shape': (1, 3), }");
  t.resize(t.size() - 20);  // the header itself is cut
  write_bytes(dir / "cut.npy", t);
  expect_contains(error_of([&] { read_point_file(dir / "cut.npy"); }),
                  {"cut.npy: byte 8: ", "header length 118 runs past the end"});
}

}  // namespace
}  // namespace pcdist::lidar

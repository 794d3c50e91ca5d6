// Point files: dispatcher, .xyz/.txt and .bin readers, KITTI scans, common error cases.
#include "pcdist/lidar/point_file.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "lidar/test_point_file_support.hpp"
#include "support/kitti.hpp"

namespace pcdist::lidar {
namespace {

using pcdist::testing::append;
using pcdist::testing::error_of;
using pcdist::testing::expect_contains;
using pcdist::testing::TempDir;
using pcdist::testing::write_bytes;

TEST(PointFileFormat, ParsesNamesAndPrintsThem) {
  EXPECT_EQ(parse_file_format("bin"), FileFormat::bin);
  EXPECT_EQ(parse_file_format("PLY"), FileFormat::ply);
  EXPECT_EQ(parse_file_format(".pcd"), FileFormat::pcd);
  EXPECT_EQ(parse_file_format("txt"), FileFormat::xyz);
  EXPECT_EQ(parse_file_format("xyz"), FileFormat::xyz);
  EXPECT_EQ(parse_file_format("npy"), FileFormat::npy);
  EXPECT_EQ(parse_file_format("auto"), FileFormat::automatic);
  for (auto f : {FileFormat::automatic, FileFormat::bin, FileFormat::ply, FileFormat::pcd, FileFormat::xyz,
                 FileFormat::npy}) {
    EXPECT_EQ(parse_file_format(to_string(f)), f);
  }
  const auto msg = error_of<std::invalid_argument>([] { parse_file_format("las"); });
  expect_contains(msg, {"'las'", "unknown point-file format"});
}

TEST(PointFileFormat, FromPathUsesTheExtensionCaseInsensitively) {
  EXPECT_EQ(format_from_path("a/b/000001.BIN"), FileFormat::bin);
  EXPECT_EQ(format_from_path("scan.pcd.bin"), FileFormat::bin);
  EXPECT_EQ(format_from_path("x.Txt"), FileFormat::xyz);
  const auto msg = error_of<std::invalid_argument>([] { format_from_path("dir.v2/scan.las"); });
  expect_contains(msg, {"dir.v2/scan.las", "unknown point-file extension", "'.las'"});
}

TEST(PointFileErrors, UnknownExtensionNamesTheFile) {
  TempDir dir;
  const auto path = dir / "scan.las";
  write_bytes(path, "1 2 3\n");
  const auto msg = error_of<std::invalid_argument>([&] { read_point_file(path); });
  expect_contains(msg, {path.string(), "unknown point-file extension", "'.las'"});
  // an explicit format overrides the extension
  EXPECT_EQ(read_point_file(path, {.format = FileFormat::xyz}).points.rows(), 1);
}

TEST(PointFileErrors, MissingFileSaysCannotOpen) {
  TempDir dir;
  const auto path = dir / "nope.bin";
  const auto msg = error_of([&] { read_point_file(path); });
  EXPECT_EQ(msg, path.string() + ": cannot open: No such file or directory");
}

TEST(PointFileErrors, DirectorySaysCannotOpen) {
  TempDir dir;
  std::filesystem::create_directory(dir / "d.bin");
  const auto msg = error_of([&] { read_point_file(dir / "d.bin"); });
  expect_contains(msg, {"d.bin: cannot open: Is a directory"});
}

TEST(PointFileErrors, EmptyFileIsAnEmptyCloud) {
  TempDir dir;
  for (const char* leaf : {"e.bin", "e.xyz", "e.txt"}) {
    write_bytes(dir / leaf, "");
    const auto msg = error_of([&] { read_point_file(dir / leaf); });
    expect_contains(msg, {(dir / leaf).string() + ": ", "empty cloud", "no points"});
  }
  write_bytes(dir / "c.xyz", "# only a comment\n\n   \n");
  expect_contains(error_of([&] { read_point_file(dir / "c.xyz"); }), {"c.xyz", "empty cloud"});
}

TEST(PointFileErrors, BadBinFieldsIsAnInvalidArgument) {
  TempDir dir;
  write_bytes(dir / "a.bin", std::string(24, '\0'));
  const auto msg = error_of<std::invalid_argument>([&] { read_point_file(dir / "a.bin", {.bin_fields = 2}); });
  expect_contains(msg, {"a.bin", "bin_fields", "got 2"});
}

TEST(PointFileBuffer, ParsesBytesInMemoryWithTheFormatFromTheName) {
  const PointFile f = read_point_buffer("1 2 3\n4 5 6\n", {}, "mem.xyz");
  ASSERT_EQ(f.points.rows(), 2);
  EXPECT_EQ(f.points(1, 2), 6.0f);
  EXPECT_EQ(read_point_buffer("1 2 3\n", {.format = FileFormat::xyz}).points.rows(), 1);
  expect_contains(error_of([] { read_point_buffer("1 2 x\n", {}, "mem.txt"); }), {"mem.txt: line 1: "});
  expect_contains(error_of<std::invalid_argument>([] { read_point_buffer("1 2 3\n"); }),
                  {"<buffer>: unknown point-file extension"});
}

// The committed fuzz seeds are valid files (fuzz/corpus/<format>/; .bin seeds carry a leading
// byte that picks the record size, 3 + byte % 8 floats).
TEST(PointFileBuffer, FuzzSeedCorpusReads) {
  const auto root = std::filesystem::path(PCDIST_SOURCE_DIR) / "fuzz" / "corpus";
  if (!std::filesystem::is_directory(root)) GTEST_SKIP() << "no seed corpus at " << root.string();
  int count = 0;
  for (const char* fmt : {"bin", "ply", "pcd", "xyz", "npy"}) {
    for (const auto& entry : std::filesystem::directory_iterator(root / fmt)) {
      std::ifstream in(entry.path(), std::ios::binary);
      std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      ReadOptions options{.format = parse_file_format(fmt)};
      std::string_view view = bytes;
      if (options.format == FileFormat::bin) {
        ASSERT_FALSE(view.empty());
        options.bin_fields = 3 + static_cast<unsigned char>(view[0]) % 8;
        view.remove_prefix(1);
      }
      EXPECT_EQ(read_point_buffer(view, options, entry.path().string()).points.rows(), 3) << entry.path();
      ++count;
    }
  }
  EXPECT_GE(count, 10);
}

// ---- .xyz / .txt -----------------------------------------------------------------------------

TEST(PointFileXyz, ReadsPointsCommentsBlankLinesAndExtras) {
  TempDir dir;
  const auto path = dir / "a.txt";
  write_bytes(path,
              "# a comment\n"
              "\n"
              "1 2 3 0.5 7\n"
              "  -1.5\t+2e-1   3.25 1 8   # trailing comment\r\n"
              "\n"
              "4 5 6 2 9");  // no final newline
  const PointFile f = read_point_file(path);
  ASSERT_EQ(f.points.rows(), 3);
  EXPECT_EQ(f.points(0, 0), 1.0f);
  EXPECT_EQ(f.points(1, 0), -1.5f);
  EXPECT_EQ(f.points(1, 1), 0.2f);
  EXPECT_EQ(f.points(1, 2), 3.25f);
  EXPECT_EQ(f.points(2, 2), 6.0f);
  ASSERT_EQ(f.extra_names, (std::vector<std::string>{"col3", "col4"}));
  ASSERT_EQ(f.extras.rows(), 3);
  ASSERT_EQ(f.extras.cols(), 2);
  EXPECT_EQ(f.extras(0, 0), 0.5f);
  EXPECT_EQ(f.extras(1, 1), 8.0f);
  EXPECT_EQ(f.extras(2, 1), 9.0f);
}

TEST(PointFileXyz, HeaderCommentNamesTheExtras) {
  TempDir dir;
  write_bytes(dir / "h.xyz", "# x y z intensity ring\n1 2 3 4 5\n");
  const PointFile f = read_point_file(dir / "h.xyz");
  EXPECT_EQ(f.extra_names, (std::vector<std::string>{"intensity", "ring"}));
  // a header comment with the wrong number of names is only a comment
  write_bytes(dir / "g.xyz", "# x y z intensity\n1 2 3 4 5\n");
  EXPECT_EQ(read_point_file(dir / "g.xyz").extra_names, (std::vector<std::string>{"col3", "col4"}));
}

TEST(PointFileXyz, ThreeColumnsHaveNoExtras) {
  TempDir dir;
  write_bytes(dir / "p.xyz", "0 0 0\n1 1 1\n");
  const PointFile f = read_point_file(dir / "p.xyz");
  EXPECT_EQ(f.points.rows(), 2);
  EXPECT_TRUE(f.extra_names.empty());
  EXPECT_EQ(f.extras.cols(), 0);
  EXPECT_EQ(read_cloud(dir / "p.xyz").rows(), 2);
}

TEST(PointFileXyz, BadLineNamesTheLineAndTheToken) {
  TempDir dir;
  const auto path = dir / "bad.xyz";
  write_bytes(path, "# header\n1 2 3\n4 five 6\n");
  expect_contains(error_of([&] { read_point_file(path); }),
                  {path.string() + ": line 3: ", "column 2", "not a number", "'five'"});
  write_bytes(path, "1 2 3\n4 5\n");
  expect_contains(error_of([&] { read_point_file(path); }),
                  {path.string() + ": line 2: ", "expected 3 columns", "got 2"});
  write_bytes(path, "\n1 2\n");
  expect_contains(error_of([&] { read_point_file(path); }),
                  {path.string() + ": line 2: ", "at least 3 columns"});
  write_bytes(path, "1 2 3\n1 2 3 4\n");
  expect_contains(error_of([&] { read_point_file(path); }), {": line 2: ", "expected 3 columns", "got 4"});
  write_bytes(path, "1 2 3x\n");
  expect_contains(error_of([&] { read_point_file(path); }), {": line 1: ", "column 3", "'3x'"});
}

TEST(PointFileXyz, NanCoordinateNamesThePointIndex) {
  TempDir dir;
  const auto path = dir / "nan.xyz";
  write_bytes(path, "1 2 3\n4 5 6\n7 nan 9\n");
  expect_contains(error_of([&] { read_point_file(path); }),
                  {path.string() + ": point 2: ", "non-finite", "y"});
  write_bytes(path, "1 2 inf\n");
  expect_contains(error_of([&] { read_point_file(path); }), {": point 0: ", "non-finite", "z"});
  write_bytes(path, "1 2 1e60\n");  // overflows float32
  expect_contains(error_of([&] { read_point_file(path); }), {": point 0: ", "non-finite", "z"});
  // NaN in an extra column is data, not an error
  write_bytes(path, "1 2 3 nan\n");
  EXPECT_TRUE(std::isnan(read_point_file(path).extras(0, 0)));
}

// ---- .bin --------------------------------------------------------------------------------------

TEST(PointFileBin, ReadsKittiRecords) {
  TempDir dir;
  std::string bytes;
  for (float v : {1.0f, 2.0f, 3.0f, 0.25f, -4.0f, 5.5f, 6.0f, 0.75f}) append(bytes, v);
  write_bytes(dir / "k.bin", bytes);
  const PointFile f = read_point_file(dir / "k.bin");
  ASSERT_EQ(f.points.rows(), 2);
  EXPECT_EQ(f.points(1, 0), -4.0f);
  EXPECT_EQ(f.points(1, 1), 5.5f);
  EXPECT_EQ(f.extra_names, (std::vector<std::string>{"reflectance"}));
  EXPECT_EQ(f.extras(0, 0), 0.25f);
  EXPECT_EQ(f.extras(1, 0), 0.75f);
  // the same 32 bytes as x y z records: not a multiple of 12 bytes
  const auto msg = error_of([&] { read_point_file(dir / "k.bin", {.bin_fields = 3}); });
  expect_contains(msg, {"k.bin: byte 24: ", "32 bytes", "record size 12 bytes", "3 float32 fields"});
}

TEST(PointFileBin, FiveFieldsAreIntensityAndRing) {
  TempDir dir;
  std::string bytes;
  for (float v : {1.0f, 2.0f, 3.0f, 10.0f, 31.0f}) append(bytes, v);
  write_bytes(dir / "n.pcd.bin", bytes);
  const PointFile f = read_point_file(dir / "n.pcd.bin", {.bin_fields = 5});
  EXPECT_EQ(f.extra_names, (std::vector<std::string>{"intensity", "ring"}));
  EXPECT_EQ(f.extras(0, 1), 31.0f);
  const PointFile g = read_point_file(dir / "n.pcd.bin", {.format = FileFormat::bin, .bin_fields = 5});
  EXPECT_EQ(g.points(0, 2), 3.0f);
}

TEST(PointFileBin, TruncatedFileNamesSizeAndRecordSize) {
  TempDir dir;
  const auto path = dir / "t.bin";
  write_bytes(path, std::string(16 * 3 + 7, '\0'));
  const auto msg = error_of([&] { read_point_file(path); });
  expect_contains(msg, {path.string() + ": byte 48: ", "55 bytes", "record size 16 bytes"});
}

TEST(PointFileBin, NanCoordinateNamesThePointIndex) {
  TempDir dir;
  std::string bytes;
  for (float v : {1.0f, 2.0f, 3.0f, 0.0f, 1.0f, 2.0f, std::numeric_limits<float>::quiet_NaN(), 0.0f})
    append(bytes, v);
  write_bytes(dir / "nan.bin", bytes);
  expect_contains(error_of([&] { read_point_file(dir / "nan.bin"); }), {"nan.bin: point 1: ", "non-finite", "z"});
}

// ---- real KITTI scans --------------------------------------------------------------------------

TEST(PointFileKitti, ScanHasSizeOver16PointsAndTheRawFirstPoint) {
  const auto dir = pcdist::testing::kitti_dir();
  const auto path = dir / "000000.bin";
  PCDIST_REQUIRE_KITTI("000000.bin");
  const auto size = std::filesystem::file_size(path);
  const PointFile f = read_point_file(path);
  EXPECT_EQ(static_cast<std::uintmax_t>(f.points.rows()), size / 16);
  EXPECT_GT(f.points.rows(), 10000);
  std::ifstream in(path, std::ios::binary);
  float raw[4];
  in.read(reinterpret_cast<char*>(raw), sizeof raw);
  ASSERT_TRUE(in);
  EXPECT_EQ(f.points(0, 0), raw[0]);
  EXPECT_EQ(f.points(0, 1), raw[1]);
  EXPECT_EQ(f.points(0, 2), raw[2]);
  EXPECT_EQ(f.extras(0, 0), raw[3]);
  EXPECT_EQ(f.extra_names, (std::vector<std::string>{"reflectance"}));
}

TEST(PointFileKitti, EveryScanReads) {
  const auto dir = pcdist::testing::kitti_dir();
  PCDIST_REQUIRE_KITTI("000000.bin");
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".bin") continue;
    const Cloud c = read_cloud(entry.path());
    EXPECT_EQ(static_cast<std::uintmax_t>(c.rows()), entry.file_size() / 16) << entry.path();
    ++count;
  }
  EXPECT_EQ(count, 8) << "the eight KITTI sample scans in " << dir.string();
}

}  // namespace
}  // namespace pcdist::lidar

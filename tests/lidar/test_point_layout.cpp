// Point layouts: --ring-field renames a record column "ring"; warnings for a .bin that reads but looks misread.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pcdist/lidar/point_file.hpp"
#include "test_point_file_support.hpp"

namespace pcdist::lidar {
namespace {

using testing::append;

/// `n` records of 5 floats: x = 1.5 + i, y = 0.25, z = -1.75, intensity 40, ring i % 8.
std::string five_field_records(int n) {
  std::string bytes;
  for (int i = 0; i < n; ++i)
    for (const float v : {1.5f + static_cast<float>(i), 0.25f, -1.75f, 40.0f, static_cast<float>(i % 8)}) append(bytes, v);
  return bytes;
}

TEST(PointLayout, RingFieldNamesTheColumnRing) {
  const std::string bytes = five_field_records(10);
  ReadOptions o;
  o.bin_fields = 5;
  o.ring_field = 3;  // the intensity column, as a ring column
  const PointFile f = read_point_buffer(bytes, o, "s.bin");
  EXPECT_EQ(f.extra_names, (std::vector<std::string>{"ring", "col4"}));
  EXPECT_EQ(f.extras(0, 0), 40.0f);
  o.ring_field = 4;
  EXPECT_EQ(read_point_buffer(bytes, o, "s.bin").extra_names, (std::vector<std::string>{"intensity", "ring"}));
  o.ring_field = 5;
  testing::expect_contains(testing::error_of<std::invalid_argument>([&] { (void)read_point_buffer(bytes, o, "s.bin"); }),
                           {"s.bin", "ring field 5 is not an extra column", "fields 3..4"});
}

TEST(PointLayout, WarnsAboutAFiveFieldFileReadAsFour) {
  // 8 records of 5 floats = 160 bytes = 10 records of 4. Read as 4, float 4k + c of the stream (field (4k + c) mod 5
  // of point (4k + c) / 5) lands in column c of record k. By hand: each of x, y, z gets 2 intensities (40) and 2
  // ring ids, 4 of 10 small integers (one ring id of each is non-zero); "reflectance" gets z = -1.75 (twice).
  const std::string bytes = five_field_records(8);
  std::vector<std::string> warnings;
  ReadOptions o;
  o.warn = [&](const std::string& w) { warnings.push_back(w); };
  const PointFile f = read_point_buffer(bytes, o, "n.bin");
  ASSERT_EQ(f.points.rows(), 10);
  ASSERT_EQ(warnings.size(), 4u);
  testing::expect_contains(warnings[0], {"n.bin", "'reflectance' ranges over [-1.75, "});
  testing::expect_contains(warnings[1], {"n.bin", "4 of 10 values of coordinate x are small integers"});
  testing::expect_contains(warnings[2], {"4 of 10 values of coordinate y"});
  testing::expect_contains(warnings[3], {"4 of 10 values of coordinate z"});
  // an intensity far outside [0, 255]
  std::string wide;
  for (int i = 0; i < 4; ++i)
    for (const float v : {1.5f, 0.25f, -1.75f, 5000.0f}) append(wide, v);
  warnings.clear();
  (void)read_point_buffer(wide, o, "w.bin");
  ASSERT_EQ(warnings.size(), 1u);
  testing::expect_contains(warnings[0], {"w.bin", "'reflectance' ranges over [5000, 5000]", "far outside [0, 255]"});
  // read right, no warning
  warnings.clear();
  o.bin_fields = 5;
  (void)read_point_buffer(bytes, o, "n.bin");
  EXPECT_TRUE(warnings.empty()) << warnings[0];
}

}  // namespace
}  // namespace pcdist::lidar

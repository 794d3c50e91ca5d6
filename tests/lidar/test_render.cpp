// Rendering: image sizes, PNG signature and IHDR, colour modes, rings from firing order.

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "pcdist/lidar/render.hpp"
#include "pcdist/lidar/simulator.hpp"
#include "test_point_file_support.hpp"

namespace pcdist::testing {
namespace {

using namespace pcdist::lidar;

std::uint32_t be32(const std::string& b, std::size_t at) {
  return (static_cast<std::uint32_t>(static_cast<unsigned char>(b[at])) << 24) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 1])) << 16) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 2])) << 8) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 3]));
}

/// Checks the PNG signature and the IHDR chunk (first, 13 bytes, 8-bit RGB) and returns (width, height).
std::pair<std::uint32_t, std::uint32_t> png_size(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  const std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_GT(b.size(), 33u);
  if (b.size() <= 33) return {0, 0};
  EXPECT_EQ(b.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(be32(b, 8), 13u);
  EXPECT_EQ(b.substr(12, 4), "IHDR");
  EXPECT_EQ(static_cast<int>(b[24]), 8);  // bit depth
  EXPECT_EQ(static_cast<int>(b[25]), 2);  // colour type RGB
  return {be32(b, 16), be32(b, 20)};
}

class Render : public ::testing::Test {
 protected:
  TempDir dir;
  PointFile scan = simulate_street(hdl64_sensor(), 1).to_point_file();
};

TEST_F(Render, WritesAPngOfTheRequestedSize) {
  for (const auto view : {RenderView::bev, RenderView::range, RenderView::both}) {
    for (const auto color : {RenderColor::height, RenderColor::ring, RenderColor::range}) {
      const Image img = render_scan(scan, {.view = view, .color = color, .width = 320, .height = 200});
      ASSERT_EQ(img.width, 320);
      ASSERT_EQ(img.height, 200);
      ASSERT_EQ(img.rgb.size(), 320u * 200u * 3u);
      std::size_t lit = 0;
      for (std::size_t i = 0; i < img.rgb.size(); i += 3) lit += (img.rgb[i] | img.rgb[i + 1] | img.rgb[i + 2]) != 0;
      EXPECT_GT(lit, 2000u) << "mostly black picture";
    }
  }
  const auto path = dir / "scan.png";
  write_png(path, render_scan(scan, {.view = RenderView::both, .width = 640, .height = 480}));
  const auto [w, h] = png_size(path);
  EXPECT_EQ(w, 640u);
  EXPECT_EQ(h, 480u);
}

TEST_F(Render, DefaultHeightsFollowTheView) {
  EXPECT_EQ(render_scan(scan, {.view = RenderView::bev, .width = 256}).height, 256);
  EXPECT_EQ(render_scan(scan, {.view = RenderView::range, .width = 256}).height, 64);
  EXPECT_EQ(render_scan(scan, {.view = RenderView::both, .width = 256}).height, 320);
}

TEST_F(Render, RingsFromTheExtraOrFromFiringOrder) {
  const std::vector<int> from_extra = display_rings(scan);
  PointFile bare;
  bare.points = scan.points;  // no extras: rings from azimuth jumps
  const std::vector<int> from_order = display_rings(bare);
  ASSERT_EQ(from_extra.size(), from_order.size());
  // firing order numbers the rings that have points 0, 1, 2, ...; same partition as the beam index
  for (std::size_t i = 1; i < from_extra.size(); ++i)
    ASSERT_EQ(from_extra[i] != from_extra[i - 1], from_order[i] != from_order[i - 1]) << i;
}

TEST_F(Render, BadInput) {
  EXPECT_THROW(render_scan(PointFile{}), std::invalid_argument);
  EXPECT_THROW(render_scan(scan, {.width = 8}), std::invalid_argument);
  EXPECT_THROW(parse_render_view("side"), std::invalid_argument);
  EXPECT_THROW(parse_render_color("rainbow"), std::invalid_argument);
  EXPECT_THROW(write_png("/nonexistent-dir/x.png", render_scan(scan, {.width = 64})), std::runtime_error);
}

}  // namespace
}  // namespace pcdist::testing

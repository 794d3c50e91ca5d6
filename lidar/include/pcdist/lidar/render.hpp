#pragma once
/// @file render.hpp
/// Pictures of a scan for people: bird's-eye view (BEV) and range-image view, coloured by height, ring or
/// range, written as PNG (libpng).

#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

#include "pcdist/lidar/point_file.hpp"

namespace pcdist::lidar {

enum class RenderView { bev, range, both };
enum class RenderColor { height, ring, range };
/// "bev" "range" "both" / "height" "ring" "range"; throw std::invalid_argument naming the value.
RenderView parse_render_view(std::string_view name);
RenderColor parse_render_color(std::string_view name);

struct RenderOptions {
  RenderView view = RenderView::both;
  RenderColor color = RenderColor::height;
  int width = 1024;
  int height = 0;  ///< 0: bev width x width, range width x width/4, both width x (width + width/4)
};

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< height rows of width RGB triples, top row first
};

/// Ring per point: assign_rings(file, RingSource::automatic) — the "ring" extra when present, else
/// rings_from_firing_order (lidar/rings.hpp). N entries.
std::vector<int> display_rings(const PointFile& file);

/// Draws the scan. BEV: x forward is up, y left is left, equal scale on both axes, fitted to the 0.5 %..99.5 %
/// extent of the points. Range view: rows = rings (top ring on top), columns = azimuth (left = +y side),
/// over the azimuth span of the points. Colour: height (z, turbo map over the 2 %..98 % range), ring (cyclic
/// palette) or range (turbo over 0..max range). Black background.
/// @throws std::invalid_argument for an empty cloud or width/height out of [16, 8192].
Image render_scan(const PointFile& file, const RenderOptions& options = {});

/// Writes an 8-bit RGB PNG. @throws std::runtime_error naming the file when it cannot be written.
void write_png(const std::filesystem::path& path, const Image& image);

}  // namespace pcdist::lidar

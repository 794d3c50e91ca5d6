#pragma once
// The flags of how a command reads point files: --fields N (floats per .bin record), --ring-field K (the record's
// column of ring ids) and --range-image SENSOR_OR_JSON (every .npy input is an H x W range image).

#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "pcdist/lidar/point_file.hpp"

namespace pcdist::cli {

struct PointReadFlags {
  int fields = 4;           ///< --fields: floats per point in .bin files (KITTI 4, nuScenes 5)
  int ring_field = -1;      ///< --ring-field: 0-based column holding ring ids (x y z = 0 1 2); -1: the format's names
  std::string range_image;  ///< --range-image: a projection name (kitti, hdl64, waymo64, hdl32) or a JSON beam table
};

/// Adds --fields (unless add_fields is false: the command binds its own), --ring-field and --range-image.
void add_point_read_flags(CLI::App* command, PointReadFlags& flags, bool add_fields = true);

/// The lidar::ReadOptions of the flags; layout warnings go to stderr as "pcdist <command>: warning: ...".
/// @throws UsageError for --fields outside [3, 4096] or --ring-field < 3 (other than -1); what
///   lidar::range_projection throws for an unknown projection or a bad JSON file.
lidar::ReadOptions read_options(const PointReadFlags& flags, std::string_view command);

}  // namespace pcdist::cli

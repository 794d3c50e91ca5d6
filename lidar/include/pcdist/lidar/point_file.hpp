#pragma once
/// @file point_file.hpp
/// Reading and writing point-cloud files: one reader, chosen by extension or by name.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "pcdist/cloud.hpp"

namespace pcdist::lidar {

enum class FileFormat {
  automatic,  ///< from the extension: .bin .ply .pcd .xyz .txt .npy
  bin,        ///< raw little-endian float32 records, ReadOptions::bin_fields floats per point (KITTI: 4)
  ply,        ///< ascii or binary_little_endian PLY
  pcd,        ///< ascii or binary PCD (not binary_compressed)
  xyz,        ///< text: x y z per line, extra columns kept as extras; '#' comments and blank lines skipped
  npy,        ///< NumPy .npy, float32/float64, shape (N, >=3), C order
};

/// "bin", "ply", ... ; throws std::invalid_argument naming the unknown value.
FileFormat parse_file_format(std::string_view name);
std::string_view to_string(FileFormat format);

/// The format for a path's extension (case-insensitive): .bin .ply .pcd .xyz .txt .npy.
/// @throws std::invalid_argument "<path>: unknown point-file extension ..." for any other.
FileFormat format_from_path(const std::filesystem::path& path);

struct ReadOptions {
  FileFormat format = FileFormat::automatic;
  int bin_fields = 4;  ///< floats per point in .bin files (KITTI 4, nuScenes 5); x y z are the first 3
};

/// Points and any further per-point attributes (intensity, ring, ...), in file order.
struct PointFile {
  Cloud points;                           ///< N by 3
  std::vector<std::string> extra_names;   ///< names of the further columns
  Eigen::MatrixXf extras;                 ///< N by extra_names.size()
};

/// Reads a point file. The points are checked: NaN/Inf coordinates are an error.
/// @throws std::runtime_error "<path>: <position>: <reason>" for a missing, unreadable, truncated or
///   malformed file (position = "line L" for text, "byte B" for binary, "point I" for a non-finite
///   coordinate), and for an empty cloud; "<path>: cannot open: <strerror>" for a missing file.
/// @throws std::invalid_argument for bin_fields < 3 or an unknown extension.
/// @note extras: .xyz columns 3.. ("col3", ... or the names of a "# x y z a b" header comment),
///   .bin fields 3.. ("reflectance" for 4 fields, "intensity" "ring" for 5, else "col3", ...),
///   .ply/.pcd the further vertex properties / fields by name, .npy columns 3.. ("col3", ...).
PointFile read_point_file(const std::filesystem::path& path, const ReadOptions& options = {});

/// Parses a point file held in memory: what read_point_file does after reading the bytes.
/// @param bytes the whole file content
/// @param options with FileFormat::automatic the format comes from the extension of `name`
/// @param name used in error messages (and for the extension)
/// @throws std::runtime_error "<name>: <position>: <reason>" as read_point_file;
///   std::invalid_argument for a bad option or an unknown extension.
/// @note thread safe; linear in the size of the input. The fuzz targets (fuzz/) call this.
PointFile read_point_buffer(std::string_view bytes, const ReadOptions& options = {},
                            std::string_view name = "<buffer>");

/// read_point_file(path, options).points
Cloud read_cloud(const std::filesystem::path& path, const ReadOptions& options = {});

/// Writes points (and extras where the format can hold them) as .bin (float32 x y z + extras),
/// .ply (binary little endian) or .xyz (text). Format from the extension unless given.
/// @throws std::runtime_error naming the file on I/O failure or an unsupported format.
void write_point_file(const std::filesystem::path& path, const PointFile& file,
                      FileFormat format = FileFormat::automatic);

}  // namespace pcdist::lidar

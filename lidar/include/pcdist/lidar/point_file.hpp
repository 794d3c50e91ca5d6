#pragma once
/// @file point_file.hpp
/// Reading and writing point-cloud files: one reader, chosen by extension or by name.

#include <filesystem>
#include <functional>
#include <memory>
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
  npy,        ///< NumPy .npy, float32/float64, C order: points (N, K), 3 <= K <= 16; or, declared, a range image (H, W)
};

struct RangeProjection;  // range_projection.hpp

/// "bin", "ply", ... ; throws std::invalid_argument naming the unknown value.
FileFormat parse_file_format(std::string_view name);
std::string_view to_string(FileFormat format);

/// The format for a path's extension (case-insensitive): .bin .ply .pcd .xyz .txt .npy.
/// @throws std::invalid_argument "<path>: unknown point-file extension ..." for any other.
FileFormat format_from_path(const std::filesystem::path& path);

struct ReadOptions {
  FileFormat format = FileFormat::automatic;
  int bin_fields = 4;  ///< floats per point in .bin files (KITTI 4, nuScenes 5); x y z are the first 3
  /// Set: every .npy file is an H x W range image of this projection, read as its points with a "ring"
  /// extra = the row (range_projection.hpp, points_from_range_image). Unset: a .npy holds points.
  std::shared_ptr<const RangeProjection> range_image;
  /// >= 3: column `ring_field` of each record (0-based: x y z are 0 1 2) holds ring ids; its extra is
  /// named "ring" (an extra already named "ring" elsewhere becomes "col<k>"). -1: the format's names.
  int ring_field = -1;
  /// Set: called with "<name>: <reason>" for a .bin file whose layout looks wrong (point_layout_warnings; the
  /// other formats name their columns).
  std::function<void(const std::string&)> warn;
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
/// @throws std::invalid_argument for bin_fields < 3, a ring_field that is not an extra column, or an
///   unknown extension.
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

/// Warnings about a point layout that reads but looks misread (a wrong field count, a ring column read as a
/// coordinate), each "<name>: <reason>":
///  - a "reflectance"/"intensity" extra with a value outside [-1, 1000] (KITTI stores [0, 1], nuScenes
///    and most PCD files [0, 255]); a record of more fields read as fewer puts coordinates there;
///  - a coordinate column of which at least 10 % are integers in [0, 256), not all 0 (ring ids: the
///    record has more fields than were read, or the fields are in another order).
std::vector<std::string> point_layout_warnings(const PointFile& file, std::string_view name);

/// read_point_file(path, options).points
Cloud read_cloud(const std::filesystem::path& path, const ReadOptions& options = {});

/// How write_point_file writes a file.
struct WriteOptions {
  FileFormat format = FileFormat::automatic;  ///< automatic: from the extension (.bin .ply .pcd .xyz .txt)
  /// floats per point in .bin files, x y z first; the further fields are those read_point_file names
  /// for this count: "reflectance" (4, KITTI), "intensity" "ring" (5, nuScenes), "col3" ... otherwise
  int bin_fields = 4;
};

/// Writes a point file that read_point_file reads back without options (.bin: with the same
/// bin_fields), points bit for bit:
/// - .bin: options.bin_fields float32 per point, little endian: x y z, then each field named as
///   read_point_file names it for that count, taken from the extra of that name ("reflectance" and
///   "intensity" stand for each other; 0 when the cloud has neither). Other extras are not written:
///   readers then find rings from the firing order (lidar::assign_rings does when there is no column).
/// - .ply: binary little endian, a float vertex property per extra (a "ring" extra as property "ring").
/// - .pcd: DATA binary, a field F 4 COUNT 1 per extra, WIDTH N HEIGHT 1.
/// - .xyz/.txt: a "# x y z <extra names>" header line, then one point per line, each float printed
///   as the shortest decimal that reads back as the same float32 (so text round trips are exact).
/// Extra names are made readable by every reader: whitespace and '#' become '_', an empty name (or
/// "_" in .pcd, PCL's padding) becomes "col<k>".
/// @param path the file to write (replaced if it exists)
/// @param file N by 3 points; extras N by extra_names.size() (or no extras at all)
/// @param options the format (default: from the extension) and the .bin field count
/// @throws std::invalid_argument for extras whose shape does not match, bin_fields outside [3, 4096],
///   a .bin field other than reflectance/intensity the cloud has no extra for ("<path>: ... needs an
///   extra 'ring'"), or an unknown extension; std::runtime_error naming the file on I/O failure or
///   for a format without a writer (.npy).
/// @note The whole file is encoded in memory first; linear in N.
void write_point_file(const std::filesystem::path& path, const PointFile& file, const WriteOptions& options = {});

/// write_point_file(path, file, {.format = format}).
void write_point_file(const std::filesystem::path& path, const PointFile& file, FileFormat format);

}  // namespace pcdist::lidar

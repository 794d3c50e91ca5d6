// .bin: raw little-endian float32 records of `fields` floats, x y z first (KITTI: x y z reflectance).
#include <algorithm>
#include <string>
#include <vector>

#include "point_file_internal.hpp"

namespace pcdist::lidar::detail {

namespace {

/// Names of the fields after x y z in a record of `fields` floats, as readers and writers agree.
std::vector<std::string> bin_field_names(std::size_t fields) {
  if (fields == 4) return {"reflectance"};
  if (fields == 5) return {"intensity", "ring"};
  return column_names(3, fields);
}

/// Column of the extra named `name` in `file`, -1 if there is none.
Eigen::Index extra_column(const PointFile& file, std::string_view name) {
  const auto it = std::find(file.extra_names.begin(), file.extra_names.end(), name);
  return it == file.extra_names.end() ? -1 : static_cast<Eigen::Index>(it - file.extra_names.begin());
}

bool is_reflectance(std::string_view name) { return name == "reflectance" || name == "intensity"; }

/// The extra column written as field `name`; -1 for a reflectance the cloud lacks (written as 0).
Eigen::Index source_column(const PointFile& file, const std::string& name, std::size_t fields,
                           std::string_view path) {
  Eigen::Index c = extra_column(file, name);
  if (c < 0 && is_reflectance(name)) c = extra_column(file, name == "reflectance" ? "intensity" : "reflectance");
  if (c < 0 && !is_reflectance(name)) {
    throw std::invalid_argument(fmt::format("{}: a .bin of {} floats per point needs an extra '{}'; the cloud has [{}]",
                                            path, fields, name, fmt::join(file.extra_names, " ")));
  }
  return c;
}

}  // namespace

PointFile read_bin(std::string_view data, std::string_view name, int fields) {
  const auto f = static_cast<std::size_t>(fields);
  const std::size_t record = 4 * f;
  if (data.size() % record != 0) {
    fail(name, byte_pos(data.size() - data.size() % record),
         fmt::format("file size {} bytes is not a multiple of the record size {} bytes ({} float32 fields)",
                     data.size(), record, fields));
  }
  const std::size_t n = data.size() / record;
  PointFile file;
  file.points.resize(static_cast<Eigen::Index>(n), 3);
  file.extras.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(f - 3));
  const char* p = data.data();
  for (std::size_t i = 0; i < n; ++i, p += record) {
    const auto row = static_cast<Eigen::Index>(i);
    for (int k = 0; k < 3; ++k) file.points(row, k) = load_le<float>(p + 4 * k);
    for (std::size_t k = 3; k < f; ++k)
      file.extras(row, static_cast<Eigen::Index>(k - 3)) = load_le<float>(p + 4 * k);
  }
  file.extra_names = bin_field_names(f);
  return file;
}

std::string encode_bin(const PointFile& file, int fields, std::string_view name) {
  const auto f = static_cast<std::size_t>(fields);
  std::vector<Eigen::Index> source;  // per field after x y z: its extra column, -1 for 0
  for (const auto& field : bin_field_names(f)) source.push_back(source_column(file, field, f, name));
  std::string out;
  out.reserve(static_cast<std::size_t>(file.points.rows()) * f * 4);
  for (Eigen::Index i = 0; i < file.points.rows(); ++i) {
    for (int k = 0; k < 3; ++k) store_le<float>(out, file.points(i, k));
    for (const Eigen::Index c : source) store_le<float>(out, c < 0 ? 0.0f : file.extras(i, c));
  }
  return out;
}

}  // namespace pcdist::lidar::detail

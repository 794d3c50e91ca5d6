// .bin: raw little-endian float32 records of `fields` floats, x y z first (KITTI: x y z reflectance).
#include <cstring>
#include <string>
#include <vector>

#include "point_file_internal.hpp"

namespace pcdist::lidar::detail {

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
  if (f == 4) {
    file.extra_names = {"reflectance"};
  } else if (f == 5) {
    file.extra_names = {"intensity", "ring"};
  } else {
    file.extra_names = column_names(3, f);
  }
  return file;
}

std::string encode_bin(const PointFile& file) {
  const std::size_t n_extra = file.extra_names.size();
  std::string out;
  out.reserve(static_cast<std::size_t>(file.points.rows()) * (3 + n_extra) * 4);
  for (Eigen::Index i = 0; i < file.points.rows(); ++i) {
    for (int k = 0; k < 3; ++k) store_le<float>(out, file.points(i, k));
    for (std::size_t k = 0; k < n_extra; ++k) store_le<float>(out, file.extras(i, static_cast<Eigen::Index>(k)));
  }
  return out;
}

}  // namespace pcdist::lidar::detail

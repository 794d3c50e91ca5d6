// pcdist._pcdist.read_points / write_points: point files through pcdist::lidar, every format the CLI reads
// and writes (python/pcdist/io.py is the API).
#include <cstring>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "binding.hpp"
#include "pcdist/lidar/point_file.hpp"

namespace pcdist::python {
namespace {

lidar::FileFormat format_of(const std::string& format) {
  return format == "auto" ? lidar::FileFormat::automatic : lidar::parse_file_format(format);
}

}  // namespace

void register_io(py::module_& m) {
  m.def(
      "read_points",
      [](const std::string& path, int fields, const std::string& format) {
        lidar::PointFile file;
        {
          py::gil_scoped_release release;
          try {
            file = lidar::read_point_file(path, {.format = format_of(format), .bin_fields = fields});
          } catch (const std::runtime_error& e) {
            throw std::invalid_argument(e.what());  // a bad file is a ValueError naming the file, as bad arrays are
          }
        }
        py::array_t<float> points({static_cast<py::ssize_t>(file.points.rows()), py::ssize_t{3}});
        std::memcpy(points.mutable_data(), file.points.data(), static_cast<std::size_t>(file.points.size()) * sizeof(float));
        py::dict extras;
        for (std::size_t k = 0; k < file.extra_names.size(); ++k) {
          py::array_t<float> column(static_cast<py::ssize_t>(file.extras.rows()));
          for (Eigen::Index i = 0; i < file.extras.rows(); ++i) column.mutable_at(i) = file.extras(i, static_cast<Eigen::Index>(k));
          extras[py::str(file.extra_names[k])] = column;
        }
        return py::make_tuple(points, extras);
      },
      py::arg("path"), py::arg("fields") = 4, py::arg("format") = "auto",
      "A point file -> (points (N, 3) float32, {extra name: (N,) float32}).");
  m.def(
      "write_points",
      [](const std::string& path, py::handle points, const py::dict& extras, int fields, const std::string& format) {
        lidar::PointFile file;
        const PointRows p = to_points(points, "pcdist.io.write", "points");
        file.points = p.cast<float>();
        file.extras.resize(file.points.rows(), static_cast<Eigen::Index>(extras.size()));
        Eigen::Index k = 0;
        for (const auto& [key, value] : extras) {
          const auto name = py::str(key).cast<std::string>();
          const auto column = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(value);
          if (!column || column.ndim() != 1 || column.shape(0) != file.points.rows())
            throw std::invalid_argument(fmt::format("pcdist.io.write: extra '{}' must have shape ({},)", name,
                                                    file.points.rows()));
          for (Eigen::Index i = 0; i < file.points.rows(); ++i) file.extras(i, k) = column.at(i);
          file.extra_names.push_back(name);
          ++k;
        }
        py::gil_scoped_release release;
        try {
          lidar::write_point_file(path, file, {.format = format_of(format), .bin_fields = fields});
        } catch (const std::runtime_error& e) {
          throw std::invalid_argument(e.what());
        }
      },
      py::arg("path"), py::arg("points"), py::arg("extras") = py::dict(), py::arg("fields") = 4,
      py::arg("format") = "auto", "Writes points (N, 3) and named per-point extras to a point file.");
}

}  // namespace pcdist::python

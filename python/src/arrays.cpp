// Array-likes in, clouds out; gradients back as NumPy arrays (binding.hpp).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "binding.hpp"

namespace pcdist::python {
namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += fmt::format("{}{}", d ? ", " : "", a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

/// `object` as a NumPy array of real numbers (float, signed or unsigned integer dtype).
py::array as_real_array(py::handle object, std::string_view label, std::string_view name) {
  py::array array;
  if (py::isinstance<py::array>(object)) {
    array = py::reinterpret_borrow<py::array>(object);
  } else {
    try {
      array = py::module_::import("numpy").attr("asarray")(object);
    } catch (py::error_already_set& e) {
      throw std::invalid_argument(fmt::format("{}: {} could not be read as an array ({})", label, name, e.what()));
    }
  }
  const char kind = array.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw std::invalid_argument(fmt::format("{}: {} must hold real numbers, got dtype {}", label, name,
                                            py::str(array.dtype()).cast<std::string>()));
  return array;
}

DoubleArray as_float64(const py::array& array) {
  auto f = DoubleArray::ensure(array);
  if (!f) throw py::error_already_set();
  return f;
}

/// min and max of every finite coordinate of `c` folded into lo / hi (NaN and Inf are the metric's to report).
void add_to_box(const PointRows& c, double lo[3], double hi[3]) {
  for (Eigen::Index i = 0; i < c.rows(); ++i)
    for (int k = 0; k < 3; ++k)
      if (std::isfinite(c(i, k))) lo[k] = std::min(lo[k], c(i, k)), hi[k] = std::max(hi[k], c(i, k));
}

}  // namespace

PointRows to_points(py::handle object, std::string_view label, std::string_view name) {
  const py::array array = as_real_array(object, label, name);
  if (array.ndim() != 2 || array.shape(1) != 3)
    throw std::invalid_argument(
        fmt::format("{}: {} must have shape (N, 3), got shape {}", label, name, shape_text(array)));
  if (array.shape(0) == 0) throw std::invalid_argument(fmt::format("{}: {} is empty (shape (0, 3))", label, name));
  const DoubleArray f = as_float64(array);
  PointRows points(f.shape(0), 3);
  std::memcpy(points.data(), f.data(), static_cast<std::size_t>(f.size()) * sizeof(double));
  return points;
}

std::vector<PointRows> to_padded_points(py::handle object, py::handle lengths_object, std::string_view label,
                                    std::string_view name, py::ssize_t* padded_rows) {
  const py::array array = as_real_array(object, label, name);
  if (array.ndim() != 3 || array.shape(2) != 3)
    throw std::invalid_argument(
        fmt::format("{}: {} must have shape (B, N, 3), got shape {}", label, name, shape_text(array)));
  const py::ssize_t batch = array.shape(0), rows = array.shape(1);
  *padded_rows = rows;
  if (batch == 0) throw std::invalid_argument(fmt::format("{}: {} is an empty batch (B = 0)", label, name));
  std::vector<py::ssize_t> lengths(static_cast<std::size_t>(batch), rows);
  if (!lengths_object.is_none()) {
    const std::string lengths_name = fmt::format("{}_lengths", name);
    const py::array given = as_real_array(lengths_object, label, lengths_name);
    if (given.dtype().kind() == 'f')
      throw std::invalid_argument(fmt::format("{}: {} must hold integers, got dtype {}", label, lengths_name,
                                              py::str(given.dtype()).cast<std::string>()));
    if (given.ndim() != 1 || given.shape(0) != batch)
      throw std::invalid_argument(fmt::format("{}: {} must have shape ({},) (one length per cloud of {}), got shape {}",
                                              label, lengths_name, batch, name, shape_text(given)));
    const auto as_int = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(given);
    for (py::ssize_t b = 0; b < batch; ++b) {
      const std::int64_t n = as_int.at(b);
      if (n < 1 || n > rows)
        throw std::invalid_argument(fmt::format("{}: {}[{}] = {} is outside [1, {}] (the padded size of {})", label,
                                                lengths_name, b, n, rows, name));
      lengths[static_cast<std::size_t>(b)] = static_cast<py::ssize_t>(n);
    }
  }
  const DoubleArray f = as_float64(array);
  std::vector<PointRows> clouds;
  clouds.reserve(static_cast<std::size_t>(batch));
  for (py::ssize_t b = 0; b < batch; ++b) {
    PointRows c(lengths[static_cast<std::size_t>(b)], 3);
    std::memcpy(c.data(), f.data() + b * rows * 3, static_cast<std::size_t>(c.size()) * sizeof(double));
    clouds.push_back(std::move(c));
  }
  return clouds;
}

std::pair<Cloud, Cloud> centred_pair(const PointRows& x, const PointRows& y) {
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = std::numeric_limits<double>::infinity(), hi[k] = -lo[k];
  add_to_box(x, lo, hi);
  add_to_box(y, lo, hi);
  Eigen::RowVector3d centre = Eigen::RowVector3d::Zero();
  double extent2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (!(lo[k] <= hi[k])) continue;  // no finite coordinate
    centre(k) = 0.5 * (lo[k] + hi[k]);
    extent2 += (hi[k] - lo[k]) * (hi[k] - lo[k]);
  }
  // Shifted only when the pair sits farther from the origin than it is wide: only then do float32
  // coordinates lose digits that its own distances need. A pair around the origin (sensor frame,
  // normalised patches) is cast as it is, so its values equal the CLI's bit for bit.
  if (centre.squaredNorm() <= extent2) centre.setZero();
  return {(x.rowwise() - centre).cast<float>(), (y.rowwise() - centre).cast<float>()};
}

std::pair<std::vector<Cloud>, std::vector<Cloud>> centred_pairs(const std::vector<PointRows>& xs,
                                                                const std::vector<PointRows>& ys,
                                                                std::string_view label) {
  if (xs.size() != ys.size())
    throw std::invalid_argument(fmt::format("{}: x has {} clouds, y has {}", label, xs.size(), ys.size()));
  std::pair<std::vector<Cloud>, std::vector<Cloud>> out;
  out.first.reserve(xs.size());
  out.second.reserve(ys.size());
  for (std::size_t b = 0; b < xs.size(); ++b) {
    auto [x, y] = centred_pair(xs[b], ys[b]);
    out.first.push_back(std::move(x));
    out.second.push_back(std::move(y));
  }
  return out;
}

py::object gradient_view(const CloudGradient& gradient, py::handle owner) {
  if (gradient.size() == 0) return py::none();
  return py::array_t<float>({static_cast<py::ssize_t>(gradient.rows()), py::ssize_t{3}},
                            {static_cast<py::ssize_t>(3 * sizeof(float)), static_cast<py::ssize_t>(sizeof(float))},
                            gradient.data(), owner);
}

py::object padded_gradients(const std::vector<metrics::MetricOutput>& outputs, bool of_x, py::ssize_t padded_rows) {
  const auto batch = static_cast<py::ssize_t>(outputs.size());
  for (const auto& o : outputs)
    if ((of_x ? o.gradient_x : o.gradient_y).size() == 0) return py::none();
  py::array_t<float> out({batch, padded_rows, py::ssize_t{3}});
  float* data = out.mutable_data();
  std::fill(data, data + out.size(), 0.0f);
  for (py::ssize_t b = 0; b < batch; ++b) {
    const CloudGradient& g = of_x ? outputs[static_cast<std::size_t>(b)].gradient_x : outputs[static_cast<std::size_t>(b)].gradient_y;
    std::memcpy(data + b * padded_rows * 3, g.data(), static_cast<std::size_t>(g.size()) * sizeof(float));
  }
  return out;
}

}  // namespace pcdist::python

// Array-likes in, clouds out; gradients back as NumPy arrays (binding.hpp).
#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "binding.hpp"

namespace pcdist::python {
namespace {

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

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

FloatArray as_float32(const py::array& array) {
  auto f = FloatArray::ensure(array);
  if (!f) throw py::error_already_set();
  return f;
}

}  // namespace

Cloud to_cloud(py::handle object, std::string_view label, std::string_view name) {
  const py::array array = as_real_array(object, label, name);
  if (array.ndim() != 2 || array.shape(1) != 3)
    throw std::invalid_argument(
        fmt::format("{}: {} must have shape (N, 3), got shape {}", label, name, shape_text(array)));
  if (array.shape(0) == 0) throw std::invalid_argument(fmt::format("{}: {} is empty (shape (0, 3))", label, name));
  const FloatArray f = as_float32(array);
  Cloud cloud(f.shape(0), 3);
  std::memcpy(cloud.data(), f.data(), static_cast<std::size_t>(f.size()) * sizeof(float));
  return cloud;
}

std::vector<Cloud> to_padded_clouds(py::handle object, py::handle lengths_object, std::string_view label,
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
  const FloatArray f = as_float32(array);
  std::vector<Cloud> clouds;
  clouds.reserve(static_cast<std::size_t>(batch));
  for (py::ssize_t b = 0; b < batch; ++b) {
    Cloud c(lengths[static_cast<std::size_t>(b)], 3);
    std::memcpy(c.data(), f.data() + b * rows * 3, static_cast<std::size_t>(c.size()) * sizeof(float));
    clouds.push_back(std::move(c));
  }
  return clouds;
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

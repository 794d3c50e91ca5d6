// Per-point weights from Python: 1-D arrays for one pair, (B, N) arrays for padded batches, lists for
// ragged ones (binding.hpp). The checks are the spec's (metrics::normalized_weights), named by the caller.
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "binding.hpp"
#include "pcdist/metrics/validation.hpp"

namespace pcdist::python {
namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// `object` as a float64 array of `ndim` dimensions with a real dtype.
DoubleArray real_array(py::handle object, int ndim, std::string_view label, std::string_view name) {
  const py::array array = py::module_::import("numpy").attr("asarray")(object);
  const char kind = array.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u' && kind != 'b')
    throw std::invalid_argument(fmt::format("{}: {} must hold real numbers, got dtype {}", label, name,
                                            py::str(array.dtype()).cast<std::string>()));
  if (array.ndim() != ndim)
    throw std::invalid_argument(fmt::format("{}: {} must have {} dimension{}, got {}", label, name, ndim,
                                            ndim == 1 ? "" : "s", array.ndim()));
  auto f = DoubleArray::ensure(array);
  if (!f) throw py::error_already_set();
  return f;
}

std::vector<double> checked(std::vector<double> w, long rows, std::string_view label, std::string_view name) {
  (void)metrics::normalized_weights(w, rows, label, name);
  return w;
}

}  // namespace

std::vector<double> to_weights(py::handle object, long rows, std::string_view label, std::string_view name) {
  if (object.is_none()) return {};
  const DoubleArray f = real_array(object, 1, label, name);
  return checked(std::vector<double>(f.data(), f.data() + f.size()), rows, label, name);
}

std::vector<metrics::PointWeights> to_batch_weights(py::handle x_weights, py::handle y_weights,
                                                    const std::vector<Cloud>& xs, const std::vector<Cloud>& ys,
                                                    std::string_view label) {
  if (x_weights.is_none() && y_weights.is_none()) return {};
  std::vector<metrics::PointWeights> out(xs.size());
  auto side = [&](py::handle object, const std::vector<Cloud>& clouds, std::string_view name, bool of_x) {
    if (object.is_none()) return;
    if (py::isinstance<py::list>(object) || py::isinstance<py::tuple>(object)) {  // ragged: one 1-D array per cloud
      const auto list = py::reinterpret_borrow<py::sequence>(object);
      if (list.size() != clouds.size())
        throw std::invalid_argument(fmt::format("{}: {} has {} entries, one per cloud needed ({})", label, name,
                                                list.size(), clouds.size()));
      for (std::size_t b = 0; b < clouds.size(); ++b)
        (of_x ? out[b].x : out[b].y) =
            to_weights(list[b], static_cast<long>(clouds[b].rows()), label, fmt::format("{}[{}]", name, b));
      return;
    }
    const DoubleArray f = real_array(object, 2, label, name);  // padded (B, N): row b's first n_b entries
    const py::ssize_t width = f.shape(1);
    if (static_cast<std::size_t>(f.shape(0)) != clouds.size())
      throw std::invalid_argument(fmt::format("{}: {} has {} rows, one per cloud needed ({})", label, name, f.shape(0),
                                              clouds.size()));
    for (std::size_t b = 0; b < clouds.size(); ++b) {
      const auto n = static_cast<py::ssize_t>(clouds[b].rows());
      if (n > width)
        throw std::invalid_argument(fmt::format("{}: {} has {} columns, cloud {} has {} points", label, name, width, b, n));
      const double* row = f.data() + static_cast<py::ssize_t>(b) * width;
      (of_x ? out[b].x : out[b].y) =
          checked(std::vector<double>(row, row + n), static_cast<long>(n), label, fmt::format("{}[{}]", name, b));
    }
  };
  side(x_weights, xs, "x_weights", true);
  side(y_weights, ys, "y_weights", false);
  return out;
}

void require_weights_allowed(const metrics::MetricSpec& spec, const Cloud& x, const Cloud& y,
                             const metrics::PointWeights& weights, std::string_view label) {
  try {
    (void)spec.checked_weights(x, y, weights);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: {}", label, e.what()));
  }
}

}  // namespace pcdist::python

#pragma once
/// @file binding.hpp
/// Shared pieces of the extension module pcdist._pcdist (the Python package's C++ half). Every entry point
/// converts its inputs with the GIL held, runs the metric with the GIL released, and raises ValueError
/// (pybind11's translation of std::invalid_argument) with the reason on bad input.

#include <string_view>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "pcdist/cloud.hpp"
#include "pcdist/metrics/metric_spec.hpp"

namespace pcdist::python {

namespace py = pybind11;

// arrays.cpp ---------------------------------------------------------------------------------------------

/// Points as read from Python, in double (float32 and float64 arrays alike), before centring.
using PointRows = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// An (N, 3) array-like (NumPy array, nested lists, anything numpy.asarray reads) of real numbers.
/// @throws std::invalid_argument "<label>: <name> ..." for another shape, a non-numeric dtype or no points.
/// NaN/Inf are left to the metric's own check.
PointRows to_points(py::handle array, std::string_view label, std::string_view name);

/// A (B, N, 3) array-like as B clouds, cloud b being rows [0, lengths[b]) of slice b; `lengths` None means
/// every cloud has N points; *padded_rows = N. @throws std::invalid_argument for shapes, lengths outside [1, N] or of the
/// wrong count.
std::vector<PointRows> to_padded_points(py::handle array, py::handle lengths, std::string_view label,
                                        std::string_view name, py::ssize_t* padded_rows);

/// The pair as float32 clouds. When the pair sits farther from the origin than the diagonal of its common
/// bounding box, both are first shifted by the box's centre, in double: every metric (and gradient, and
/// by-product) is translation invariant, and a map-frame cloud at ~1e6 m keeps its centimetres, which
/// float32 coordinates there would round to 6 cm. A pair around the origin is cast unshifted.
std::pair<Cloud, Cloud> centred_pair(const PointRows& x, const PointRows& y);
/// centred_pair of every (xs[b], ys[b]). @throws std::invalid_argument when the counts differ
std::pair<std::vector<Cloud>, std::vector<Cloud>> centred_pairs(const std::vector<PointRows>& xs,
                                                                const std::vector<PointRows>& ys, std::string_view label);

/// A read-only-by-convention (rows, 3) float32 view of `gradient` kept alive by `owner`; None when empty.
py::object gradient_view(const CloudGradient& gradient, py::handle owner);

/// The clouds' gradients as one zero-padded (B, N, 3) float32 array (N = padded_rows); None when empty.
py::object padded_gradients(const std::vector<metrics::MetricOutput>& outputs, bool of_x, py::ssize_t padded_rows);

// options.cpp --------------------------------------------------------------------------------------------

/// Keyword options {name: bool | int | float | str} as spec options. Validation against the spec is the
/// spec's (MetricSpec::resolve). @throws std::invalid_argument for None (never dropped: the default is
/// asked for by leaving the keyword out) and for a value of another Python type
metrics::MetricOptions to_options(const py::dict& options, std::string_view label);

/// bool -> bool, int64 -> int, double -> float, string -> str.
py::object to_python(const metrics::OptionValue& value);

/// {name: value} in the params' order (dicts keep insertion order).
py::dict params_dict(const std::vector<metrics::MetricParam>& params);

// weights.cpp --------------------------------------------------------------------------------------------

/// A 1-D array-like of `rows` non-negative finite weights with a positive sum, as given (the spec
/// normalises); None -> empty (uniform). @throws std::invalid_argument "<label>: <name> ..." otherwise
std::vector<double> to_weights(py::handle weights, long rows, std::string_view label, std::string_view name);

/// Per pair weights of a batch: each of x_weights / y_weights None, a (B, N) array (row b's first n_b
/// entries weigh cloud b; the padding is ignored) or a list of B 1-D arrays. Both None -> empty.
std::vector<metrics::PointWeights> to_batch_weights(py::handle x_weights, py::handle y_weights,
                                                    const std::vector<Cloud>& xs, const std::vector<Cloud>& ys,
                                                    std::string_view label);

/// spec.checked_weights(x, y, weights), its error prefixed with `label` (weights refused by the metric,
/// unequal weights for an assignment EMD).
void require_weights_allowed(const metrics::MetricSpec& spec, const Cloud& x, const Cloud& y,
                             const metrics::PointWeights& weights, std::string_view label);

// threads.cpp --------------------------------------------------------------------------------------------

/// Sets the calling thread's OpenMP thread count to pcdist.set_num_threads()'s value for its lifetime
/// (nothing when none was set) and restores the previous count after: torch shares the OpenMP runtime.
class ThreadScope {
 public:
  ThreadScope();
  ~ThreadScope();
  ThreadScope(const ThreadScope&) = delete;
  ThreadScope& operator=(const ThreadScope&) = delete;

 private:
  int previous_ = 0;
};

// registration, one per file -----------------------------------------------------------------------------

void register_threads(py::module_& m);
void register_specs(py::module_& m);
void register_evaluate(py::module_& m);
void register_batch(py::module_& m);
void register_details(py::module_& m);
void register_io(py::module_& m);
void register_evaluation(py::module_& m);

}  // namespace pcdist::python

// pcdist._pcdist.details: one metric on one pair through its own C++ function, keeping what the spec's
// evaluate() drops (nearest indices, the assignment, dual potentials, directions). Options are the spec's,
// resolved and validated by MetricSpec::resolve, then read by name.
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "binding.hpp"
#include "pcdist/metrics/auction_emd.hpp"
#include "pcdist/metrics/chamfer.hpp"
#include "pcdist/metrics/directions.hpp"
#include "pcdist/metrics/emd_exact.hpp"
#include "pcdist/metrics/hausdorff.hpp"
#include "pcdist/metrics/sinkhorn.hpp"
#include "pcdist/metrics/sliced_gromov_wasserstein.hpp"
#include "pcdist/metrics/sliced_wasserstein.hpp"

namespace pcdist::python {
namespace {

using metrics::MetricOptions;

template <typename T>
py::array_t<T> to_array(const std::vector<T>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::array_t<double> to_array(const Directions& d) {
  py::array_t<double> a({static_cast<py::ssize_t>(d.rows()), py::ssize_t{3}});
  std::copy(d.data(), d.data() + d.size(), a.mutable_data());
  return a;
}

/// ||a_i - b_nearest[i]|| for every row i of a, in double from the float coordinates.
std::vector<double> nearest_distances(const Cloud& a, const Cloud& b, const std::vector<std::int32_t>& nearest) {
  std::vector<double> d(nearest.size());
  for (std::size_t i = 0; i < nearest.size(); ++i)
    d[i] = (a.row(static_cast<Eigen::Index>(i)).cast<double>() - b.row(nearest[i]).cast<double>()).norm();
  return d;
}

/// Fills `out` (GIL released) with plain C++ values; the Python dict is built afterwards from them.
struct Details {
  double value = 0.0;
  metrics::Status status = metrics::Status::converged;
  std::map<std::string, double> reals;
  std::map<std::string, std::int64_t> integers;
  std::map<std::string, std::vector<std::int32_t>> indices;
  std::map<std::string, std::vector<double>> vectors;
  std::map<std::string, Directions> matrices;
};

Details chamfer_details(const Cloud& x, const Cloud& y, const MetricOptions& o) {
  const auto r = metrics::chamfer(x, y, {.squared = o.boolean("squared"), .keep_indices = true});
  Details d{.value = r.value, .status = r.status};
  d.reals = {{"forward", r.forward}, {"backward", r.backward}};
  d.vectors = {{"distances_x_to_y", nearest_distances(x, y, r.nearest_in_y)},
               {"distances_y_to_x", nearest_distances(y, x, r.nearest_in_x)}};
  d.indices = {{"nearest_in_y", r.nearest_in_y}, {"nearest_in_x", r.nearest_in_x}};
  return d;
}

Details hausdorff_details(const Cloud& x, const Cloud& y, const MetricOptions&) {
  const auto r = metrics::hausdorff(x, y, {.keep_indices = true});
  Details d{.value = r.value, .status = r.status};
  d.reals = {{"forward", r.forward}, {"backward", r.backward}};
  d.integers = {{"x_index", r.x_index}, {"y_index", r.y_index}};
  d.vectors = {{"distances_x_to_y", nearest_distances(x, y, r.nearest_in_y)},
               {"distances_y_to_x", nearest_distances(y, x, r.nearest_in_x)}};
  d.indices = {{"nearest_in_y", r.nearest_in_y}, {"nearest_in_x", r.nearest_in_x}};
  return d;
}

Details auction_details(const Cloud& x, const Cloud& y, const MetricOptions& o) {
  const auto r = metrics::auction_emd(x, y, {.relative_gap = o.real("relative_gap"), .max_bids = o.integer("max_bids"),
                                             .keep_assignment = true, .keep_prices = true});
  Details d{.value = r.value, .status = r.status};
  d.reals = {{"gap_bound", r.gap_bound}, {"epsilon", r.epsilon}};
  d.integers = {{"bids", r.bids}, {"phases", r.iterations}};
  d.indices = {{"assignment", r.assignment}};
  d.vectors = {{"prices", r.prices}};
  return d;
}

Details emd_exact_details(const Cloud& x, const Cloud& y, const MetricOptions& o) {
  const auto r = metrics::emd_exact(x, y, {.keep_assignment = true, .warm_start = o.boolean("warm_start")});
  Details d{.value = r.value, .status = r.status};
  d.reals = {{"gap_bound", 0.0}};
  d.integers = {{"augmentations", r.iterations}};
  d.indices = {{"assignment", r.assignment}};
  return d;
}

Details sinkhorn_details(const Cloud& x, const Cloud& y, const MetricOptions& o) {
  metrics::SinkhornOptions so;
  so.epsilon = o.real("epsilon");
  so.relative_epsilon = o.real("relative_epsilon");
  so.max_iterations = static_cast<int>(o.integer("max_iterations"));
  so.tolerance = o.real("tolerance");
  so.debiased = o.boolean("debiased");
  so.keep_potentials = true;
  const auto r = metrics::sinkhorn(x, y, so);
  // the value the spec reports for these options (sinkhorn_spec in metrics/src/sinkhorn.cpp)
  const double value = so.debiased ? r.divergence : (o.boolean("regularized") ? r.regularized_value : r.value);
  Details d{.value = value, .status = r.status};
  d.reals = {{"epsilon", r.epsilon},
             {"marginal_error", r.marginal_error},
             {"transport_value", r.value},
             {"regularized_value", r.regularized_value}};
  if (so.debiased) d.reals["divergence"] = r.divergence;
  d.integers = {{"iterations", r.iterations}};
  d.vectors = {{"f", std::vector<double>(r.f.data(), r.f.data() + r.f.size())},
               {"g", std::vector<double>(r.g.data(), r.g.data() + r.g.size())}};
  return d;
}

Details swd_details(const Cloud& x, const Cloud& y, const MetricOptions& o) {
  const Directions theta =
      metrics::random_directions(static_cast<int>(o.integer("projections")), static_cast<std::uint64_t>(o.integer("seed")));
  const auto r = metrics::sliced_wasserstein(x, y, {.p = static_cast<int>(o.integer("p")), .directions = theta});
  Details d{.value = r.value, .status = r.status};
  d.matrices = {{"directions", theta}};
  return d;
}

Details sgw_details(const Cloud& x, const Cloud& y, const MetricOptions& o) {
  const Directions theta =
      metrics::random_directions(static_cast<int>(o.integer("projections")), static_cast<std::uint64_t>(o.integer("seed")));
  const auto r = metrics::sliced_gromov_wasserstein(x, y, {.directions = theta});
  Details d{.value = r.value, .status = r.status};
  d.matrices = {{"directions", theta}};
  return d;
}

using DetailsFunction = std::function<Details(const Cloud&, const Cloud&, const MetricOptions&)>;

const std::map<std::string, DetailsFunction>& details_functions() {
  static const std::map<std::string, DetailsFunction> functions = {
      {"cd", chamfer_details},   {"hd", hausdorff_details},     {"emd", auction_details}, {"emd_exact", emd_exact_details},
      {"sinkhorn", sinkhorn_details}, {"swd", swd_details}, {"sgw", sgw_details}};
  return functions;
}

}  // namespace

void register_details(py::module_& m) {
  m.def(
      "details",
      [](const std::string& name, py::handle x, py::handle y, const py::dict& options, const std::string& label) {
        const auto& spec = metrics::find_metric(name);
        const Cloud cx = to_cloud(x, label, "x");
        const Cloud cy = to_cloud(y, label, "y");
        const MetricOptions resolved = spec.resolve(to_options(options, label).values());
        const auto it = details_functions().find(spec.name);
        Details d;
        double seconds = 0.0;
        std::vector<metrics::MetricParam> spec_params;
        {
          py::gil_scoped_release release;
          const ThreadScope threads;
          const auto start = std::chrono::steady_clock::now();
          if (it != details_functions().end()) {
            d = it->second(cx, cy, resolved);
          } else {  // a metric without its own details: what its spec reports
            auto out = spec.evaluate(cx, cy, resolved);
            d.value = out.value;
            d.status = out.status;
            spec_params = std::move(out.params);
          }
          seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        }
        py::dict out;
        out["metric"] = spec.name;
        out["value"] = d.value;
        out["status"] = std::string(metrics::to_string(d.status));
        out["seconds"] = seconds;
        py::dict params;
        for (const auto& [key, value] : resolved.values()) params[py::str(key)] = to_python(value);
        for (const auto& p : spec_params) params[py::str(p.name)] = to_python(p.value);
        out["params"] = params;
        for (const auto& [key, v] : d.reals) out[py::str(key)] = v;
        for (const auto& [key, v] : d.integers) out[py::str(key)] = v;
        for (const auto& [key, v] : d.indices) out[py::str(key)] = to_array(v);
        for (const auto& [key, v] : d.vectors) out[py::str(key)] = to_array(v);
        for (const auto& [key, v] : d.matrices) out[py::str(key)] = to_array(v);
        return out;
      },
      py::arg("name"), py::arg("x"), py::arg("y"), py::arg("options") = py::dict(), py::arg("label") = "pcdist.details",
      "The metric through its own C++ function with everything it can keep -> dict (value, status, seconds,\n"
      "params = the resolved options, and the metric's arrays and diagnostics).");
}

}  // namespace pcdist::python

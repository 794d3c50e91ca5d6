// pcdist._pcdist.details: one metric on one pair through its spec with EvaluationRequest::details, so
// that what runs is what the plain call runs (every option reaches the solver); the dict adds what the
// metric keeps on the way (nearest indices, the assignment, dual potentials, directions).
#include <chrono>
#include <string>

#include "binding.hpp"
#include "pcdist/metrics/metric_spec.hpp"

namespace pcdist::python {
namespace {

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

}  // namespace

void register_details(py::module_& m) {
  m.def(
      "details",
      [](const std::string& name, py::handle x, py::handle y, const py::dict& options, const std::string& label,
         py::handle x_weights, py::handle y_weights) {
        const auto& spec = metrics::find_metric(name);
        const auto [cx, cy] = centred_pair(to_points(x, label, "x"), to_points(y, label, "y"));
        const metrics::MetricOptions given = to_options(options, label);
        spec.refuse_alternatives(given.values());
        metrics::MetricOptions resolved = spec.resolve(given.values());
        if (!x_weights.is_none() || !y_weights.is_none())
          resolved.set_weights({to_weights(x_weights, static_cast<long>(cx.rows()), label, "x_weights"),
                                to_weights(y_weights, static_cast<long>(cy.rows()), label, "y_weights")});
        if (!resolved.weights().empty()) require_weights_allowed(spec, cx, cy, resolved.weights(), label);
        metrics::MetricOutput r;
        double seconds = 0.0;
        {
          py::gil_scoped_release release;
          const ThreadScope threads;
          const auto start = std::chrono::steady_clock::now();
          r = spec.evaluate(cx, cy, resolved, {.details = true});
          seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        }
        py::dict out;
        out["metric"] = spec.name;
        out["value"] = r.value;
        out["status"] = std::string(metrics::to_string(r.status));
        out["seconds"] = seconds;
        py::dict params;
        for (const auto& [key, value] : resolved.values()) params[py::str(key)] = to_python(value);
        out["params"] = params;
        // what ran, as the spec reports it (the epsilon used, solver_used, bids, ...)
        for (const auto& p : r.params) out[py::str(p.name)] = to_python(p.value);
        for (const auto& p : r.details.scalars) out[py::str(p.name)] = to_python(p.value);
        for (const auto& [key, v] : r.details.indices) out[py::str(key)] = to_array(v);
        for (const auto& [key, v] : r.details.vectors) out[py::str(key)] = to_array(v);
        for (const auto& [key, v] : r.details.matrices) out[py::str(key)] = to_array(v);
        return out;
      },
      py::arg("name"), py::arg("x"), py::arg("y"), py::arg("options") = py::dict(), py::arg("label") = "pcdist.details",
      py::arg("x_weights") = py::none(), py::arg("y_weights") = py::none(),
      "The metric through its spec with everything it keeps -> dict (value, status, seconds, params = the\n"
      "resolved options, the parameters it reports beyond them, and the metric's arrays).");
}

}  // namespace pcdist::python

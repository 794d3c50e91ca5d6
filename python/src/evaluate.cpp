// pcdist._pcdist.evaluate: one metric on one pair through its spec, with the gradients asked for.
#include <chrono>
#include <string>

#include "binding.hpp"

namespace pcdist::python {
namespace {

/// What evaluate() returns: the spec's MetricOutput and the C++-measured compute time. Params and
/// gradients are converted when read (the value alone costs no conversion).
struct Result {
  std::string metric;
  metrics::MetricOutput output;
  double seconds = 0.0;  ///< MetricSpec::evaluate alone: option resolution and the metric, no conversions
};

}  // namespace

void register_evaluate(py::module_& m) {
  py::class_<Result>(m, "Result", "One metric evaluation: value, status, seconds, params, gradient_x, gradient_y.")
      .def_readonly("metric", &Result::metric)
      .def_property_readonly("value", [](const Result& r) { return r.output.value; })
      .def_property_readonly("status", [](const Result& r) { return std::string(metrics::to_string(r.output.status)); })
      .def_readonly("seconds", &Result::seconds, "C++ compute time of the metric (MetricSpec::evaluate), s")
      .def_property_readonly("params", [](const Result& r) { return params_dict(r.output.params); },
                             "the options used, then the metric's diagnostics (epsilon, bids, iterations, ...)")
      .def_property_readonly("gradient_x", [](py::object self) { return gradient_view(self.cast<const Result&>().output.gradient_x, self); },
                             "d value / d x, (N, 3) float32, or None when not asked for")
      .def_property_readonly("gradient_y", [](py::object self) { return gradient_view(self.cast<const Result&>().output.gradient_y, self); },
                             "d value / d y, (M, 3) float32, or None when not asked for")
      .def("__repr__", [](const Result& r) {
        return "pcdist.Result(metric='" + r.metric + "', value=" + py::repr(py::float_(r.output.value)).cast<std::string>() +
               ", status='" + std::string(metrics::to_string(r.output.status)) + "')";
      });

  m.def(
      "evaluate",
      [](const std::string& name, py::handle x, py::handle y, const py::dict& options, bool gradient_x,
         bool gradient_y, const std::string& label, py::handle x_weights, py::handle y_weights) {
        const auto& spec = metrics::find_metric(name);
        Result r{.metric = spec.name};
        const auto [cx, cy] = centred_pair(to_points(x, label, "x"), to_points(y, label, "y"));
        metrics::MetricOptions o = to_options(options, label);
        spec.refuse_alternatives(o.values());
        if (!x_weights.is_none() || !y_weights.is_none())
          o.set_weights({to_weights(x_weights, static_cast<long>(cx.rows()), label, "x_weights"),
                         to_weights(y_weights, static_cast<long>(cy.rows()), label, "y_weights")});
        if (!o.weights().empty()) require_weights_allowed(spec, cx, cy, o.weights(), label);
        {
          py::gil_scoped_release release;
          const ThreadScope threads;
          const auto start = std::chrono::steady_clock::now();
          r.output = spec.evaluate(cx, cy, o, {.gradient_x = gradient_x, .gradient_y = gradient_y});
          r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        }
        return r;
      },
      py::arg("name"), py::arg("x"), py::arg("y"), py::arg("options") = py::dict(), py::arg("gradient_x") = false,
      py::arg("gradient_y") = false, py::arg("label") = "pcdist.evaluate", py::arg("x_weights") = py::none(),
      py::arg("y_weights") = py::none(),
      "metric_specs()[name].evaluate(x, y, options, {gradient_x, gradient_y}) -> Result. x: (N, 3), y: (M, 3);\n"
      "x_weights (N,), y_weights (M,): per-point weights (None: uniform).");
}

}  // namespace pcdist::python

// Batches of pairs in one call: pairs in parallel (OpenMP), each metric single-threaded inside
// (the pattern of upsampler/src/losses.cpp). Backs pcdist.torch.
#include <algorithm>
#include <chrono>
#include <exception>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <omp.h>

#include "binding.hpp"

namespace pcdist::python {
namespace {

/// spec.evaluate of pair i, with its weights when there are any.
metrics::MetricOutput evaluate_one(const metrics::MetricSpec& spec, const std::vector<Cloud>& xs,
                                   const std::vector<Cloud>& ys, const metrics::MetricOptions& options,
                                   const std::vector<metrics::PointWeights>& weights, std::size_t i,
                                   metrics::EvaluationRequest gradients) {
  if (weights.empty()) return spec.evaluate(xs[i], ys[i], options, gradients);
  metrics::MetricOptions weighted = options;
  weighted.set_weights(weights[i]);
  return spec.evaluate(xs[i], ys[i], weighted, gradients);
}

/// One output per pair, gradients as asked; `weights` empty or one per pair. A single pair keeps the
/// metric's own parallelism.
/// @throws std::invalid_argument "pair b: <the metric's reason>" for the first failing pair (b = index)
std::vector<metrics::MetricOutput> evaluate_pairs(const metrics::MetricSpec& spec, const std::vector<Cloud>& xs,
                                                  const std::vector<Cloud>& ys, const metrics::MetricOptions& options,
                                                  const std::vector<metrics::PointWeights>& weights,
                                                  metrics::EvaluationRequest gradients) {
  const auto batch = static_cast<std::int64_t>(xs.size());
  std::vector<metrics::MetricOutput> outputs(xs.size());
  if (batch == 1) {
    outputs[0] = evaluate_one(spec, xs, ys, options, weights, 0, gradients);
    return outputs;
  }
  std::vector<std::exception_ptr> errors(xs.size());
  const int team = static_cast<int>(std::min<std::int64_t>(batch, omp_get_max_threads()));
#pragma omp parallel num_threads(team)
  {
    // The metrics size their own OpenMP regions and per-thread buffers by omp_get_max_threads(), which
    // inside this region still reports the outer count while a nested region gets one thread (see
    // upsampler/src/losses.cpp): one thread per pair, said to the runtime.
    omp_set_num_threads(1);
#pragma omp for schedule(dynamic, 1)
    for (std::int64_t b = 0; b < batch; ++b) {
      const auto i = static_cast<std::size_t>(b);
      try {
        outputs[i] = evaluate_one(spec, xs, ys, options, weights, i, gradients);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  }
  for (std::size_t b = 0; b < errors.size(); ++b) {
    if (!errors[b]) continue;
    try {
      std::rethrow_exception(errors[b]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("pair {}: {}", b, e.what()));
    }
  }
  return outputs;
}

/// What evaluate_pairs / evaluate_padded return.
struct BatchResult {
  std::string metric;
  std::vector<metrics::MetricOutput> outputs;
  double seconds = 0.0;          ///< the whole batch, wall time in C++
  py::ssize_t padded_x = 0, padded_y = 0;  ///< padded sizes (evaluate_padded), 0 for lists
};

BatchResult run(const std::string& name, std::vector<Cloud> xs, std::vector<Cloud> ys, const py::dict& options,
                bool gradient_x, bool gradient_y, const std::string& label, py::handle x_weights,
                py::handle y_weights) {
  const auto& spec = metrics::find_metric(name);
  if (xs.size() != ys.size())
    throw std::invalid_argument(fmt::format("{}: x has {} clouds, y has {}", label, xs.size(), ys.size()));
  if (xs.empty()) throw std::invalid_argument(fmt::format("{}: empty batch", label));
  const metrics::MetricOptions o = to_options(options, label);
  spec.refuse_alternatives(o.values());
  (void)spec.resolve(o.values());  // bad options fail here, once, not per pair
  const std::vector<metrics::PointWeights> weights = to_batch_weights(x_weights, y_weights, xs, ys, label);
  for (std::size_t b = 0; b < weights.size(); ++b)
    require_weights_allowed(spec, xs[b], ys[b], weights[b], fmt::format("{} (pair {})", label, b));
  BatchResult r{.metric = spec.name};
  py::gil_scoped_release release;
  const ThreadScope threads;
  const auto start = std::chrono::steady_clock::now();
  r.outputs = evaluate_pairs(spec, xs, ys, o, weights, {.gradient_x = gradient_x, .gradient_y = gradient_y});
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::vector<PointRows> to_point_list(const py::sequence& list, const std::string& label, std::string_view name) {
  std::vector<PointRows> out;
  out.reserve(list.size());
  for (std::size_t b = 0; b < list.size(); ++b) out.push_back(to_points(list[b], label, fmt::format("{}[{}]", name, b)));
  return out;
}

}  // namespace

void register_batch(py::module_& m) {
  py::class_<BatchResult>(m, "BatchResult", "One metric over B pairs: values, statuses, seconds, gradients.")
      .def_readonly("metric", &BatchResult::metric)
      .def_readonly("seconds", &BatchResult::seconds, "C++ wall time of the whole batch, s")
      .def_property_readonly("values",
                             [](const BatchResult& r) {
                               py::array_t<double> v(static_cast<py::ssize_t>(r.outputs.size()));
                               for (std::size_t b = 0; b < r.outputs.size(); ++b) v.mutable_at(b) = r.outputs[b].value;
                               return v;
                             })
      .def_property_readonly("statuses",
                             [](const BatchResult& r) {
                               py::list s;
                               for (const auto& o : r.outputs) s.append(std::string(metrics::to_string(o.status)));
                               return s;
                             })
      .def_property_readonly("params", [](const BatchResult& r) {
        py::list s;
        for (const auto& o : r.outputs) s.append(params_dict(o.params));
        return s;
      })
      .def_property_readonly("gradients_x",
                             [](py::object self) {
                               py::list out;
                               for (const auto& o : self.cast<const BatchResult&>().outputs) out.append(gradient_view(o.gradient_x, self));
                               return out;
                             },
                             "per pair (n_b, 3) float32 views, None where not asked for")
      .def_property_readonly("gradients_y",
                             [](py::object self) {
                               py::list out;
                               for (const auto& o : self.cast<const BatchResult&>().outputs) out.append(gradient_view(o.gradient_y, self));
                               return out;
                             })
      .def_property_readonly("padded_gradient_x",
                             [](const BatchResult& r) { return padded_gradients(r.outputs, true, r.padded_x); },
                             "(B, N, 3) float32, zero in the padding (evaluate_padded), or None")
      .def_property_readonly("padded_gradient_y",
                             [](const BatchResult& r) { return padded_gradients(r.outputs, false, r.padded_y); });

  m.def(
      "evaluate_pairs",
      [](const std::string& name, const py::sequence& xs, const py::sequence& ys, const py::dict& options,
         bool gradient_x, bool gradient_y, const std::string& label, py::handle x_weights, py::handle y_weights) {
        auto [cx, cy] = centred_pairs(to_point_list(xs, label, "x"), to_point_list(ys, label, "y"), label);
        return run(name, std::move(cx), std::move(cy), options, gradient_x, gradient_y, label, x_weights, y_weights);
      },
      py::arg("name"), py::arg("xs"), py::arg("ys"), py::arg("options") = py::dict(), py::arg("gradient_x") = false,
      py::arg("gradient_y") = false, py::arg("label") = "pcdist.evaluate_pairs", py::arg("x_weights") = py::none(),
      py::arg("y_weights") = py::none(),
      "The metric on pairs (xs[b], ys[b]) of (n_b, 3) / (m_b, 3) arrays, in parallel over pairs -> BatchResult.");
  m.def(
      "evaluate_padded",
      [](const std::string& name, py::handle x, py::handle x_lengths, py::handle y, py::handle y_lengths,
         const py::dict& options, bool gradient_x, bool gradient_y, const std::string& label, py::handle x_weights,
         py::handle y_weights) {
        py::ssize_t nx = 0, ny = 0;
        auto [xs, ys] = centred_pairs(to_padded_points(x, x_lengths, label, "x", &nx),
                                      to_padded_points(y, y_lengths, label, "y", &ny), label);
        BatchResult r =
            run(name, std::move(xs), std::move(ys), options, gradient_x, gradient_y, label, x_weights, y_weights);
        r.padded_x = nx;
        r.padded_y = ny;
        return r;
      },
      py::arg("name"), py::arg("x"), py::arg("x_lengths"), py::arg("y"), py::arg("y_lengths"),
      py::arg("options") = py::dict(), py::arg("gradient_x") = false, py::arg("gradient_y") = false,
      py::arg("label") = "pcdist.evaluate_padded", py::arg("x_weights") = py::none(), py::arg("y_weights") = py::none(),
      "The metric on padded batches x (B, N, 3), y (B, M, 3) with per-cloud lengths (None: all N / M), in\n"
      "parallel over pairs -> BatchResult (padded_gradient_x/_y are (B, N, 3) / (B, M, 3)).");
}

}  // namespace pcdist::python

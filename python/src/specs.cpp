// The metric specs as Python data (pcdist.metric_info is built from it) and the sliced metrics' directions.
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "binding.hpp"
#include "pcdist/metrics/directions.hpp"

namespace pcdist::python {
namespace {

std::string_view type_word(metrics::OptionType t) {
  switch (t) {
    case metrics::OptionType::boolean: return "boolean";
    case metrics::OptionType::integer: return "integer";
    case metrics::OptionType::real: return "real";
    case metrics::OptionType::choice: return "choice";
  }
  return "unknown";
}

py::dict option_dict(const metrics::OptionSpec& o) {
  py::dict d;
  d["name"] = o.name;
  d["type"] = type_word(o.type);
  d["default"] = to_python(o.default_value);
  d["help"] = o.help;
  d["cli_flag"] = o.cli_flag;
  // the spec's "no bound" sentinels (+-1e308) become None
  d["minimum"] = o.minimum > -1e308 ? py::object(py::float_(o.minimum)) : py::none();
  d["maximum"] = o.maximum < 1e308 ? py::object(py::float_(o.maximum)) : py::none();
  d["minimum_exclusive"] = o.minimum_exclusive;
  d["maximum_exclusive"] = o.maximum_exclusive;
  py::list choices;
  for (const auto& c : o.choices) choices.append(to_python(metrics::parse_option_value(o, c)));
  d["choices"] = choices;
  return d;
}

py::dict spec_dict(const metrics::MetricSpec& s) {
  py::dict d;
  d["name"] = s.name;
  d["title"] = s.title;
  d["definition"] = s.definition;
  d["equal_sizes"] = s.equal_sizes;
  d["in_default_set"] = s.in_default_set;
  d["weights"] = s.weights == metrics::WeightSupport::general   ? "general"
                 : s.weights == metrics::WeightSupport::uniform ? "uniform"
                                                                 : "none";
  py::list options;
  for (const auto& o : s.options) options.append(option_dict(o));
  d["options"] = options;
  return d;
}

}  // namespace

void register_specs(py::module_& m) {
  m.def(
      "metric_specs",
      [] {
        py::list out;
        for (const auto& s : metrics::metric_specs()) out.append(spec_dict(s));
        return out;
      },
      "Every metric of pcdist::metrics::metric_specs(), in report order, as dicts (name, title, definition,\n"
      "equal_sizes, in_default_set, weights (per-point weights: general, uniform or none), options: [{name, type, default, help, cli_flag, minimum, maximum,\n"
      "minimum_exclusive, maximum_exclusive, choices}]).");
  m.def(
      "random_directions",
      [](int count, std::int64_t seed) {
        // the sliced metrics read their int64 seed option as its unsigned bits; so does this
        const Directions d = metrics::random_directions(count, static_cast<std::uint64_t>(seed));
        py::array_t<double> out({static_cast<py::ssize_t>(d.rows()), py::ssize_t{3}});
        std::copy(d.data(), d.data() + d.size(), out.mutable_data());
        return out;
      },
      py::arg("count"), py::arg("seed") = 0,
      "The (count, 3) float64 unit directions swd and sgw use for projections=count, seed=seed.");
}

}  // namespace pcdist::python

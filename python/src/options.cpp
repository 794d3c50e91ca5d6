// Python keyword options <-> spec option values (binding.hpp).
#include <climits>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "binding.hpp"

namespace pcdist::python {
namespace {

std::string type_name(py::handle value) { return py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>(); }

metrics::OptionValue to_option_value(py::handle value, std::string_view label, const std::string& key) {
  PyObject* p = value.ptr();
  // bool first: Python's bool is an int. NumPy's bool_ is neither, but says so in its type name.
  if (PyBool_Check(p) || type_name(value) == "bool_") return PyObject_IsTrue(p) == 1;
  if (PyUnicode_Check(p)) return value.cast<std::string>();
  if (PyFloat_Check(p)) return PyFloat_AsDouble(p);
  if (PyIndex_Check(p)) {  // int, numpy integers
    py::int_ i = py::reinterpret_steal<py::int_>(PyNumber_Index(p));
    if (!i) throw py::error_already_set();
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
    if (overflow != 0)
      throw std::invalid_argument(fmt::format("{}: option '{}' = {} does not fit in a signed 64-bit integer", label, key,
                                              py::str(value).cast<std::string>()));
    return static_cast<std::int64_t>(v);
  }
  if (PyObject_HasAttrString(p, "__float__") == 1 && PyObject_HasAttrString(p, "dtype") == 1) {  // numpy floats
    const double v = PyFloat_AsDouble(p);
    if (PyErr_Occurred() != nullptr) throw py::error_already_set();
    return v;
  }
  throw std::invalid_argument(fmt::format("{}: option '{}' must be a bool, int, float or str, got {}", label, key,
                                          type_name(value)));
}

}  // namespace

metrics::MetricOptions to_options(const py::dict& options, std::string_view label) {
  metrics::MetricOptions out;
  for (const auto& [key, value] : options) {
    const auto name = py::str(key).cast<std::string>();
    // None is no value: a keyword given as None is refused, never dropped (a typo or another library's
    // option would otherwise run with the defaults without a word)
    if (value.is_none())
      throw std::invalid_argument(fmt::format("{}: option '{}' = None is not a value (leave it out for its default)",
                                              label, name));
    out.set(name, to_option_value(value, label, name));
  }
  return out;
}

py::object to_python(const metrics::OptionValue& value) {
  return std::visit(
      [](const auto& v) -> py::object {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>) return py::bool_(v);
        else if constexpr (std::is_same_v<T, std::int64_t>) return py::int_(v);
        else if constexpr (std::is_same_v<T, double>) return py::float_(v);
        else return py::str(v);
      },
      value);
}

py::dict params_dict(const std::vector<metrics::MetricParam>& params) {
  py::dict d;
  for (const auto& p : params) d[py::str(p.name)] = to_python(p.value);
  return d;
}

}  // namespace pcdist::python

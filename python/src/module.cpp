// pcdist._pcdist: the C++ half of the Python package `pcdist` (python/pcdist/__init__.py is the API).
#include "binding.hpp"

PYBIND11_MODULE(_pcdist, m) {
  m.doc() = "pcdist C++ metrics (pcdist::metrics::metric_specs()) and point files; use the package `pcdist`, not this module";
  m.attr("__version__") = PCDIST_VERSION;
  pcdist::python::register_threads(m);
  pcdist::python::register_specs(m);
  pcdist::python::register_evaluate(m);
  pcdist::python::register_batch(m);
  pcdist::python::register_details(m);
  pcdist::python::register_io(m);
  pcdist::python::register_evaluation(m);
}

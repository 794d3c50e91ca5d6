# pcdist._pcdist — the pybind11 extension behind the Python package `pcdist` (python/pcdist/).
# Built by `pip install .` from the repository root (setup.py configures with -DPCDIST_BUILD_PYTHON=ON
# and builds only this target), or by hand: cmake -DPCDIST_BUILD_PYTHON=ON ... && cmake --build . --target _pcdist
# The interpreter is the one CMake finds as Python_EXECUTABLE (setup.py passes the one running pip).
if(NOT PCDIST_BUILD_PYTHON)
  return()
endif()
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 REQUIRED CONFIG)

pybind11_add_module(_pcdist
  src/module.cpp src/arrays.cpp src/options.cpp src/evaluate.cpp src/batch.cpp src/details.cpp src/specs.cpp
  src/threads.cpp src/io.cpp src/evaluation.cpp src/weights.cpp)
target_link_libraries(_pcdist PRIVATE pcdist::metrics pcdist::lidar pcdist::evaluate pcdist::build_info fmt::fmt pcdist_warnings)
target_compile_definitions(_pcdist PRIVATE PCDIST_VERSION="${PROJECT_VERSION}")

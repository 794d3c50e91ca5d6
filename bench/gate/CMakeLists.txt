# pcdist_gate_probe — one metric on fixed inputs, instruction-counted under callgrind by gate.py
# (bash scripts/gate.sh; see bench/gate/README.md).
find_path(PCDIST_VALGRIND_INCLUDE valgrind/callgrind.h)
if(NOT PCDIST_VALGRIND_INCLUDE)
  message(STATUS "valgrind/callgrind.h not found: the instruction-count gate is not built")
  return()
endif()
# The metrics compiled for PCDIST_GATE_ARCH: valgrind 3.19 cannot run the AVX-512 code of a -march=native
# build. A build whose PCDIST_MARCH is already that (CI's: scripts/test.sh with PCDIST_MARCH=x86-64-v3)
# counts its own pcdist::metrics; any other compiles a copy of the same sources with the same options.
if(PCDIST_MARCH STREQUAL PCDIST_GATE_ARCH)
  add_library(pcdist_metrics_gate INTERFACE)
  target_link_libraries(pcdist_metrics_gate INTERFACE pcdist_metrics pcdist_arch)  # the probe built alike
else()
  add_library(pcdist_metrics_gate_copy STATIC ${PCDIST_METRICS_SOURCES})
  target_include_directories(pcdist_metrics_gate_copy PUBLIC ${PROJECT_SOURCE_DIR}/metrics/include)
  target_compile_options(pcdist_metrics_gate_copy PUBLIC -march=${PCDIST_GATE_ARCH})
  target_compile_definitions(pcdist_metrics_gate_copy PUBLIC ${PCDIST_EIGEN_ABI_DEFINITIONS})  # as pcdist::metrics
  # position independent, like pcdist::metrics (whose static library also goes into the Python extension)
  set_target_properties(pcdist_metrics_gate_copy PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(pcdist_metrics_gate_copy PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
    PRIVATE nanoflann::nanoflann fmt::fmt pcdist_warnings)
  # the per-file options of metrics/CMakeLists.txt (source properties are per directory)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/metrics/src/auction_emd.cpp PROPERTIES COMPILE_OPTIONS
    "${PCDIST_AUCTION_FP_OPTIONS}")
  if(PCDIST_SINKHORN_VECTOR_OPTIONS)
    set_source_files_properties(${PROJECT_SOURCE_DIR}/metrics/src/sinkhorn.cpp
      ${PROJECT_SOURCE_DIR}/metrics/src/sinkhorn_multiscale.cpp PROPERTIES COMPILE_OPTIONS "${PCDIST_SINKHORN_VECTOR_OPTIONS}")
  endif()
  add_library(pcdist_metrics_gate ALIAS pcdist_metrics_gate_copy)
endif()
add_executable(pcdist_gate_probe probe.cpp)
target_include_directories(pcdist_gate_probe PRIVATE ${PCDIST_VALGRIND_INCLUDE})
target_link_libraries(pcdist_gate_probe PRIVATE pcdist_metrics_gate pcdist_warnings)

if(PCDIST_BUILD_TESTS)
  # The probe itself, natively (no valgrind): lists its probes and runs one.
  add_test(NAME gate.probe_lists COMMAND pcdist_gate_probe --list)
  set_tests_properties(gate.probe_lists PROPERTIES PASS_REGULAR_EXPRESSION "sinkhorn_gradient")
  add_test(NAME gate.probe_lists_every_metric
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_probe_lists_every_metric.sh $<TARGET_FILE:pcdist_gate_probe> $<TARGET_FILE:pcdist>)
  add_test(NAME gate.probe_runs COMMAND pcdist_gate_probe --metric hd)
  add_test(NAME gate.probe_rejects_unknown COMMAND pcdist_gate_probe --metric nope)
  set_tests_properties(gate.probe_rejects_unknown PROPERTIES WILL_FAIL TRUE)
  # The gate bites: unchanged build passes, an injected slowdown fails with exit 1 (one cheap probe).
  add_test(NAME gate.bites COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_gate.sh $<TARGET_FILE:pcdist_gate_probe> hd)
  set_tests_properties(gate.bites PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
    ENVIRONMENT "OMP_WAIT_POLICY=passive")
  set_tests_properties(gate.probe_lists gate.probe_lists_every_metric gate.probe_runs gate.probe_rejects_unknown gate.bites
    PROPERTIES LABELS unit)
endif()

# pcdist_gate_probe — one metric on fixed inputs, instruction-counted under callgrind by gate.py
# (bash scripts/gate.sh; see bench/gate/README.md).
find_path(PCDIST_VALGRIND_INCLUDE valgrind/callgrind.h)
if(NOT PCDIST_VALGRIND_INCLUDE)
  message(STATUS "valgrind/callgrind.h not found: the instruction-count gate is not built")
  return()
endif()
# The same metric sources as pcdist::metrics, compiled for PCDIST_GATE_ARCH: valgrind 3.19 cannot run
# the AVX-512 code of a -march=native build. Counts are of this build.
add_library(pcdist_metrics_gate STATIC ${PCDIST_METRICS_SOURCES})
target_include_directories(pcdist_metrics_gate PUBLIC ${PROJECT_SOURCE_DIR}/metrics/include)
target_compile_options(pcdist_metrics_gate PUBLIC -march=${PCDIST_GATE_ARCH})
target_compile_definitions(pcdist_metrics_gate PUBLIC ${PCDIST_EIGEN_ABI_DEFINITIONS})  # as pcdist::metrics
target_link_libraries(pcdist_metrics_gate PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE nanoflann::nanoflann fmt::fmt pcdist_warnings)
set_source_files_properties(${PROJECT_SOURCE_DIR}/metrics/src/auction_emd.cpp PROPERTIES COMPILE_OPTIONS
  "${PCDIST_AUCTION_FP_OPTIONS}")  # as in pcdist::metrics (metrics/CMakeLists.txt)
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
endif()

# pcdist_gate_probe — one metric on fixed inputs, instruction-counted under callgrind by gate.py.
find_path(PCDIST_VALGRIND_INCLUDE valgrind/callgrind.h)
if(NOT PCDIST_VALGRIND_INCLUDE)
  message(STATUS "valgrind/callgrind.h not found: the instruction-count gate is not built")
  return()
endif()
add_executable(pcdist_gate_probe probe.cpp)
target_include_directories(pcdist_gate_probe PRIVATE ${PCDIST_VALGRIND_INCLUDE})
target_link_libraries(pcdist_gate_probe PRIVATE pcdist::metrics pcdist_warnings)

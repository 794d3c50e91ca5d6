# pcdist_bench — Google Benchmark runtime benchmarks of the metrics (see bench/README.md).
file(GLOB PCDIST_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(pcdist_bench ${PCDIST_BENCH_SOURCES})
target_link_libraries(pcdist_bench PRIVATE pcdist::metrics pcdist::lidar benchmark::benchmark pcdist_arch pcdist_warnings)

# Context for the JSON output. Evaluated at configure time: scripts/bench.sh re-runs the configure step
# before building, so a recorded run carries the revision it was built from ("-dirty": uncommitted edits).
find_package(Git QUIET)
set(pcdist_git_revision "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=12
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE pcdist_git_revision
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
string(TOUPPER "${CMAKE_BUILD_TYPE}" pcdist_build_type_upper)
string(STRIP "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${pcdist_build_type_upper}}" pcdist_cxx_flags)
if(PCDIST_ARCH)
  set(pcdist_march "-march=${PCDIST_ARCH}")
else()
  set(pcdist_march "")
endif()
target_compile_definitions(pcdist_bench PRIVATE
  PCDIST_GIT_REVISION="${pcdist_git_revision}"
  PCDIST_CXX_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  PCDIST_CXX_FLAGS="${pcdist_cxx_flags} ${pcdist_march}"
  PCDIST_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  PCDIST_ARCH_FLAG="${pcdist_march}")

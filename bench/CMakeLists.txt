# pcdist_bench — Google Benchmark runtime benchmarks of the metrics (see bench/README.md).
file(GLOB PCDIST_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(pcdist_bench ${PCDIST_BENCH_SOURCES})
# the JSON's context (revision, compiler, flags, -march) comes from pcdist::build_info, made at build time
target_link_libraries(pcdist_bench PRIVATE pcdist::metrics pcdist::lidar pcdist::build_info benchmark::benchmark
  pcdist_arch pcdist_warnings)

# pcdist_bench — Google Benchmark runtime benchmarks of the metrics.
file(GLOB PCDIST_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(pcdist_bench ${PCDIST_BENCH_SOURCES})
target_link_libraries(pcdist_bench PRIVATE pcdist::metrics pcdist::lidar benchmark::benchmark pcdist_warnings)

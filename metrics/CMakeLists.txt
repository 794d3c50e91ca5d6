# pcdist::metrics — cloud type, nearest neighbours, the six metrics, exact EMD, gradients.
file(GLOB PCDIST_METRICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pcdist_metrics ${PCDIST_METRICS_SOURCES})
add_library(pcdist::metrics ALIAS pcdist_metrics)
# position independent: the static library also ends up inside the Python extension (python/)
set_target_properties(pcdist_metrics PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME metrics)
target_include_directories(pcdist_metrics PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Eigen's alignment, fixed for every -march (top-level CMakeLists.txt): part of the ABI, so PUBLIC.
target_compile_definitions(pcdist_metrics PUBLIC ${PCDIST_EIGEN_ABI_DEFINITIONS})
# No JSON in the metrics (metric_spec.hpp is JSON-free; pcdist::metrics_json below converts). Header-only
# and build-only dependencies are wrapped in $<BUILD_INTERFACE:...> so the exported (static) library does
# not ask consumers for them.
target_link_libraries(pcdist_metrics
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE fmt::fmt $<BUILD_INTERFACE:nanoflann::nanoflann>
    $<BUILD_INTERFACE:pcdist_arch> $<BUILD_INTERFACE:pcdist_warnings>)
# the source list, for the gate's valgrind-runnable copy of this library (bench/gate)
set(PCDIST_METRICS_SOURCES ${PCDIST_METRICS_SOURCES} PARENT_SCOPE)
# The auction computes every cost alike on every CPU (same bids on scalar, AVX2 and AVX-512 kernels):
# no contraction of its scalar a * b + c into fused multiply-adds (GCC contracts by default).
set(PCDIST_AUCTION_FP_OPTIONS -ffp-contract=off PARENT_SCOPE)
set_source_files_properties(src/auction_emd.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# Sinkhorn's streaming log-sum-exp is throughput-bound vector arithmetic: with AVX-512 available
# (-march=native here), full 512-bit vectors instead of GCC's default 256-bit preference make it
# ~1.25x faster (measured at N = 4096, one thread). Harmless where 512-bit vectors do not exist.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-mprefer-vector-width=512 PCDIST_HAS_PREFER_VECTOR_WIDTH)
set(PCDIST_SINKHORN_VECTOR_OPTIONS "")
if(PCDIST_HAS_PREFER_VECTOR_WIDTH)
  set(PCDIST_SINKHORN_VECTOR_OPTIONS -mprefer-vector-width=512)
  set_source_files_properties(src/sinkhorn.cpp src/sinkhorn_multiscale.cpp PROPERTIES COMPILE_OPTIONS ${PCDIST_SINKHORN_VECTOR_OPTIONS})
endif()
set(PCDIST_SINKHORN_VECTOR_OPTIONS ${PCDIST_SINKHORN_VECTOR_OPTIONS} PARENT_SCOPE)  # for the gate's copy (bench/gate)

# pcdist::metrics_json — JSON views of the metric specs (params, options) for callers that write JSON.
add_library(pcdist_metrics_json json/spec_json.cpp)
add_library(pcdist::metrics_json ALIAS pcdist_metrics_json)
target_include_directories(pcdist_metrics_json PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/json/include)
target_link_libraries(pcdist_metrics_json PUBLIC pcdist_metrics nlohmann_json::nlohmann_json PRIVATE fmt::fmt pcdist_arch pcdist_warnings)

# pcdist::metrics — cloud type, nearest neighbours, the six metrics, exact EMD, gradients.
file(GLOB PCDIST_METRICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pcdist_metrics ${PCDIST_METRICS_SOURCES})
add_library(pcdist::metrics ALIAS pcdist_metrics)
target_include_directories(pcdist_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pcdist_metrics
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX pcdist_arch
  PRIVATE nanoflann::nanoflann fmt::fmt pcdist_warnings)
# the source list, for the gate's valgrind-runnable copy of this library (bench/gate)
set(PCDIST_METRICS_SOURCES ${PCDIST_METRICS_SOURCES} PARENT_SCOPE)

# pcdist::sensitivity — sensitivity-curve runner: patch selection, sweeps over pcdist::perturb
# perturbations, metric evaluation, indices, JSON/CSV output. Used by `pcdist sensitivity`.
file(GLOB PCDIST_SENSITIVITY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pcdist_sensitivity ${PCDIST_SENSITIVITY_SOURCES})
add_library(pcdist::sensitivity ALIAS pcdist_sensitivity)
target_include_directories(pcdist_sensitivity PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pcdist_sensitivity
  PUBLIC pcdist::perturb pcdist::metrics pcdist::metrics_json pcdist::lidar nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt OpenMP::OpenMP_CXX pcdist_arch pcdist_warnings)

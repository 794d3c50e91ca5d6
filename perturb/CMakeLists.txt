# pcdist::perturb — seeded perturbation generators (jitter, rotation, ...) and the sweep registry.
# Links pcdist::lidar for the scan-line corruptions (ring fits, KeepRings).
file(GLOB PCDIST_PERTURB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pcdist_perturb ${PCDIST_PERTURB_SOURCES})
add_library(pcdist::perturb ALIAS pcdist_perturb)
set_target_properties(pcdist_perturb PROPERTIES POSITION_INDEPENDENT_CODE ON)  # linked by the Python extension, through evaluate
set_target_properties(pcdist_perturb PROPERTIES EXPORT_NAME perturb)
target_include_directories(pcdist_perturb PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pcdist_perturb PUBLIC pcdist::metrics pcdist::lidar
  PRIVATE fmt::fmt $<BUILD_INTERFACE:pcdist_arch> $<BUILD_INTERFACE:pcdist_warnings>)

# pcdist::perturb — seeded perturbation generators (jitter, rotation, ...) and the sweep registry.
# Links pcdist::lidar for the scan-line corruptions (ring fits, KeepRings).
file(GLOB PCDIST_PERTURB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pcdist_perturb ${PCDIST_PERTURB_SOURCES})
add_library(pcdist::perturb ALIAS pcdist_perturb)
target_include_directories(pcdist_perturb PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pcdist_perturb PUBLIC pcdist::metrics pcdist::lidar PRIVATE fmt::fmt pcdist_warnings)

# pcdist::evaluate — scoring an upsampled scan against its ground truth (F-score, ring recall, range image,
# voxels, bootstrap intervals), and data sets of them (paired files, resume journal, shards and their merge).
# Torch-free: `pcdist evaluate` and `pcdist merge` score files written by any method.
file(GLOB PCDIST_EVALUATE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pcdist_evaluate ${PCDIST_EVALUATE_SOURCES})
add_library(pcdist::evaluate ALIAS pcdist_evaluate)
# position independent: the Python extension (a shared module) links it for pcdist.evaluate_scan
set_target_properties(pcdist_evaluate PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(pcdist_evaluate PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pcdist_evaluate PUBLIC pcdist::metrics pcdist::lidar pcdist::perturb nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt pcdist_arch pcdist_warnings)
# where data/splits.json is (splits.hpp: default_splits_path)
target_compile_definitions(pcdist_evaluate PRIVATE PCDIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

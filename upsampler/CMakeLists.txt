# pcdist::upsampler — the reference lidar upsampler (LibTorch): network, losses over pcdist::metrics,
# dataset, training, checkpoints, evaluation. Public headers that the CLI includes are torch-free
# (config, dataset, training, evaluation, inference, fps, scanline_fidelity); only the sources and the
# torch-facing headers (edge_conv, interpolation, network, losses, checkpoint) include <torch/torch.h>,
# through one precompiled header.
file(GLOB PCDIST_UPSAMPLER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# code_revision() (checkpoints record it): regenerated at every build, rewritten only when it changed
set(pcdist_revision_cpp ${CMAKE_CURRENT_BINARY_DIR}/revision.cpp)
add_custom_target(pcdist_upsampler_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${pcdist_revision_cpp} -P ${PROJECT_SOURCE_DIR}/cmake/revision.cmake
  BYPRODUCTS ${pcdist_revision_cpp} COMMENT "git revision for upsampler checkpoints")
add_library(pcdist_upsampler ${PCDIST_UPSAMPLER_SOURCES} ${pcdist_revision_cpp})
add_dependencies(pcdist_upsampler pcdist_upsampler_revision)
set_source_files_properties(${pcdist_revision_cpp} PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
add_library(pcdist::upsampler ALIAS pcdist_upsampler)
target_include_directories(pcdist_upsampler PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pcdist_upsampler PUBLIC pcdist::metrics pcdist::lidar pcdist::evaluate ${TORCH_LIBRARIES}
  PRIVATE pcdist::metrics_json fmt::fmt nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX pcdist_arch pcdist_warnings)
target_precompile_headers(pcdist_upsampler PRIVATE <torch/torch.h>)

# pcdist::upsampler — the reference lidar upsampler (LibTorch): network, losses over pcdist::metrics,
# dataset, training, checkpoints, evaluation. Public headers that the CLI includes are torch-free
# (config, dataset, runtime, training, evaluation, inference, fps, scanline_fidelity); only the sources and the
# torch-facing headers (edge_conv, interpolation, network, losses, checkpoint) include <torch/torch.h>,
# through one precompiled header.
file(GLOB PCDIST_UPSAMPLER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pcdist_upsampler ${PCDIST_UPSAMPLER_SOURCES})
add_library(pcdist::upsampler ALIAS pcdist_upsampler)
target_include_directories(pcdist_upsampler PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pcdist_upsampler PUBLIC pcdist::metrics pcdist::lidar pcdist::evaluate ${TORCH_LIBRARIES}
  PRIVATE pcdist::build_info pcdist::metrics_json fmt::fmt nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX pcdist_arch pcdist_warnings)
target_precompile_headers(pcdist_upsampler PRIVATE <torch/torch.h>)
# One compiler process per 6 sources (unity build): each loads the precompiled LibTorch header once instead
# of six times. Names in a source's anonymous namespace must therefore differ from its batch-mates'.
set_target_properties(pcdist_upsampler PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)

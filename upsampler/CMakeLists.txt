# pcdist::scan_upsampler — the ScanUpsampler interface (scan_upsampler.hpp) and the non-learned baselines
# behind it (ring_baseline_upsampler.hpp): Torch-free, built without LibTorch too, linked by the core `pcdist`.
set(PCDIST_SCAN_UPSAMPLER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/scan_upsampler.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/ring_baseline_upsampler.cpp)
add_library(pcdist_scan_upsampler STATIC ${PCDIST_SCAN_UPSAMPLER_SOURCES})
add_library(pcdist::scan_upsampler ALIAS pcdist_scan_upsampler)
target_include_directories(pcdist_scan_upsampler PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pcdist_scan_upsampler PUBLIC pcdist::lidar PRIVATE fmt::fmt pcdist_arch pcdist_warnings)
if(NOT PCDIST_WITH_TORCH)
  return()
endif()

# pcdist::upsampler — the reference lidar upsampler (LibTorch): network, losses over pcdist::metrics,
# dataset, training, checkpoints, evaluation. Public headers that the CLI includes are torch-free
# (config, dataset, runtime, training, evaluation, inference, open_upsampler, fps, scanline_fidelity); only the sources and the
# torch-facing headers (edge_conv, interpolation, network, losses, checkpoint, patch_network_upsampler) include <torch/torch.h>,
# through one precompiled header.
file(GLOB PCDIST_UPSAMPLER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM PCDIST_UPSAMPLER_SOURCES ${PCDIST_SCAN_UPSAMPLER_SOURCES})
add_library(pcdist_upsampler ${PCDIST_UPSAMPLER_SOURCES})
add_library(pcdist::upsampler ALIAS pcdist_upsampler)
target_include_directories(pcdist_upsampler PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pcdist_upsampler PUBLIC pcdist::scan_upsampler pcdist::metrics pcdist::lidar pcdist::evaluate ${TORCH_LIBRARIES}
  PRIVATE pcdist::build_info pcdist::metrics_json fmt::fmt nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX pcdist_arch pcdist_warnings)
target_precompile_headers(pcdist_upsampler PRIVATE <torch/torch.h>)
# One compiler process per 6 sources (unity build): each loads the precompiled LibTorch header once instead
# of six times. Names in a source's anonymous namespace must therefore differ from its batch-mates'.
set_target_properties(pcdist_upsampler PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)

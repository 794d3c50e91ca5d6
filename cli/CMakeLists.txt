# The `pcdist` command: one executable, one file per subcommand.
file(GLOB PCDIST_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# Without LibTorch: no `upsample train|run|eval|bench|ablation` (upsample_command.cpp); main.cpp then adds a
# bare `upsample` for the Torch-free `upsample baseline`.
if(NOT PCDIST_WITH_TORCH)
  list(REMOVE_ITEM PCDIST_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/upsample_command.cpp)
endif()
add_executable(pcdist ${PCDIST_CLI_SOURCES})
target_link_libraries(pcdist PRIVATE pcdist::metrics pcdist::metrics_json pcdist::lidar pcdist::perturb pcdist::evaluate pcdist::sensitivity
  $<$<BOOL:${PCDIST_WITH_TORCH}>:pcdist::upsampler> pcdist::build_info CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
  OpenMP::OpenMP_CXX pcdist_arch
  pcdist_warnings)
if(PCDIST_WITH_TORCH)
  target_compile_definitions(pcdist PRIVATE PCDIST_WITH_TORCH)
endif()

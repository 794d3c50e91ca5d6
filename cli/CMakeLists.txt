# The `pcdist` command: one file per subcommand, in pcdist_cli_commands; main.cpp is the entry point.
# `pcdist` links no LibTorch. With LibTorch, `pcdist-upsample` (upsample_main.cpp, upsample_command.cpp)
# is built beside it and serves `pcdist upsample train|run|export|eval|bench` (main.cpp runs it).
file(GLOB PCDIST_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM PCDIST_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/upsample_main.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/upsample_command.cpp)
add_library(pcdist_cli_commands STATIC ${PCDIST_CLI_SOURCES})
target_include_directories(pcdist_cli_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pcdist_cli_commands PUBLIC pcdist::metrics pcdist::metrics_json pcdist::lidar pcdist::perturb
  pcdist::evaluate pcdist::sensitivity pcdist::build_info pcdist::scan_upsampler CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
  OpenMP::OpenMP_CXX PRIVATE pcdist_arch pcdist_warnings)
# One compiler process per 5 sources (unity build): CLI11, fmt, json and Eigen, which every command includes,
# are parsed and instantiated once per batch (a 22-line source took 5 s alone). Names in a source's
# anonymous namespace must therefore differ from its batch-mates', or be overloads (each command's `run`).
set_target_properties(pcdist_cli_commands PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 5)

add_executable(pcdist main.cpp)
target_link_libraries(pcdist PRIVATE pcdist_cli_commands pcdist_arch pcdist_warnings)

if(PCDIST_WITH_TORCH)
  add_executable(pcdist-upsample upsample_main.cpp upsample_command.cpp)
  target_link_libraries(pcdist-upsample PRIVATE pcdist_cli_commands pcdist::upsampler pcdist_arch pcdist_warnings)
endif()

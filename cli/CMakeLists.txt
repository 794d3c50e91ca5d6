# The `pcdist` command: one executable, one file per subcommand.
file(GLOB PCDIST_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(pcdist ${PCDIST_CLI_SOURCES})
target_link_libraries(pcdist PRIVATE pcdist::metrics pcdist::metrics_json pcdist::lidar pcdist::perturb pcdist::evaluate pcdist::sensitivity pcdist::upsampler CLI11::CLI11 fmt::fmt
  nlohmann_json::nlohmann_json pcdist_warnings)

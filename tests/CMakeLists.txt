# pcdist_tests mirrors the source tree: tests/metrics/test_chamfer.cpp tests metrics/src/chamfer.cpp.
file(GLOB_RECURSE PCDIST_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# tests/package/consumer is a separate CMake project, built against the installed package (below)
list(FILTER PCDIST_TEST_SOURCES EXCLUDE REGEX "/tests/package/")
if(NOT PCDIST_WITH_TORCH)
  # what needs LibTorch: the upsampler, `pcdist upsample train|run|...` and the round trip through `upsample run`
  list(FILTER PCDIST_TEST_SOURCES EXCLUDE REGEX "/tests/(upsampler/|cli/test_upsample_command\\.cpp$|cli/test_file_roundtrip\\.cpp$)")
endif()
add_executable(pcdist_tests ${PCDIST_TEST_SOURCES})
target_include_directories(pcdist_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pcdist_tests PRIVATE pcdist::metrics pcdist::lidar pcdist::perturb pcdist::evaluate pcdist::sensitivity
  $<$<BOOL:${PCDIST_WITH_TORCH}>:pcdist::upsampler> GTest::gtest_main nlohmann_json::nlohmann_json fmt::fmt pcdist_arch
  pcdist_warnings)
target_compile_definitions(pcdist_tests PRIVATE
  PCDIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PCDIST_CLI_PATH="$<TARGET_FILE:pcdist>")
add_dependencies(pcdist_tests pcdist)
# Only the upsampler tests that use LibTorch directly get the (large) torch precompiled header.
if(PCDIST_WITH_TORCH)
  target_precompile_headers(pcdist_tests PRIVATE <torch/torch.h>)
  foreach(src ${PCDIST_TEST_SOURCES})
    if(NOT src MATCHES "/tests/upsampler/test_(edge_conv|interpolation|network|losses|checkpoint|training|baselines|baseline_losses)\\.cpp$")
      set_source_files_properties(${src} PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
    endif()
  endforeach()
endif()
include(GoogleTest)
# passive: with ctest -j, busy-waiting OpenMP threads of parallel test processes starve each other
gtest_discover_tests(pcdist_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_WAIT_POLICY=passive")
# scripts/update_readme.py (the README's generated tables) on a scratch README
add_test(NAME scripts.update_readme COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_update_readme.py)
# a -DPCDIST_MARCH the compiler rejects is a configure error naming it
add_test(NAME cmake.bad_march_is_a_configure_error
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cmake/test_bad_march.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/bad-march)
# cmake --install of this build, and a consumer project built against it (package.install_and_consume)
add_subdirectory(package)

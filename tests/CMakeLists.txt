# One GoogleTest executable per library, mirroring the source tree (tests/metrics/test_chamfer.cpp tests
# metrics/src/chamfer.cpp), so that touching a library rebuilds and relinks only its own tests and those
# of what depends on it, and only the tests that need LibTorch load it. Every ctest test carries labels
# (`ctest -L unit`, `ctest -LE pipeline`, `ctest -L torch`):
#   unit      a library's own functions (metrics, lidar, perturb, evaluate, sensitivity, upsampler)
#   cli       the `pcdist` command: the options, errors and outputs of one command at a time
#   pipeline  several commands in a row: files one writes read by the others, shards and merge, resume
#   torch     needs LibTorch (the upsampler, `pcdist upsample`), beside one of the three above
include(GoogleTest)
# Each test executable compiles its sources 6 to a compiler process (unity build): the GoogleTest and
# library headers are parsed once per batch instead of once per source, which halves the tests' build
# time. Names in a source's anonymous namespace must therefore differ from its batch-mates' (shared
# helpers live in support/). -DPCDIST_UNITY_TESTS=OFF builds one source per process.
option(PCDIST_UNITY_TESTS "Build each test executable as unity batches of 6 sources" ON)

# pcdist_add_tests(NAME LABELS ... LIBRARIES ... SOURCES ... [WHOLE_SUITES suite ...] [ONE_TEST_PER_SUITE])
# WHOLE_SUITES: suites whose shared fixture (SetUpTestSuite: files made by running pcdist) is the expensive
# part run as one ctest test each, named after the suite, so the fixture is made once and not once per test.
# ONE_TEST_PER_SUITE: every suite so (found in the sources' TEST and TEST_F lines), for an executable whose
# start-up is the expensive part (loading LibTorch takes ~0.7 s).
function(pcdist_add_tests name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "ONE_TEST_PER_SUITE" "" "LABELS;LIBRARIES;SOURCES;WHOLE_SUITES")
  if(arg_ONE_TEST_PER_SUITE)
    foreach(src ${arg_SOURCES})
      file(STRINGS ${src} lines REGEX "^TEST(_F)?\\([A-Za-z0-9_]+,")
      foreach(line ${lines})
        string(REGEX REPLACE "^TEST(_F)?\\(([A-Za-z0-9_]+),.*" "\\2" suite "${line}")
        list(APPEND arg_WHOLE_SUITES ${suite})
      endforeach()
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${src})  # a new suite: reconfigure
    endforeach()
    list(REMOVE_DUPLICATES arg_WHOLE_SUITES)
  endif()
  add_executable(${name} ${arg_SOURCES})
  set_target_properties(${name} PROPERTIES UNITY_BUILD ${PCDIST_UNITY_TESTS} UNITY_BUILD_BATCH_SIZE 6)
  # GCC warns about a fixture in an anonymous namespace used by TEST_F once the source is #included
  # into a unity batch (no longer the main file): a false positive here
  if(PCDIST_UNITY_TESTS)
    target_compile_options(${name} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-subobject-linkage>)
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${arg_LIBRARIES} GTest::gtest_main nlohmann_json::nlohmann_json fmt::fmt
    pcdist_arch pcdist_warnings)
  target_compile_definitions(${name} PRIVATE PCDIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PCDIST_CLI_PATH="$<TARGET_FILE:pcdist>")
  add_dependencies(${name} pcdist)  # support/run_cli.hpp runs it
  # passive: with ctest -j, busy-waiting OpenMP threads of parallel test processes starve each other
  set(environment ENVIRONMENT "OMP_WAIT_POLICY=passive")
  set(excluded "")
  foreach(suite ${arg_WHOLE_SUITES})
    add_test(NAME ${suite} COMMAND ${name} --gtest_filter=${suite}.*)
    set_tests_properties(${suite} PROPERTIES TIMEOUT 600 LABELS "${arg_LABELS}" ${environment})
    string(APPEND excluded "${suite}.*:")
  endforeach()
  set(filter "")
  if(excluded)
    set(filter TEST_FILTER "-${excluded}")
  endif()
  if(arg_ONE_TEST_PER_SUITE)
    # every suite the executable has is one of those found above (none is left unrun)
    add_test(NAME ${name}.every_suite_runs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/support/every_suite_listed.sh
      $<TARGET_FILE:${name}> ${arg_WHOLE_SUITES})
    set_tests_properties(${name}.every_suite_runs PROPERTIES LABELS "${arg_LABELS}")
    return()
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 ${filter} TEST_LIST ${name}_discovered
    PROPERTIES TIMEOUT 600 ${environment})
  # the labels, a list, which the discovery's PROPERTIES would split: set by a script ctest reads after the
  # discovered tests' own
  set(label_script ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
  file(WRITE ${label_script} "foreach(test IN LISTS ${name}_discovered)\n"
    "  set_tests_properties(\"\${test}\" PROPERTIES LABELS \"${arg_LABELS}\")\nendforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${label_script})
endfunction()

# the sources of tests/DIR, but those named in the remaining arguments
function(pcdist_test_sources out dir)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  foreach(excluded ${ARGN})
    list(REMOVE_ITEM sources ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/${excluded})
  endforeach()
  set(${out} ${sources} PARENT_SCOPE)
endfunction()

pcdist_test_sources(metrics_tests metrics)
pcdist_add_tests(pcdist_metrics_tests LABELS unit LIBRARIES pcdist::metrics pcdist::lidar SOURCES ${metrics_tests})
# the tests that include the auction's inline kernels are built with the auction's floating-point
# options (metrics/CMakeLists.txt): the linker may take a kernel's one definition from either side
set_source_files_properties(metrics/test_auction_bid_scan.cpp metrics/test_auction_leaf_bounds.cpp
  PROPERTIES COMPILE_OPTIONS "${PCDIST_AUCTION_FP_OPTIONS}")
pcdist_test_sources(lidar_tests lidar)
# liblzf: test_point_file_formats.cpp compresses its binary_compressed PCD fixtures
find_package(liblzf CONFIG REQUIRED)
pcdist_add_tests(pcdist_lidar_tests LABELS unit LIBRARIES pcdist::lidar liblzf::liblzf SOURCES ${lidar_tests})
pcdist_test_sources(perturb_tests perturb)
pcdist_add_tests(pcdist_perturb_tests LABELS unit LIBRARIES pcdist::perturb SOURCES ${perturb_tests})
pcdist_test_sources(evaluate_tests evaluate)
pcdist_add_tests(pcdist_evaluate_tests LABELS unit LIBRARIES pcdist::evaluate SOURCES ${evaluate_tests})
pcdist_test_sources(sensitivity_tests sensitivity)
pcdist_add_tests(pcdist_sensitivity_tests LABELS unit LIBRARIES pcdist::sensitivity SOURCES ${sensitivity_tests})

# tests/cli: the command, run as a program (support/run_cli.hpp); the torch ones need pcdist-upsample
set(cli_pipelines test_shard_merge.cpp test_file_roundtrip.cpp)
set(cli_torch test_upsample_command.cpp test_file_roundtrip.cpp)
pcdist_test_sources(cli_tests cli ${cli_pipelines} ${cli_torch})
pcdist_add_tests(pcdist_cli_tests LABELS cli LIBRARIES pcdist::lidar pcdist::metrics SOURCES ${cli_tests}
  WHOLE_SUITES EvaluateCommand UpsampleBaselineCommand)
# test_upsample_dispatch.cpp: what `pcdist upsample` must do with and without pcdist-upsample
target_compile_definitions(pcdist_cli_tests PRIVATE PCDIST_WITH_TORCH=$<BOOL:${PCDIST_WITH_TORCH}>)
pcdist_add_tests(pcdist_pipeline_tests LABELS pipeline LIBRARIES pcdist::lidar SOURCES cli/test_shard_merge.cpp
  WHOLE_SUITES ShardMerge)
if(PCDIST_WITH_TORCH)
  pcdist_add_tests(pcdist_upsample_cli_tests LABELS cli torch LIBRARIES pcdist::lidar SOURCES cli/test_upsample_command.cpp
    WHOLE_SUITES UpsampleCommand)
  pcdist_add_tests(pcdist_upsample_pipeline_tests LABELS pipeline torch LIBRARIES pcdist::lidar
    SOURCES cli/test_file_roundtrip.cpp WHOLE_SUITES FileRoundTrip)
  foreach(target pcdist_cli_tests pcdist_upsample_cli_tests pcdist_upsample_pipeline_tests)
    add_dependencies(${target} pcdist-upsample)
  endforeach()

  # tests/upsampler; only the sources that use LibTorch directly get its (large) precompiled header
  pcdist_test_sources(upsampler_tests upsampler)
  pcdist_add_tests(pcdist_upsampler_tests LABELS unit torch LIBRARIES pcdist::upsampler SOURCES ${upsampler_tests}
    ONE_TEST_PER_SUITE)
  target_precompile_headers(pcdist_upsampler_tests PRIVATE <torch/torch.h>)
  foreach(src ${upsampler_tests})
    if(NOT src MATCHES "/test_(edge_conv|interpolation|network|losses|checkpoint|training|baselines|baseline_losses|scan_upsampler)\\.cpp$")
      set_source_files_properties(${src} PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
    endif()
  endforeach()
  add_dependencies(pcdist_upsampler_tests pcdist-upsample)  # some run `pcdist upsample train`
endif()

# scripts/update_readme.py (the README's generated tables) on a scratch README
add_test(NAME scripts.update_readme COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_update_readme.py)
# scripts/table_support.revision(): a table names the code's revision, "-dirty" only for uncommitted code
add_test(NAME scripts.table_revision COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_table_revision.py)
# scripts/scene_intervals.py: the tables' bootstrap over scenes against exact enumeration of its resamples
add_test(NAME scripts.scene_intervals COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_scene_intervals.py)
# scripts/which_loss_table.py: the loss ablation's table against hand-computed means and paired differences
add_test(NAME scripts.which_loss_table COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_which_loss_table.py)
# scripts/comparison_study_table.py: the comparison study's table against hand-computed means, pairs and verdicts
add_test(NAME scripts.comparison_study_table COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_comparison_study_table.py)
# scripts/publish_models.py: the published cells chosen by their mean validation F over seeds; refusals
add_test(NAME scripts.publish_models COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_publish_models.py)
# scripts/commit_training_state.sh: finished runs, runs in progress and the folders' choices, each in its commit
add_test(NAME scripts.commit_training_state COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_commit_training_state.py)
# scripts/publish_refiner_models.py: the chosen set loss and Huber with their commands; refusals
add_test(NAME scripts.publish_refiner_models COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_publish_refiner_models.py)
# a -DPCDIST_MARCH the compiler rejects is a configure error naming it
add_test(NAME cmake.bad_march_is_a_configure_error
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cmake/test_bad_march.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/bad-march)
set_tests_properties(scripts.update_readme scripts.table_revision scripts.scene_intervals scripts.which_loss_table scripts.comparison_study_table
  scripts.publish_models scripts.publish_refiner_models scripts.commit_training_state cmake.bad_march_is_a_configure_error
  PROPERTIES LABELS unit)
# the core `pcdist` links no LibTorch (so no command but `upsample` loads it)
set(upsample_executable "")
if(PCDIST_WITH_TORCH)
  set(upsample_executable $<TARGET_FILE:pcdist-upsample>)
endif()
add_test(NAME cli.core_links_no_torch
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_links_no_torch.sh $<TARGET_FILE:pcdist> ${upsample_executable})
set_tests_properties(cli.core_links_no_torch PROPERTIES LABELS cli)
# cmake --install of this build, and a consumer project built against it (package.install_and_consume)
add_subdirectory(package)

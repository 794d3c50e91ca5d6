# package.install_and_consume: installs this build tree into a scratch prefix and builds and runs
# examples/cpp (with the checks of consumer_checks.cpp) against it, in a fresh CMake process without
# -march (test_install.sh).
add_test(NAME package.install_and_consume
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install_test)
set_tests_properties(package.install_and_consume PROPERTIES TIMEOUT 300 LABELS pipeline ENVIRONMENT "OMP_WAIT_POLICY=passive")

# A C++ program using the installed pcdist package: every metric between two point files.
#   cmake --install build --prefix P
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=P && cmake --build build-example
#   build-example/pcdist_example A.bin B.ply
# The package test (tests/package/test_install.sh) builds this project as the one downstream consumer,
# with PCDIST_CONSUMER_CHECKS naming its checks program (pcdist_consumer, which also links perturb).
cmake_minimum_required(VERSION 3.20)
project(pcdist_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# the version a project needs (SameMinorVersion: 0.2 accepts 0.2.x); the package test passes this tree's
set(PCDIST_REQUIRED_VERSION "0.2" CACHE STRING "pcdist version to ask for")
find_package(pcdist ${PCDIST_REQUIRED_VERSION} CONFIG REQUIRED)
add_executable(pcdist_example every_metric.cpp)
target_link_libraries(pcdist_example PRIVATE pcdist::metrics pcdist::lidar)

set(PCDIST_CONSUMER_CHECKS "" CACHE FILEPATH "source of the package test's checks program (empty: not built)")
if(PCDIST_CONSUMER_CHECKS)
  add_executable(pcdist_consumer ${PCDIST_CONSUMER_CHECKS})
  target_link_libraries(pcdist_consumer PRIVATE pcdist::metrics pcdist::lidar pcdist::perturb)
endif()

# A C++ program using the installed pcdist package: every metric between two point files.
#   cmake --install build --prefix P
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=P && cmake --build build-example
#   build-example/pcdist_example A.bin B.ply
cmake_minimum_required(VERSION 3.20)
project(pcdist_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

set(PCDIST_REQUIRED_VERSION "0.2" CACHE STRING "pcdist version to ask for")
find_package(pcdist ${PCDIST_REQUIRED_VERSION} CONFIG REQUIRED)
add_executable(pcdist_example every_metric.cpp)
target_link_libraries(pcdist_example PRIVATE pcdist::metrics pcdist::lidar)

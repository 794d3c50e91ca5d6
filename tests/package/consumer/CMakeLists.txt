# A downstream project of the installed pcdist package (tests/package/test_install.sh builds it).
cmake_minimum_required(VERSION 3.20)
project(pcdist_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(pcdist 0.1 CONFIG REQUIRED)
add_executable(pcdist_consumer main.cpp)
target_link_libraries(pcdist_consumer PRIVATE pcdist::metrics pcdist::lidar pcdist::perturb)

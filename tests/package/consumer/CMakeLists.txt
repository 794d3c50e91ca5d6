# A downstream project of the installed pcdist package (tests/package/test_install.sh builds it).
cmake_minimum_required(VERSION 3.20)
project(pcdist_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# the version a project needs (SameMinorVersion: 0.2 accepts 0.2.x); the test passes this tree's
set(PCDIST_REQUIRED_VERSION "0.2" CACHE STRING "pcdist version to ask for")
find_package(pcdist ${PCDIST_REQUIRED_VERSION} CONFIG REQUIRED)
add_executable(pcdist_consumer main.cpp)
target_link_libraries(pcdist_consumer PRIVATE pcdist::metrics pcdist::lidar pcdist::perturb)

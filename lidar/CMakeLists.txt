# pcdist::lidar — point-cloud file formats (and, later, range images, rings, patches, simulator).
file(GLOB PCDIST_LIDAR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(NOT PCDIST_LIDAR_SOURCES)
  # no sources yet: a header-only interface so dependents still configure
  add_library(pcdist_lidar INTERFACE)
  add_library(pcdist::lidar ALIAS pcdist_lidar)
  set_target_properties(pcdist_lidar PROPERTIES EXPORT_NAME lidar)
  target_include_directories(pcdist_lidar INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(pcdist_lidar INTERFACE pcdist::metrics)
  return()
endif()
find_package(PNG REQUIRED)  # render.cpp writes PNGs (libpng-dev)
find_package(liblzf CONFIG REQUIRED)  # format_pcd.cpp reads DATA binary_compressed (liblzf-dev)
# range_projection.cpp parses JSON beam tables (header only: not a dependency of the installed package)
add_library(pcdist_lidar ${PCDIST_LIDAR_SOURCES})
add_library(pcdist::lidar ALIAS pcdist_lidar)
# position independent: the Python extension (a shared module) links it for pcdist.io
set_target_properties(pcdist_lidar PROPERTIES EXPORT_NAME lidar POSITION_INDEPENDENT_CODE ON)
target_include_directories(pcdist_lidar PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pcdist_lidar PUBLIC pcdist::metrics
  PRIVATE fmt::fmt PNG::PNG liblzf::liblzf $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:pcdist_arch> $<BUILD_INTERFACE:pcdist_warnings>)

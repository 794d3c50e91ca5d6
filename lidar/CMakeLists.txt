# pcdist::lidar — point-cloud file formats (and, later, range images, rings, patches, simulator).
file(GLOB PCDIST_LIDAR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(NOT PCDIST_LIDAR_SOURCES)
  # no sources yet: a header-only interface so dependents still configure
  add_library(pcdist_lidar INTERFACE)
  add_library(pcdist::lidar ALIAS pcdist_lidar)
  target_include_directories(pcdist_lidar INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(pcdist_lidar INTERFACE pcdist::metrics)
  return()
endif()
add_library(pcdist_lidar ${PCDIST_LIDAR_SOURCES})
add_library(pcdist::lidar ALIAS pcdist_lidar)
target_include_directories(pcdist_lidar PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pcdist_lidar PUBLIC pcdist::metrics PRIVATE fmt::fmt pcdist_warnings)

# cmake --install <build> --prefix P: the three libraries a downstream project links (pcdist::metrics,
# pcdist::lidar, pcdist::perturb, static unless BUILD_SHARED_LIBS), their public headers, the `pcdist`
# command (and pcdist-upsample beside it, with LibTorch), and the config package P/lib/cmake/pcdist
# (find_package(pcdist CONFIG)). Nothing else is exported: evaluate, sensitivity, the upsampler, tests
# and benchmarks are this project's own.
# -march stays out (pcdist_arch is linked through $<BUILD_INTERFACE:...>); Eigen's alignment is fixed
# by pcdist::metrics' PUBLIC definitions instead (top-level CMakeLists.txt).
include(CMakePackageConfigHelpers)
set(PCDIST_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/pcdist)

install(TARGETS pcdist_metrics pcdist_lidar pcdist_perturb EXPORT pcdistTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# whole include/ folders: headers added later are installed without editing this list
foreach(lib metrics lidar perturb)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${lib}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
    FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(TARGETS pcdist RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(PCDIST_WITH_TORCH)  # `pcdist upsample` runs it from the folder pcdist is in
  install(TARGETS pcdist-upsample RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

install(EXPORT pcdistTargets NAMESPACE pcdist:: DESTINATION ${PCDIST_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/pcdistConfig.cmake.in
  ${PROJECT_BINARY_DIR}/pcdistConfig.cmake INSTALL_DESTINATION ${PCDIST_INSTALL_CMAKEDIR})
# 0.x: a minor release may change the API, so only the same major.minor is compatible
write_basic_package_version_file(${PROJECT_BINARY_DIR}/pcdistConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/pcdistConfig.cmake ${PROJECT_BINARY_DIR}/pcdistConfigVersion.cmake
  DESTINATION ${PCDIST_INSTALL_CMAKEDIR})

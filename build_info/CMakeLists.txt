# pcdist::build_info — version, revision, compiler, build type, -march and flags of this build (build_info.hpp,
# regenerated at every build by cmake/build_info.cmake) and the `provenance` JSON object (provenance.hpp).
string(TOUPPER "${CMAKE_BUILD_TYPE}" pcdist_build_type_upper)
set(pcdist_flags "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${pcdist_build_type_upper}}")
if(PCDIST_MARCH)
  string(APPEND pcdist_flags " -march=${PCDIST_MARCH}")
endif()
if(PCDIST_SANITIZE)
  string(APPEND pcdist_flags " -fsanitize=${PCDIST_SANITIZE}")
endif()
string(STRIP "${pcdist_flags}" pcdist_flags)
set(pcdist_build_info_cpp ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
add_custom_target(pcdist_build_info_source
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${pcdist_build_info_cpp}
    "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}" -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    -DVERSION=${PROJECT_VERSION}
    -DMARCH=${PCDIST_MARCH} "-DCXX_FLAGS=${pcdist_flags}" -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${pcdist_build_info_cpp} COMMENT "build facts (git revision) for provenance")
add_library(pcdist_build_info STATIC ${pcdist_build_info_cpp} provenance.cpp)
add_library(pcdist::build_info ALIAS pcdist_build_info)
add_dependencies(pcdist_build_info pcdist_build_info_source)
set_target_properties(pcdist_build_info PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(pcdist_build_info PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pcdist_build_info PUBLIC nlohmann_json::nlohmann_json PRIVATE OpenMP::OpenMP_CXX pcdist_warnings)

cmake_minimum_required(VERSION 3.20)
# the one source of the version: VERSION (CMake, the Python package and `pcdist --version` read it)
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/VERSION" pcdist_version LIMIT_COUNT 1)
project(pcdist VERSION ${pcdist_version} LANGUAGES CXX)

# Release by default: the metrics are losses in a training loop and must be fast.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Instruction set: -march=${PCDIST_MARCH} for every target: native (default: the machine that builds
# it), x86-64-v3 (AVX2, the portable build CI also tests), x86-64, or empty for the compiler's default
# (any other CPU family: no x86 flag is forced). The metrics give the same answer on each (the auction's
# kernels compute costs alike; tests/metrics/test_auction_emd.cpp). valgrind cannot execute AVX-512, so
# the instruction-count gate counts metrics built for PCDIST_GATE_ARCH (x86 only): this build's own when
# PCDIST_MARCH is the same, else a copy (bench/gate/CMakeLists.txt).
set(PCDIST_MARCH "native" CACHE STRING "Value for -march=: native, x86-64-v3, x86-64, or empty (compiler default)")
set(PCDIST_GATE_ARCH "x86-64-v3" CACHE STRING "-march= of the metrics the gate counts (must run under valgrind)")
# Sanitizers for a checking build, e.g. -DPCDIST_SANITIZE=address,undefined (CI runs the unit tests once so)
set(PCDIST_SANITIZE "" CACHE STRING "Value for -fsanitize= on every target (empty: none)")
if(PCDIST_SANITIZE)
  add_compile_options(-fsanitize=${PCDIST_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${PCDIST_SANITIZE})
endif()
option(PCDIST_BUILD_TESTS "Build the GoogleTest executables (tests/) and their ctest tests" ON)
option(PCDIST_BUILD_BENCH "Build pcdist_bench (Google Benchmark)" ON)
option(PCDIST_WERROR "Treat warnings as errors" OFF)
option(PCDIST_BUILD_PYTHON "Build the Python extension pcdist._pcdist (pip install . sets it)" OFF)

add_library(pcdist_warnings INTERFACE)
target_compile_options(pcdist_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion -Wno-missing-field-initializers
  # GCC 12 false positives inside its own AVX-512 intrinsics headers as Eigen instantiates them, and in
  # libstdc++ 12's operator+(const char*, std::string&&) at -O3 (-Wrestrict, GCC bug 105329)
  $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized -Wno-restrict> $<$<BOOL:${PCDIST_WERROR}>:-Werror>)
# -march is a build detail, linked PRIVATE by every target, never exported. Left alone, Eigen 3.4 would
# make it part of the ABI: EIGEN_MAX_STATIC_ALIGN_BYTES (alignment, hence layout, of fixed-size members)
# and the heap alignment EIGEN_DEFAULT_ALIGN_BYTES = max(ISA ideal, EIGEN_MAX_ALIGN_BYTES) follow the
# vector ISA (16 SSE, 32 AVX, 64 AVX-512), and at 16 Eigen uses glibc malloc/free, above it its own
# hand-made aligned malloc/free: a Cloud allocated on one side and freed on the other would crash.
# pcdist::metrics fixes both to 64 for itself and everything that links it (PUBLIC): 64 is the largest
# value any ISA picks (no smaller fixed value pins the heap alignment), an AVX-512 build keeps today's
# alignment, and code built for any -march (a consumer of the installed package) agrees with the library.
add_library(pcdist_arch INTERFACE)
if(PCDIST_MARCH)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=${PCDIST_MARCH} pcdist_march_supported_${PCDIST_MARCH})
  if(NOT pcdist_march_supported_${PCDIST_MARCH})
    message(FATAL_ERROR "PCDIST_MARCH=${PCDIST_MARCH}: the compiler rejects -march=${PCDIST_MARCH} "
      "(use native, x86-64-v3, x86-64, or empty for the compiler's default)")
  endif()
  target_compile_options(pcdist_arch INTERFACE -march=${PCDIST_MARCH})
endif()
set(PCDIST_EIGEN_ABI_DEFINITIONS EIGEN_MAX_ALIGN_BYTES=64 EIGEN_MAX_STATIC_ALIGN_BYTES=64)

include(GNUInstallDirs)  # CMAKE_INSTALL_INCLUDEDIR etc., used by the libraries' install-tree include paths

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# LibTorch (Debian libtorch-dev) for the reference upsampler; its config lives under /usr/lib/<triplet>/cmake/Torch.
# Optional: without it the upsampler, `pcdist upsample train|run|export|eval|bench` and their tests
# are not built (the default follows whether LibTorch is found on the first configure).
if(NOT DEFINED PCDIST_WITH_TORCH)
  find_package(Torch QUIET)
endif()
if(Torch_FOUND)
  set(pcdist_torch_default ON)
else()
  set(pcdist_torch_default OFF)
endif()
option(PCDIST_WITH_TORCH "Build the LibTorch reference upsampler and `pcdist upsample`" ${pcdist_torch_default})
if(PCDIST_WITH_TORCH AND NOT Torch_FOUND)
  find_package(Torch REQUIRED)
endif()
message(STATUS "pcdist: PCDIST_WITH_TORCH=${PCDIST_WITH_TORCH}")

add_subdirectory(build_info)
add_subdirectory(metrics)
add_subdirectory(lidar)
add_subdirectory(perturb)
add_subdirectory(evaluate)
add_subdirectory(sensitivity)
add_subdirectory(upsampler)  # the LibTorch part only with PCDIST_WITH_TORCH
add_subdirectory(cli)
add_subdirectory(python)  # empty unless PCDIST_BUILD_PYTHON
# cmake --install: pcdist::metrics, pcdist::lidar, pcdist::perturb, their headers, the config package
include(cmake/pcdistInstall.cmake)

if(PCDIST_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
# After enable_testing(): the gate's ctest tests live there. x86 only (its copy is built for PCDIST_GATE_ARCH),
# and not in a sanitizer build (valgrind and the sanitizers' runtimes do not mix).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND NOT PCDIST_SANITIZE)
  add_subdirectory(bench/gate)
else()
  message(STATUS "pcdist: the instruction-count gate is not built (${CMAKE_SYSTEM_PROCESSOR}, PCDIST_SANITIZE='${PCDIST_SANITIZE}')")
endif()
if(PCDIST_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

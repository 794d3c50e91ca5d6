#pragma once
/// @file build_info.hpp
/// How this build of pcdist was made: the facts every JSON's `provenance` records (cli/provenance.hpp,
/// bench/bench_main.cpp, upsampler checkpoints). Generated at build time by cmake/build_info.cmake.

namespace pcdist::build_info {

/// The release version, from the file VERSION (e.g. "0.2.0").
const char* version();
/// `git describe --always --abbrev=12` of the source tree at build time, "-dirty" when uncommitted code
/// (anything but results/ and plots/) was built, or "unknown" outside a git checkout.
const char* revision();
/// Compiler id and version, e.g. "GNU 12.2.0".
const char* compiler();
/// CMAKE_BUILD_TYPE, e.g. "Release".
const char* build_type();
/// The -march value (PCDIST_MARCH), "" for the compiler's default.
const char* march();
/// The compile flags of the build type plus -march and the sanitizers, e.g. "-O3 -DNDEBUG -march=native".
const char* cxx_flags();

}  // namespace pcdist::build_info

// The one main() of pcdist_bench (BENCHMARK_MAIN plus context); the benchmarks live in bench_*.cpp.
// Context added to every output (JSON "context"): pcdist git revision, compiler, flags, build type,
// -march, OpenMP max threads and OMP_WAIT_POLICY. The revision and flags come from CMake (configure time).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cstdlib>
#include <string>

#ifndef PCDIST_GIT_REVISION
#define PCDIST_GIT_REVISION "unknown"
#endif
#ifndef PCDIST_CXX_COMPILER
#define PCDIST_CXX_COMPILER "unknown"
#endif
#ifndef PCDIST_CXX_FLAGS
#define PCDIST_CXX_FLAGS "unknown"
#endif
#ifndef PCDIST_BUILD_TYPE
#define PCDIST_BUILD_TYPE "unknown"
#endif
#ifndef PCDIST_ARCH_FLAG
#define PCDIST_ARCH_FLAG ""
#endif

int main(int argc, char** argv) {
  const char* wait_policy = std::getenv("OMP_WAIT_POLICY");
  benchmark::AddCustomContext("pcdist_git_revision", PCDIST_GIT_REVISION);
  benchmark::AddCustomContext("pcdist_compiler", PCDIST_CXX_COMPILER);
  benchmark::AddCustomContext("pcdist_cxx_flags", PCDIST_CXX_FLAGS);
  benchmark::AddCustomContext("pcdist_build_type", PCDIST_BUILD_TYPE);
  benchmark::AddCustomContext("pcdist_march", PCDIST_ARCH_FLAG);
  benchmark::AddCustomContext("omp_max_threads", std::to_string(omp_get_max_threads()));
  benchmark::AddCustomContext("omp_wait_policy", wait_policy ? wait_policy : "(unset)");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

// The one main() of pcdist_bench (BENCHMARK_MAIN plus context); the benchmarks live in bench_*.cpp.
// Context added to every output (JSON "context"): pcdist git revision, compiler, flags, build type,
// -march (pcdist::build_info, made at build time), OpenMP max threads and OMP_WAIT_POLICY.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cstdlib>
#include <string>

#include "pcdist/build_info.hpp"

int main(int argc, char** argv) {
  const char* wait_policy = std::getenv("OMP_WAIT_POLICY");
  namespace info = pcdist::build_info;
  benchmark::AddCustomContext("pcdist_git_revision", info::revision());
  benchmark::AddCustomContext("pcdist_compiler", info::compiler());
  benchmark::AddCustomContext("pcdist_cxx_flags", info::cxx_flags());
  benchmark::AddCustomContext("pcdist_build_type", info::build_type());
  benchmark::AddCustomContext("pcdist_march", info::march());
  benchmark::AddCustomContext("omp_max_threads", std::to_string(omp_get_max_threads()));
  benchmark::AddCustomContext("omp_wait_policy", wait_policy ? wait_policy : "(unset)");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

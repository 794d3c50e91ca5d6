// The one main() of pcdist_bench; the benchmarks live in bench_*.cpp.
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();

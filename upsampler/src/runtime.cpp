#include "pcdist/upsampler/runtime.hpp"

#include <algorithm>
#include <climits>
#include <thread>

#include <dlfcn.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <omp.h>

#include "pcdist/build_info.hpp"

namespace pcdist::upsampler {

const char* code_revision() { return build_info::revision(); }

bool keep_freed_memory() {
#if defined(__GLIBC__)
  static const bool applied = mallopt(M_MMAP_MAX, 0) == 1 && mallopt(M_TRIM_THRESHOLD, INT_MAX) == 1;
  return applied;
#else
  return false;
#endif
}

bool set_blas_threads(int threads) {
  // Looked up at run time: the BLAS is whichever libblas.so.3 LibTorch was linked against (Debian's
  // alternatives), and only OpenBLAS keeps a thread pool of its own that at::set_num_threads does not reach.
  using SetThreads = void (*)(int);
  static const auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  if (set == nullptr) return false;
  set(threads);
  return true;
}

void set_threads(int threads) {
  keep_freed_memory();
  const int n = threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  at::set_num_threads(n);
  omp_set_num_threads(n);
  set_blas_threads(n);
}

}  // namespace pcdist::upsampler

#include "pcdist/upsampler/runtime.hpp"

#include <algorithm>
#include <thread>

#include <omp.h>

#include "pcdist/build_info.hpp"

namespace pcdist::upsampler {

const char* code_revision() { return build_info::revision(); }

void set_threads(int threads) {
  const int n = threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  at::set_num_threads(n);
  omp_set_num_threads(n);
}

}  // namespace pcdist::upsampler

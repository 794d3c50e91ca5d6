// pcdist.set_num_threads / get_num_threads: the OpenMP thread count of pcdist's calls (binding.hpp).
#include <atomic>
#include <stdexcept>

#include <fmt/format.h>
#include <omp.h>

#include "binding.hpp"

namespace pcdist::python {
namespace {

/// 0: follow the calling thread's OpenMP setting (OMP_NUM_THREADS, or torch.set_num_threads, which sets
/// the same runtime's count); n >= 1: n threads for every pcdist call.
std::atomic<int> g_threads{0};

}  // namespace

ThreadScope::ThreadScope() {
  const int wanted = g_threads.load(std::memory_order_relaxed);
  previous_ = omp_get_max_threads();
  if (wanted > 0 && wanted != previous_) omp_set_num_threads(wanted);
}

ThreadScope::~ThreadScope() {
  if (omp_get_max_threads() != previous_) omp_set_num_threads(previous_);
}

void register_threads(py::module_& m) {
  m.def(
      "set_num_threads",
      [](int n) {
        if (n < 0) throw std::invalid_argument(fmt::format("pcdist.set_num_threads: n must be >= 0, got {}", n));
        g_threads.store(n, std::memory_order_relaxed);
      },
      py::arg("n"),
      "OpenMP threads for pcdist's calls (0: back to the default, the calling thread's OpenMP count, which\n"
      "OMP_NUM_THREADS and torch.set_num_threads set). The caller's own OpenMP setting is restored after each call.");
  m.def(
      "get_num_threads",
      [] {
        const int n = g_threads.load(std::memory_order_relaxed);
        return n > 0 ? n : omp_get_max_threads();
      },
      "The OpenMP thread count pcdist's next call from this thread uses.");
}

}  // namespace pcdist::python

#include "progress_printer.hpp"

#include <chrono>
#include <cstdio>
#include <memory>

#include <fmt/format.h>

namespace pcdist::cli {

metrics::ProgressCallback stderr_progress(std::string label, double interval_s) {
  using Clock = std::chrono::steady_clock;
  struct State {
    Clock::time_point start = Clock::now();
    double next_print_s;  ///< seconds since start at which the next line is due
  };
  auto state = std::make_shared<State>(State{.next_print_s = interval_s});
  return [label = std::move(label), interval_s, state](std::int64_t done, std::int64_t total) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - state->start).count();
    if (elapsed < state->next_print_s || done <= 0 || total <= 0) return;
    state->next_print_s = elapsed + interval_s;
    const double left = elapsed * static_cast<double>(total - done) / static_cast<double>(done);
    fmt::print(stderr, "{}: {} of {} ({:.3g}%) after {:.0f} s, about {:.0f} s left\n", label, done, total,
               100.0 * static_cast<double>(done) / static_cast<double>(total), elapsed, left);
    std::fflush(stderr);
  };
}

}  // namespace pcdist::cli

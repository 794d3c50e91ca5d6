#pragma once
/// @file progress.hpp
/// How a long computation reports how far it is. The libraries never print: a caller that wants
/// progress lines (the CLI) passes a callback and decides when to show what.

#include <cstdint>
#include <functional>

namespace pcdist::metrics {

/// Called with `done` of `total` units of work finished (for swd and sgw: projections), after each
/// chunk of work, from one thread at a time, with `done` increasing to `total`. Must not throw (it may
/// run inside an OpenMP region). An empty callback is not called.
using ProgressCallback = std::function<void(std::int64_t done, std::int64_t total)>;

}  // namespace pcdist::metrics

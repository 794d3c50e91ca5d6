#pragma once
// Progress lines on stderr for long metric evaluations (the libraries never print; they call a
// metrics::ProgressCallback, progress.hpp, and this is the CLI's).

#include <string>

#include "pcdist/metrics/progress.hpp"

namespace pcdist::cli {

/// A callback printing "<label>: <done> of <total> (<percent>%) after <t> s, about <r> s left" on
/// stderr, at most one line per `interval_s` and none before `interval_s` has passed since it was
/// made: a run shorter than that prints nothing. r = t (total - done) / done.
metrics::ProgressCallback stderr_progress(std::string label, double interval_s = 2.0);

}  // namespace pcdist::cli

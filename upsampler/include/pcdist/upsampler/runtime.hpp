#pragma once
/// @file runtime.hpp
/// What every upsampler run shares with the process it runs in: the thread count (torch and OpenMP) and
/// the revision the library was built from (recorded in checkpoints and logs). Torch-free interface.

namespace pcdist::upsampler {

/// The git revision the library was built from: pcdist::build_info::revision() (`git describe --always
/// --dirty`, refreshed at every build; "unknown" outside a checkout). Checkpoints record it.
const char* code_revision();

/// Sets torch's intra-op threads (and OpenMP's) to `threads`, or to all cores for 0.
void set_threads(int threads);

}  // namespace pcdist::upsampler

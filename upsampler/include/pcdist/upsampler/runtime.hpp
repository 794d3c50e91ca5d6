#pragma once
/// @file runtime.hpp
/// What every upsampler run shares with the process it runs in: the thread count (torch and OpenMP) and
/// the revision the library was built from (recorded in checkpoints and logs). Torch-free interface.

namespace pcdist::upsampler {

/// The git revision the library was built from: pcdist::build_info::revision() (`git describe --always
/// --dirty`, refreshed at every build; "unknown" outside a checkout). Checkpoints record it.
const char* code_revision();

/// Sets torch's intra-op threads, OpenMP's and OpenBLAS's (set_blas_threads) to `threads`, or to all cores
/// for 0; and keep_freed_memory().
void set_threads(int threads);

/// Sets OpenBLAS's own thread pool to `threads` (openblas_set_num_threads, found in the loaded libraries).
/// Without it a `--threads 1` run still multiplies matrices on every core: two one-thread trainings on two
/// cores then ran four threads and spent a tenth of their time yielding to each other.
/// Returns false when the process's BLAS is not OpenBLAS (nothing to set).
bool set_blas_threads(int threads);

/// Keeps freed blocks in the heap for reuse instead of returning them to the kernel (glibc mallopt: no block
/// gets a mapping of its own, M_MMAP_MAX 0; no trimming). LibTorch frees and allocates the same activations at
/// every step, and each fresh mapping costs a page fault per 4 KB page: on one CPU thread a PU-GAN forward pass of
/// a 1024-point patch took 2.3x the CPU time with glibc's defaults, the reference network's 1.9x; a PU-Net
/// training epoch with base interp took 1.6x the time with blocks of up to 32 MB kept (glibc's largest mmap
/// threshold) than with every block kept. Results are unchanged; the process keeps its peak heap. Once per
/// process; returns whether both settings were accepted (false without glibc).
bool keep_freed_memory();

}  // namespace pcdist::upsampler

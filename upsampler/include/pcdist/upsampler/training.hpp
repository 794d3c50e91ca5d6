#pragma once
/// @file training.hpp
/// Training the reference upsampler with one loss. Torch-free interface (the CLI includes it).

#include <cstdint>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "pcdist/upsampler/config.hpp"
#include "pcdist/upsampler/dataset.hpp"

namespace pcdist::upsampler {

struct TrainOptions {
  UpsamplerConfig config = config_by_name("quick");
  std::string loss = "swd";  ///< a metric name (parse_loss)
  DataSpec data;
  std::string out;             ///< MODEL.pt, rewritten atomically after every epoch
  std::string log;             ///< JSON-lines log; empty: out + ".jsonl"
  bool resume = false;         ///< continue from `out` (same configuration, loss and seed required)
  std::uint64_t seed = 0;      ///< initial weights, patch draws, shuffling, SWD directions
  int epochs = 0;              ///< > 0 overrides config.epochs
  int threads = 0;             ///< torch / OpenMP threads; 0: all cores
  std::function<void(const std::string&)> progress;  ///< one line per epoch (and per validation)
};

struct TrainSummary {
  int epochs = 0;              ///< epochs completed in total (including resumed ones)
  std::int64_t steps = 0;
  int train_patches = 0, val_patches = 0;
  double seconds = 0.0;        ///< wall time of the training, resumed runs included (theirs from the log)
  double first_loss = 0.0;     ///< mean training loss of the first epoch run here
  double last_loss = 0.0;      ///< of the last epoch
  nlohmann::json last_validation;  ///< mean normalised CD, HD, EMD, SWD of the last validation
};

/// Trains (or resumes) and writes the checkpoint. The pairs come from make_pairs (dataset.hpp): the network
/// gets each pair's input normalised by the input alone, the loss compares its output with the target in
/// that same frame. Each epoch appends one JSON line to the log:
/// {"epoch", "step", "loss", "seconds" (training time so far, across resumes), "lr"} and, every
/// config.val_every epochs and at the end,
/// "val": {"cd", "hd", "emd", "swd"} on the held-out patches. Deterministic per seed up to the
/// floating-point reduction order of multi-threaded kernels.
/// @throws std::invalid_argument / std::runtime_error for bad options, data or a mismatching checkpoint.
TrainSummary train_upsampler(const TrainOptions& options);

/// Sets torch's intra-op threads (and OpenMP's) to `threads`, or to all cores for 0.
void set_threads(int threads);

}  // namespace pcdist::upsampler

#pragma once
/// @file training.hpp
/// Training the reference upsampler with one loss. Torch-free interface (the CLI includes it).

#include <cstdint>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pcdist/upsampler/config.hpp"
#include "pcdist/metrics/metric_spec.hpp"
#include "pcdist/upsampler/dataset.hpp"

namespace pcdist::upsampler {

struct TrainOptions {
  UpsamplerConfig config = config_by_name("quick");
  std::string loss = "swd";  ///< a metric name (parse_loss)
  /// Over the loss's training defaults (training_loss, losses.hpp), e.g. {"p": 2} or {"relative_gap": 0.05};
  /// validated against the metric's spec. A "seed" here is ignored: config.redraw_directions decides.
  std::map<std::string, metrics::OptionValue> loss_options;
  DataSpec data;
  std::string out;             ///< MODEL.pt, rewritten atomically after every epoch
  std::string log;             ///< JSON-lines log; empty: out + ".jsonl"
  /// Continue from `out`. The checkpoint's provenance (configuration, loss and its options, seed, data,
  /// code revision) must equal this run's, else the run is refused (ResumeRefused), unless `force`.
  bool resume = false;
  bool force = false;
  std::uint64_t seed = 0;      ///< initial weights, patch draws, augmentation, shuffling, SWD directions
  int epochs = 0;              ///< > 0 overrides config.epochs
  /// torch / OpenMP threads; 0: all cores. The same seed, build and thread count give bit-identical
  /// checkpoints (deterministic kernels, seeded data order); another thread count may change the
  /// floating-point reduction order.
  int threads = 1;
  std::function<void(const std::string&)> progress;  ///< one line per epoch (and per validation)
};

/// What train_upsampler throws when it refuses to resume: the checkpoint's provenance differs from the run's
/// (provenance_differences, checkpoint.hpp) and force is not set. what(): "<checkpoint>: cannot resume, the
/// checkpoint differs from this run in <differences> (TrainOptions::force resumes anyway)".
struct ResumeRefused : std::runtime_error {
  ResumeRefused(std::string checkpoint, std::vector<std::string> differences);
  std::string checkpoint;                ///< TrainOptions::out
  std::vector<std::string> differences;  ///< "config.epochs: 8 vs 12", "seed: 3 vs 4", ...
};

struct TrainSummary {
  int epochs = 0;              ///< epochs completed in total (including resumed ones)
  std::int64_t steps = 0;
  int train_patches = 0, val_patches = 0;
  double seconds = 0.0;        ///< wall time of the training, resumed runs included (theirs from the log)
  double first_loss = 0.0;     ///< mean training loss of the first epoch run here (NaN when none ran)
  double last_loss = 0.0;      ///< of the last epoch, run here or before a resume (from the checkpoint)
  nlohmann::json last_validation;  ///< mean normalised CD, HD, EMD, SWD of the last validation
};

/// Trains (or resumes) and writes the checkpoint after every epoch. The pairs come from make_pairs
/// (dataset.hpp), redrawn every epoch when config.redraw_patches and augmented (augment_pair: angle uniform in
/// [0, 2 pi), mirror with probability 1/2, per pair and epoch) when config.augment: the network gets each
/// pair's input normalised by the input alone, the loss compares its output with the target in that frame.
/// The learning rate follows config.lr_schedule over all epochs' steps. The log is JSON lines:
///   {"event": "start" | "resume", "revision", "config", "loss", "loss_options", "seed", "data",
///    "splits" ({"file_hash", "train", "validation"}: the splits file and names the scans came from),
///    "train_scans", "val_scans", "threads", "forced" (resume only: the provenance differences accepted)}
///   then, for a fresh run, {"epoch": 0, "step": 0, "seconds": 0, "val"} (the untrained network), then one line per epoch: {"epoch", "step", "loss" (mean training loss of the epoch), "lr" (at its last
///   step), "seconds" (training time so far, across resumes), "steps_per_second" (this epoch's)} and, every
///   config.val_every epochs and at the end, "val" on the held-out patches: {"loss" (the training loss,
///   fixed directions), "cd", "hd", "emd", "swd" (normalised, as score_patch), "f_0.1" and
///   "dropped_recall_0.1" (metres: F-score and recall on the target's dropped-ring points at 0.1 m)}.
/// Deterministic per (seed, build, threads).
/// @throws std::invalid_argument / std::runtime_error for bad options, data or a mismatching checkpoint.
TrainSummary train_upsampler(const TrainOptions& options);

}  // namespace pcdist::upsampler

#pragma once
/// @file checkpoint.hpp
/// Checkpoints: the network's parameters, the Adam state and a JSON header (provenance: configuration,
/// loss and its options, seed, data and its splits (file hash, names), code revision; progress: epoch, step, last loss) in one torch archive. Written atomically (PATH.tmp, then rename), so a crash never
/// leaves a half-written model behind.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "pcdist/metrics/metric_spec.hpp"
#include "pcdist/upsampler/config.hpp"
#include "pcdist/upsampler/patch_model.hpp"

namespace pcdist::upsampler {

struct CheckpointMeta {
  UpsamplerConfig config;
  std::string loss = "swd";  ///< a metric name (parse_loss)
  int epoch = 0;              ///< epochs completed
  std::int64_t step = 0;      ///< optimiser steps taken
  std::uint64_t seed = 0;
  std::string data;           ///< DataSpec::describe()
  std::map<std::string, metrics::OptionValue> loss_options;  ///< TrainOptions::loss_options
  std::string revision = "unknown";  ///< code_revision() of the build that wrote it
  double last_loss = 0.0;     ///< mean training loss of the last epoch completed (0 before the first)
  std::string splits_hash;    ///< ScanSplit::splits_hash of the splits file the scans were chosen by ("" before named splits)
  std::string train_split;    ///< DataSpec::train_split
  std::string val_split;      ///< DataSpec::val_split
};

/// The provenance fields in which `a` and `b` differ ("config.epochs: 8 vs 12", "revision: x vs y", ...);
/// empty when a run of `b` may resume from a checkpoint of `a`. Epoch, step and last loss are progress, not
/// provenance.
std::vector<std::string> provenance_differences(const CheckpointMeta& a, const CheckpointMeta& b);

/// The "format" of a patch-model checkpoint's header.
inline constexpr const char* kPatchModelFormat = "pcdist-upsampler-1";

/// An opened checkpoint archive and its JSON header (the archive's "meta" string), read once. Every kind of
/// model file of the suite (patch models, the ring refiner) is a torch archive with such a header.
struct CheckpointFile {
  std::filesystem::path path;
  torch::serialize::InputArchive archive;
  nlohmann::json header;
  /// The header's "format" (kPatchModelFormat, kRingRefinerFormat of ring_refiner.hpp); "" when it has none.
  [[nodiscard]] std::string format() const;
};

/// Opens `path` and parses its header. @throws std::runtime_error "<path>: cannot open", "<path>: not a pcdist
/// upsampler checkpoint (...)" (not a torch archive, or no header), "<path>: bad checkpoint header: ..." (not
/// JSON).
CheckpointFile open_checkpoint(const std::filesystem::path& path);

/// The patch-model header of an opened checkpoint. @throws std::runtime_error "<path>: bad checkpoint header:
/// ..." for another format or a missing or bad field.
CheckpointMeta checkpoint_meta(const CheckpointFile& file);

/// Writes `archive` to `path` atomically (PATH.tmp, then rename: a crash leaves no half-written file).
/// @throws std::runtime_error naming the file when it cannot be written.
void save_archive_atomically(const std::filesystem::path& path, torch::serialize::OutputArchive& archive);

/// Writes `path` atomically. `optimizer` may be null (a model-only file); `discriminator_optimizer` is a
/// GAN's second optimiser (null for every other model).
/// @throws std::runtime_error naming the file when it cannot be written.
void save_checkpoint(const std::filesystem::path& path, PatchModel& net, torch::optim::Adam* optimizer,
                     const CheckpointMeta& meta, torch::optim::Adam* discriminator_optimizer = nullptr);

/// The header of a checkpoint. @throws std::runtime_error "<path>: cannot open" / "<path>: not a pcdist
/// upsampler checkpoint (...)".
CheckpointMeta read_checkpoint_meta(const std::filesystem::path& path);

/// Loads parameters (and the optimiser state when `optimizer` is not null) into `net`, which must have been
/// built with the checkpoint's network configuration. @throws std::runtime_error naming the file and both
/// configurations when they differ.
CheckpointMeta load_checkpoint(const std::filesystem::path& path, PatchModel& net, torch::optim::Adam* optimizer,
                               torch::optim::Adam* discriminator_optimizer = nullptr);
/// The same from an opened checkpoint (its archive is read, not reopened).
CheckpointMeta load_checkpoint(CheckpointFile& file, PatchModel& net, torch::optim::Adam* optimizer,
                               torch::optim::Adam* discriminator_optimizer = nullptr);

/// A network built from the checkpoint's configuration (make_model: the model it names) with its
/// parameters, in eval mode.
/// @param expected if not null, the configuration name the caller expects ("model of another configuration"
///   is an error naming both).
PatchModelPtr load_model(const std::filesystem::path& path, CheckpointMeta* meta = nullptr,
                        const std::string* expected = nullptr);
/// The same from an opened checkpoint (its archive is read, not reopened).
PatchModelPtr load_model(CheckpointFile& file, CheckpointMeta* meta = nullptr, const std::string* expected = nullptr);

}  // namespace pcdist::upsampler

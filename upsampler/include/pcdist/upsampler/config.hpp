#pragma once
/// @file config.hpp
/// Hyper-parameters of the reference upsampler (network widths, patch size, training budget), as named
/// configurations: `paper` (the paper's setting, for a GPU) and `quick` (sized for a 2-core CPU ablation),
/// plus `smoke` (a tiny network for tests). Torch-free.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace pcdist::upsampler {

/// A training loss is any metric of pcdist::metrics::metric_specs() (all have analytic gradients), by
/// name. Returns `name` when it is one; @throws std::invalid_argument listing the metric names otherwise.
std::string parse_loss(std::string_view name);

/// Network and training hyper-parameters. Every field is stored in checkpoints; a checkpoint is only
/// loaded into a network of the same configuration.
struct UpsamplerConfig {
  std::string name = "quick";
  // --- network (DESIGN.md section 1) ---
  std::int64_t patch_points = 256;  ///< n: input patch size; output and target have 2n points
  std::int64_t channels = 48;       ///< C: feature width of Ext and of Exp's output per point
  std::int64_t global_channels = 128; ///< width of the Linear + max-pool global feature
  std::int64_t k = 12;              ///< neighbours of every EdgeConv (kNN in feature space)
  std::int64_t ratio = 4;           ///< r: farthest point sampling N -> N/r
  std::int64_t rec_hidden = 48;     ///< hidden width of Rec's linear layers
  bool residual = true;             ///< Rec predicts offsets added to the duplicated input points
  // --- data ---
  int patches_per_scan = 40;        ///< training patches drawn per training scan
  int val_patches_per_scan = 8;     ///< validation / evaluation patches per held-out scan
  // --- training ---
  int epochs = 15;                  ///< passes over the training patches (quick: 40, see config_by_name)
  int batch = 8;                    ///< patches per step
  double learning_rate = 2e-3;      ///< Adam
  int swd_projections = 100;        ///< L of the swd/sgw losses (every loss with a "projections" option; new directions every step)
  int val_every = 5;                ///< epochs between validations (and the last epoch)
};

/// The named configurations: "paper", "quick", "smoke". @throws std::invalid_argument for other names.
UpsamplerConfig config_by_name(std::string_view name);
/// The names config_by_name accepts.
std::vector<std::string> config_names();

/// JSON round trip (checkpoints, logs). from_json throws std::invalid_argument on a missing field.
nlohmann::json to_json(const UpsamplerConfig& config);
UpsamplerConfig config_from_json(const nlohmann::json& json);
/// True when the network-shaping fields agree (what a checkpoint must match to be loaded).
bool same_network(const UpsamplerConfig& a, const UpsamplerConfig& b);

}  // namespace pcdist::upsampler

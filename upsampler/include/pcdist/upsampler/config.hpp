#pragma once
/// @file config.hpp
/// Hyper-parameters of the reference upsampler (network widths, patch size, training budget), as named
/// configurations: `paper` (the paper's setting, for a GPU), `reference` (the paper's 1024 -> 2048 ablation
/// setting sized for 2 CPU cores, residual on the interp baseline), `quick` (the old 256-point toy budget),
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
  /// The architecture (patch_model.hpp): points (the reference network), punet, 3pu, pugan, fcae. The
  /// widths below shape `points`; the baselines and fcae have their own published layer lists, reduced.
  std::string model = "points";
  // --- network (the paper's, docs/upsampling.md) ---
  std::int64_t patch_points = 256;  ///< n: input patch size; output and target have 2n points
  std::int64_t channels = 48;       ///< C: feature width of Ext and of Exp's output per point
  std::int64_t global_channels = 128; ///< width of the Linear + max-pool global feature
  std::int64_t k = 12;              ///< neighbours of every EdgeConv (kNN in feature space)
  std::int64_t ratio = 4;           ///< r: farthest point sampling N -> N/r
  std::int64_t rec_hidden = 48;     ///< hidden width of Rec's linear layers
  bool residual = true;             ///< Rec predicts offsets added to the base points (see `base`)
  /// What the offsets are added to. "duplicate": output 2i + s = input i + offset (the paper's network).
  /// "interp": the network also gets, per input point, its partner on the new ring from the interp
  /// baseline (lidar::upsample_rings, input channels xyz ++ partner - xyz); output 2i = input i exactly
  /// (a kept point is already right) and 2i + 1 = partner i + offset. A network that learned nothing is
  /// then the interp baseline, not the input duplicated.
  std::string base = "duplicate";
  /// Per point, where the sensor is: the unit direction from the point to the sensor origin and the log of
  /// that distance, both in the normalised frame (4 more input channels). Centring a patch hides how far and
  /// in which direction the sensor is, which decides the shape of every scan line (a ring's spacing on flat
  /// ground grows as range^2): the interp baseline's error on the ground is a function of it.
  bool sensor_features = false;
  // --- data ---
  int patches_per_scan = 40;        ///< training patches drawn per training scan
  int val_patches_per_scan = 8;     ///< validation / evaluation patches per held-out scan
  // --- training ---
  int epochs = 15;                  ///< passes over the training patches (quick: 40, see config_by_name)
  int batch = 8;                    ///< patches per step
  double learning_rate = 2e-3;      ///< Adam
  int swd_projections = 100;        ///< L of the swd/sgw losses (every loss with a "projections" option; new directions every step)
  int val_every = 5;                ///< epochs between validations (and the last epoch)
  /// "constant" or "cosine": lr(t) = lr_min + (lr - lr_min) (1 + cos(pi t / T)) / 2 over the T steps of
  /// all epochs, lr_min = learning_rate * lr_final_fraction.
  std::string lr_schedule = "constant";
  double lr_final_fraction = 0.05;
  bool redraw_directions = true;    ///< losses with a "seed" option (swd, sgw): new directions every step, else one fixed set
  bool redraw_patches = false;      ///< draw new training patches every epoch (else one fixed set)
  bool augment = false;             ///< random rotation about z and mirror in y of every training patch, per epoch
};

/// The input channels of a network of `config`: 3 (xyz), + 3 for base interp (the partner), + 4 with
/// sensor_features.
std::int64_t input_channels(const UpsamplerConfig& config);
/// Learning rate at optimiser step `step` of `total_steps` under config.lr_schedule.
double learning_rate_at(const UpsamplerConfig& config, std::int64_t step, std::int64_t total_steps);

/// The architectures UpsamplerConfig::model may name: points, punet, 3pu, pugan, fcae.
std::vector<std::string> model_names();
/// True for the published comparison baselines (punet, 3pu, pugan), which see xyz only and train with
/// their own published objectives (objective.hpp).
bool is_baseline_model(std::string_view model);

/// The metric a baseline's published objective reconstructs with (its `loss` in checkpoints and logs):
/// punet and pugan "emd", 3pu "cd" (truncated, objective.hpp); "" for points and fcae, which train with any
/// metric.
std::string published_loss(std::string_view model);

/// The named configurations: "reference", "paper", "quick", "smoke". @throws std::invalid_argument for other names.
UpsamplerConfig config_by_name(std::string_view name);
/// The names config_by_name accepts.
std::vector<std::string> config_names();

/// The rule every configuration obeys, for every architecture: model one of model_names(); a model other than
/// points sees xyz only (base duplicate, no sensor features); base duplicate or interp; lr_schedule constant
/// or cosine; lr_final_fraction in (0, 1]. @throws std::invalid_argument naming the field otherwise.
void check_config(const UpsamplerConfig& config);

/// JSON round trip (checkpoints, logs). from_json throws std::invalid_argument on a missing field (the
/// fields added after the first checkpoints, base .. augment, default to the old behaviour) or a bad value.
nlohmann::json to_json(const UpsamplerConfig& config);
UpsamplerConfig config_from_json(const nlohmann::json& json);
/// True when the network-shaping fields agree (what a checkpoint must match to be loaded).
bool same_network(const UpsamplerConfig& a, const UpsamplerConfig& b);

}  // namespace pcdist::upsampler

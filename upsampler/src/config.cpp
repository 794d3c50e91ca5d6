#include "pcdist/upsampler/config.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "pcdist/metrics/metric_spec.hpp"

namespace pcdist::upsampler {

std::string parse_loss(std::string_view name) {
  if (!metrics::is_metric(name))
    throw std::invalid_argument(
        fmt::format("unknown loss '{}' (any metric: {})", name, fmt::join(metrics::metric_names(), ", ")));
  return std::string(name);
}

UpsamplerConfig config_by_name(std::string_view name) {
  UpsamplerConfig c;
  if (name == "quick") {
    // the defaults, with the epoch budget that keeps training cd, emd and swd one after the other well under
    // 25 minutes on the project's 2-core machine (~4 s per epoch per loss, 30 steps of 8 patches)
    c.epochs = 40;
    return c;
  }
  if (name == "reference") {
    // The paper's ablation setting (2x of 1024-point patches) on 2 CPU cores: the quick widths, the interp
    // baseline as the base of the residual, KITTI + simulator patches redrawn and augmented every epoch,
    // a cosine learning-rate decay. Epochs sized from the measured speed (README "Training at scale").
    c.name = "reference";
    c.patch_points = 1024;
    c.base = "interp";
    c.sensor_features = true;
    c.patches_per_scan = 24;
    c.val_patches_per_scan = 8;
    c.epochs = 12;  // 864 steps: cd ~5 min, swd ~6, emd ~9 on one core beside another run (measured, README)
    c.batch = 4;
    c.learning_rate = 1e-3;
    c.val_every = 1;
    c.lr_schedule = "cosine";
    c.redraw_patches = true;
    c.augment = true;
    return c;
  }
  if (name == "paper") {
    // The paper (docs/upsampling.md, "The paper's setup"): 2048-point input patches, Adam, 2000 epochs on a 24 GB GPU. The paper does not
    // list its widths; these are DGCNN-like (C = 128, global 512), documented, not run on this machine.
    c.name = "paper";
    c.patch_points = 2048;
    c.channels = 128;
    c.global_channels = 512;
    c.k = 20;
    c.ratio = 4;
    c.rec_hidden = 128;
    c.patches_per_scan = 64;
    c.val_patches_per_scan = 16;
    c.epochs = 2000;
    c.learning_rate = 1e-3;
    c.batch = 16;
    c.val_every = 50;
    return c;
  }
  if (name == "smoke") {
    c.name = "smoke";
    c.patch_points = 64;
    c.channels = 8;
    c.global_channels = 16;
    c.k = 4;
    c.ratio = 4;
    c.rec_hidden = 8;
    c.patches_per_scan = 8;
    c.val_patches_per_scan = 2;
    c.epochs = 3;
    c.batch = 4;
    c.learning_rate = 3e-3;
    c.swd_projections = 20;
    c.val_every = 1;
    return c;
  }
  throw std::invalid_argument(fmt::format("unknown upsampler config '{}' (reference, paper, quick, smoke)", name));
}

std::vector<std::string> model_names() { return {"points", "punet", "3pu", "pugan", "fcae"}; }

bool is_baseline_model(std::string_view model) { return model == "punet" || model == "3pu" || model == "pugan"; }

std::string published_loss(std::string_view model) {
  if (model == "punet" || model == "pugan") return "emd";
  if (model == "3pu") return "cd";
  return "";
}

std::vector<std::string> config_names() { return {"reference", "paper", "quick", "smoke"}; }

std::int64_t input_channels(const UpsamplerConfig& config) {
  return 3 + (config.base == "interp" ? 3 : 0) + (config.sensor_features ? 4 : 0);
}

double learning_rate_at(const UpsamplerConfig& c, std::int64_t step, std::int64_t total_steps) {
  if (c.lr_schedule != "cosine" || total_steps <= 1) return c.learning_rate;
  const double t = std::clamp(static_cast<double>(step) / static_cast<double>(total_steps - 1), 0.0, 1.0);
  const double low = c.learning_rate * c.lr_final_fraction;
  return low + (c.learning_rate - low) * 0.5 * (1.0 + std::cos(std::numbers::pi * t));
}

void check_config(const UpsamplerConfig& c) {
  const auto models = model_names();
  if (std::find(models.begin(), models.end(), c.model) == models.end())
    throw std::invalid_argument(fmt::format("upsampler config: model must be one of {}, got '{}'", fmt::join(models, ", "), c.model));
  if (c.model == "fcae" && (c.base != "duplicate" || c.sensor_features))
    throw std::invalid_argument("upsampler config: model fcae reconstructs xyz patches (base duplicate, no sensor features)");
  if (c.base != "duplicate" && c.base != "interp")
    throw std::invalid_argument(fmt::format("upsampler config: base must be duplicate or interp, got '{}'", c.base));
  if (c.lr_schedule != "constant" && c.lr_schedule != "cosine")
    throw std::invalid_argument(fmt::format("upsampler config: lr_schedule must be constant or cosine, got '{}'", c.lr_schedule));
  if (!(c.lr_final_fraction > 0.0 && c.lr_final_fraction <= 1.0))
    throw std::invalid_argument(fmt::format("upsampler config: lr_final_fraction must be in (0, 1], got {}", c.lr_final_fraction));
}

nlohmann::json to_json(const UpsamplerConfig& c) {
  return {{"name", c.name},
          {"model", c.model},
          {"patch_points", c.patch_points},
          {"channels", c.channels},
          {"global_channels", c.global_channels},
          {"k", c.k},
          {"ratio", c.ratio},
          {"rec_hidden", c.rec_hidden},
          {"residual", c.residual},
          {"patches_per_scan", c.patches_per_scan},
          {"val_patches_per_scan", c.val_patches_per_scan},
          {"epochs", c.epochs},
          {"batch", c.batch},
          {"learning_rate", c.learning_rate},
          {"swd_projections", c.swd_projections},
          {"val_every", c.val_every},
          {"base", c.base},
          {"sensor_features", c.sensor_features},
          {"lr_schedule", c.lr_schedule},
          {"lr_final_fraction", c.lr_final_fraction},
          {"redraw_directions", c.redraw_directions},
          {"redraw_patches", c.redraw_patches},
          {"augment", c.augment}};
}

UpsamplerConfig config_from_json(const nlohmann::json& j) {
  try {
    UpsamplerConfig c;
    c.name = j.at("name").get<std::string>();
    c.model = j.value("model", c.model);
    c.patch_points = j.at("patch_points").get<std::int64_t>();
    c.channels = j.at("channels").get<std::int64_t>();
    c.global_channels = j.at("global_channels").get<std::int64_t>();
    c.k = j.at("k").get<std::int64_t>();
    c.ratio = j.at("ratio").get<std::int64_t>();
    c.rec_hidden = j.at("rec_hidden").get<std::int64_t>();
    c.residual = j.at("residual").get<bool>();
    c.patches_per_scan = j.at("patches_per_scan").get<int>();
    c.val_patches_per_scan = j.at("val_patches_per_scan").get<int>();
    c.epochs = j.at("epochs").get<int>();
    c.batch = j.at("batch").get<int>();
    c.learning_rate = j.at("learning_rate").get<double>();
    c.swd_projections = j.at("swd_projections").get<int>();
    c.val_every = j.at("val_every").get<int>();
    c.base = j.value("base", c.base);
    c.sensor_features = j.value("sensor_features", c.sensor_features);
    c.lr_schedule = j.value("lr_schedule", c.lr_schedule);
    c.lr_final_fraction = j.value("lr_final_fraction", c.lr_final_fraction);
    c.redraw_directions = j.value("redraw_directions", c.redraw_directions);
    c.redraw_patches = j.value("redraw_patches", c.redraw_patches);
    c.augment = j.value("augment", c.augment);
    check_config(c);
    return c;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(fmt::format("upsampler config: {}", e.what()));
  }
}

bool same_network(const UpsamplerConfig& a, const UpsamplerConfig& b) {
  return a.model == b.model && a.patch_points == b.patch_points && a.channels == b.channels && a.global_channels == b.global_channels &&
         a.k == b.k && a.ratio == b.ratio && a.rec_hidden == b.rec_hidden && a.residual == b.residual &&
         a.base == b.base && a.sensor_features == b.sensor_features;
}

}  // namespace pcdist::upsampler

// `pcdist upsample train|run|eval|bench`: the reference lidar upsampler (LibTorch) trained with one of the
// metrics as its loss (the paper's network, docs/upsampling.md; upsampler/).
//   train --loss METRIC (any of metric_specs()) --config reference|quick|paper|smoke
//         [--data sim|sim:N|kitti:DIR|kitti:DIR+sim[:N]] [--splits FILE] [--train-split NAME] [--val-split NAME]
//         --out MODEL.pt [--resume [--force]] [--epochs E] [--seed S]
//         [--log LOG.jsonl] [--loss-option NAME=VALUE ...] [--learning-rate LR] [--lr-schedule constant|cosine] [--fixed-directions]
//         [--model points|ring|punet|3pu|pugan|fcae]   (ring: --loss huber|METRIC [--loss-option ...] [--patience P] [--factor 2|4|8])
//   run   --model MODEL.pt IN OUT          a whole low-resolution scan in, the 2x scan out
//   export --model MODEL.pt --out OUT.pt    the model without its optimiser state
//   eval  --model MODEL.pt [--data ...] [--splits ...] [--split val|train|all] [--format json|text] [--out FILE]
//   bench --config quick|paper [--model NAME] [--points 2048]   forward time per patch and model size

#include <unistd.h>

#include <cstdio>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <map>
#include <string>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "pcdist/evaluate/splits.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "pcdist/metrics/metric_spec.hpp"
#include "pcdist/lidar/rings.hpp"
#include "pcdist/upsampler/evaluation.hpp"
#include "pcdist/upsampler/inference.hpp"
#include "pcdist/upsampler/open_upsampler.hpp"
#include "pcdist/upsampler/ring_refiner.hpp"
#include "pcdist/upsampler/runtime.hpp"
#include "pcdist/upsampler/training.hpp"
#include "pcdist/provenance.hpp"
#include "point_read_flags.hpp"
#include "usage_error.hpp"

namespace pcdist::cli {
namespace {

struct UpsampleArgs {
  std::string loss = "swd", config = "quick", data = "sim", out, log, model, in, out_file, format = "text", split = "val";
  std::string expect_config, dump_dir;
  std::string splits, train_split = "train", val_split = "validation";  ///< train/eval: the named splits of --data
  bool resume = false, force = false, baseline = false, fixed_directions = false;
  std::vector<std::string> loss_options;
  std::string lr_schedule, base, sensor_features;  ///< train: empty = the configuration's (baselines: duplicate, xyz only)
  std::string network = "points";  ///< train/bench --model: points, ring (the ring refiner), punet, 3pu, pugan, fcae
  int train_threads = 1;
  PointReadFlags read;  ///< run: how IN is read
  int epochs = 0, threads = 0, patches = 0, dump_patch = 0, repeats = 5, patience = 0;
  long native_patches = 0;  ///< run: P > 0 writes the native patch protocol's predictions, one file per patch
  int factor = 2;  ///< train --model ring: the k x task
  double learning_rate = 0;  ///< 0: the configuration's
  std::uint64_t seed = 0;
  long points = 2048;
};

std::vector<std::string> option_names(const metrics::MetricSpec& spec) {
  std::vector<std::string> names;
  for (const auto& option : spec.options) names.push_back(option.name);
  return names;
}

/// --data TEXT with --splits, --train-split and --val-split: parse_data_spec's message begins with the
/// option's name, "data '...': expected ...".
upsampler::DataSpec data_spec(const UpsampleArgs& a) {
  upsampler::DataSpec spec;
  try {
    spec = upsampler::parse_data_spec(a.data);
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("--{}", e.what()));
  }
  const auto& names = evaluate::split_names();
  for (const auto& [flag, name] : {std::pair{"--train-split", a.train_split}, std::pair{"--val-split", a.val_split}})
    if (std::find(names.begin(), names.end(), name) == names.end())
      throw UsageError(fmt::format("{} must be one of {}, got '{}'", flag, fmt::join(names, ", "), name));
  if (a.train_split == a.val_split)
    throw UsageError(fmt::format("--train-split and --val-split must differ, both are '{}'", a.train_split));
  spec.splits = a.splits;
  spec.train_split = a.train_split;
  spec.val_split = a.val_split;
  return spec;
}

/// --splits, --train-split and --val-split on `cmd` (train and eval).
void add_split_flags(CLI::App* cmd, UpsampleArgs& a) {
  cmd->add_option("--splits", a.splits, "Splits file naming the scans of each split (default: data/splits.json of this source tree)");
  cmd->add_option("--train-split", a.train_split, "The split trained on: train, validation or test")->capture_default_str();
  cmd->add_option("--val-split", a.val_split, "The held-out split (validation during training, --split val of eval)")
      ->capture_default_str();
}

/// The flags every `train` shares: --epochs >= 0, --threads >= 0, --learning-rate in (0, 1) when given.
void check_training_flags(const UpsampleArgs& a) {
  if (a.epochs < 0) throw UsageError(fmt::format("--epochs must be >= 0, got {}", a.epochs));
  if (a.train_threads < 0) throw UsageError(fmt::format("--threads must be >= 0, got {}", a.train_threads));
  if (a.learning_rate != 0 && !(a.learning_rate > 0 && a.learning_rate < 1))
    throw UsageError(fmt::format("--learning-rate must be in (0, 1), got {}", a.learning_rate));
}

/// --loss-option NAME=VALUE items over the options of metric `loss`.
std::map<std::string, metrics::OptionValue> parse_loss_options(const std::string& loss, const std::vector<std::string>& items) {
  const auto& spec = metrics::find_metric(loss);
  std::map<std::string, metrics::OptionValue> options;
  for (const auto& item : items) {
    const auto eq = item.find('=');
    const std::string name = item.substr(0, eq);
    const auto* option = eq == std::string::npos ? nullptr : spec.option(name);
    if (option == nullptr)
      throw UsageError(fmt::format("--loss-option '{}': expected NAME=VALUE with NAME an option of {} ({})", item, loss,
                                   fmt::join(option_names(spec), ", ")));
    try {
      options[name] = metrics::parse_option_value(*option, item.substr(eq + 1));
      (void)spec.resolve(options);
    } catch (const std::invalid_argument& e) {
      throw UsageError(fmt::format("--loss-option '{}': {}", item, e.what()));
    }
  }
  return options;
}

/// `train --model ring`: the ring refiner (ring_refiner.hpp), which has its own loss and schedule.
void train_ring(const UpsampleArgs& a, const CLI::App& cmd) {
  for (const char* flag : {"--config", "--lr-schedule", "--base", "--sensor-features", "--fixed-directions", "--resume", "--force"})
    if (cmd.count(flag) > 0)
      throw UsageError(fmt::format("{} does not apply to --model ring (it trains in minutes, so it does not resume)", flag));
  upsampler::RingRefinerOptions o;
  if (cmd.count("--loss") > 0 && a.loss != "huber") {
    const auto names = metrics::metric_names();
    if (std::find(names.begin(), names.end(), a.loss) == names.end())
      throw UsageError(fmt::format("--loss for --model ring must be huber or one of {}, got '{}'", fmt::join(names, ", "), a.loss));
    o.loss = a.loss;
    o.loss_options = parse_loss_options(a.loss, a.loss_options);
  } else if (!a.loss_options.empty()) {
    throw UsageError("--loss-option applies to a set loss (--loss METRIC), not to the ring refiner's huber loss");
  }
  if (a.patience < 0) throw UsageError(fmt::format("--patience must be >= 0, got {}", a.patience));
  o.patience = a.patience;
  if (a.factor != 2 && a.factor != 4 && a.factor != 8) throw UsageError(fmt::format("--factor must be 2, 4 or 8, got {}", a.factor));
  o.factor = a.factor;
  o.data = data_spec(a);
  o.out = a.out;
  o.log = a.log;
  o.seed = a.seed;
  if (a.epochs > 0) o.epochs = a.epochs;
  if (a.learning_rate != 0) o.learning_rate = a.learning_rate;
  o.threads = a.train_threads;
  o.progress = [](const std::string& line) { fmt::print(stderr, "{}\n", line); };
  const auto s = upsampler::train_ring_refiner(o);
  fmt::print("train: ring refiner, loss {}, on {}: {} epochs, {} steps, {} train / {} held-out samples, validation F@0.1 of "
             "the new points {:.4f} at epoch {} (interp {:.4f}), {:.1f} s -> {}\n",
             o.loss, o.data.describe(), s.epochs, s.steps, s.train_samples, s.val_samples, s.val_f, s.best_epoch, s.val_f_interp,
             s.seconds, a.out);
}

/// train_upsampler, its refusal to resume in the flags' words.
upsampler::TrainSummary train_with_flags(const upsampler::TrainOptions& o) {
  try {
    return upsampler::train_upsampler(o);
  } catch (const upsampler::ResumeRefused& e) {
    throw std::runtime_error(fmt::format("{}: cannot resume, the checkpoint differs from this run in {} (use --force to "
                                         "resume anyway)", e.checkpoint, fmt::join(e.differences, "; ")));
  }
}

void train(const UpsampleArgs& a, const CLI::App& cmd) {
  if (a.out.empty()) throw UsageError("--out MODEL.pt is required");
  check_training_flags(a);
  if (a.network == "ring") return train_ring(a, cmd);
  if (cmd.count("--patience") > 0) throw UsageError("--patience applies to --model ring only");
  if (cmd.count("--factor") > 0) throw UsageError("--factor applies to --model ring only (the patch networks learn the 2x task)");
  const auto models = upsampler::model_names();
  if (std::find(models.begin(), models.end(), a.network) == models.end())
    throw UsageError(fmt::format("--model must be ring or one of {}, got '{}'", fmt::join(models, ", "), a.network));
  upsampler::TrainOptions o;
  try {
    o.config = upsampler::config_by_name(a.config);
    o.loss = upsampler::parse_loss(a.loss);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  o.config.model = a.network;
  if (a.network != "points") {  // the comparison networks: their published input unless --base / --sensor-features say otherwise
    o.config.base = "duplicate";
    o.config.sensor_features = false;
  }
  if (a.network == "fcae" && (!a.base.empty() || !a.sensor_features.empty()))
    throw UsageError("--base and --sensor-features do not apply to --model fcae (it reconstructs xyz patches)");
  if (upsampler::is_baseline_model(a.network)) {
    const auto published = upsampler::published_loss(a.network);
    if (cmd.count("--loss") > 0 && a.loss != published)
      throw UsageError(fmt::format("--loss does not apply to --model {}: it trains with its published objective (metric {})",
                                   a.network, published));
    o.loss = published;
  }
  o.loss_options = parse_loss_options(o.loss, a.loss_options);
  if (!a.lr_schedule.empty()) {
    if (a.lr_schedule != "constant" && a.lr_schedule != "cosine")
      throw UsageError(fmt::format("--lr-schedule must be constant or cosine, got '{}'", a.lr_schedule));
    o.config.lr_schedule = a.lr_schedule;
  }
  if (a.learning_rate != 0) o.config.learning_rate = a.learning_rate;
  if (a.fixed_directions) o.config.redraw_directions = false;
  if (!a.base.empty()) {
    if (a.base != "duplicate" && a.base != "interp") throw UsageError(fmt::format("--base must be duplicate or interp, got '{}'", a.base));
    o.config.base = a.base;
  }
  if (!a.sensor_features.empty()) {
    const auto on = metrics::parse_boolean(a.sensor_features);
    if (!on) throw UsageError(fmt::format("--sensor-features must be true or false, got '{}'", a.sensor_features));
    o.config.sensor_features = *on;
  }
  if (a.force && !a.resume) throw UsageError("--force only applies with --resume");
  o.data = data_spec(a);
  o.out = a.out;
  o.log = a.log;
  o.resume = a.resume;
  o.force = a.force;
  o.seed = a.seed;
  o.epochs = a.epochs;
  o.threads = a.train_threads;
  const bool tty = ::isatty(fileno(stderr)) != 0;
  o.progress = [tty](const std::string& line) {
    if (tty) fmt::print(stderr, "\r\033[K{}", line);
    else fmt::print(stderr, "{}\n", line);
  };
  const auto s = train_with_flags(o);
  if (tty) fmt::print(stderr, "\n");
  const std::string losses = std::isnan(s.first_loss) ? fmt::format("nothing left to train, last loss {:.5f}", s.last_loss)
                                                     : fmt::format("loss {:.5f} -> {:.5f}", s.first_loss, s.last_loss);
  fmt::print("train: model {} loss {} config {} data {}: {} epochs, {} steps, {} train / {} val patches, {}, {:.1f} s -> {}\n",
             a.network, o.loss, a.config, o.data.describe(), s.epochs, s.steps, s.train_patches, s.val_patches, losses, s.seconds, a.out);
}

void run_model(const UpsampleArgs& a) {
  if (a.model.empty()) throw UsageError("--model MODEL.pt is required");
  if (a.in.empty() || a.out_file.empty()) throw UsageError("IN and OUT are required");
  if (a.native_patches < 0) throw UsageError(fmt::format("--native-patches must be >= 0, got {}", a.native_patches));
  const lidar::PointFile file = lidar::read_point_file(a.in, read_options(a.read, "upsample run"));
  const auto rings = lidar::assign_rings(file, lidar::RingSource::automatic);
  if (rings.rings < 2)
    throw std::runtime_error(fmt::format("{}: no scan lines found ({} ring from the firing order / ring column); "
                                         "run expects a low-resolution lidar scan",
                                         a.in, rings.rings));
  upsampler::set_threads(a.threads);
  const auto model = upsampler::open_upsampler(a.model);
  if (a.native_patches > 0) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto patches = upsampler::upsample_native_patches(*model, file.points, rings.ring, a.native_patches);
    const std::string stem = std::filesystem::path(a.in).stem().string();
    std::error_code ec;
    std::filesystem::create_directories(a.out_file, ec);
    if (ec) throw std::runtime_error(fmt::format("{}: cannot create: {}", a.out_file, ec.message()));
    for (std::size_t k = 0; k < patches.size(); ++k) {
      lidar::PointFile patch;
      patch.points = patches[k];
      lidar::write_point_file(std::filesystem::path(a.out_file) / fmt::format("{}_{}.ply", stem, k), patch);
    }
    fmt::print("run: {} ({} points, {} rings) -> {}/{}_0..{}.ply ({} native patches of {} input points, {:.2f} s)\n", a.in,
               file.points.rows(), rings.rings, a.out_file, stem, patches.size() - 1, patches.size(), a.native_patches,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return;
  }
  upsampler::UpsampleStats st;
  lidar::PointFile outf;
  outf.points = model->upsample(file.points, rings.ring, &st);
  lidar::write_point_file(a.out_file, outf);
  fmt::print("run: {} ({} points, {} rings) -> {} ({} points, {} patches, {:.2f} s)\n", a.in, st.input_points, rings.rings,
             a.out_file, st.output_points, st.patches, st.seconds);
}

void export_model(const UpsampleArgs& a) {
  if (a.model.empty() || a.out.empty()) throw UsageError("--model MODEL.pt and --out OUT.pt are required");
  upsampler::export_model(a.model, a.out);
  fmt::print("export: {} -> {} (parameters and header, no optimiser state)\n", a.model, a.out);
}

void eval(const UpsampleArgs& a) {
  if (a.format != "json" && a.format != "text") throw UsageError(fmt::format("--format must be json or text, got '{}'", a.format));
  if (!a.baseline && a.model.empty()) throw UsageError("--model MODEL.pt is required (or --baseline)");
  upsampler::EvalOptions o;
  o.model = a.model;
  o.expect_config = a.expect_config;
  o.data = data_spec(a);
  if (a.split != "val" && a.split != "train" && a.split != "all")
    throw UsageError(fmt::format("--split must be val, train or all, got '{}'", a.split));
  o.split = a.split;
  o.patches_per_scan = a.patches;
  o.baseline = a.baseline;
  o.dump_dir = a.dump_dir;
  o.dump_patch = a.dump_patch;
  o.threads = a.threads;
  if (a.baseline) o.baseline_points = upsampler::config_by_name(a.config).patch_points;
  auto j = upsampler::evaluate_model(o);
  std::string text;
  if (a.format == "json") {
    j["provenance"] = provenance();
    text = j.dump(2) + "\n";
  } else {
    const auto& v = j["overall"];
    text = fmt::format("eval: {} (loss {}, config {}) on {} {} ({} patches of {} -> {} points)\n"
                       "  normalised: CD {:.5f}  HD {:.4f}  EMD {:.4f}  SWD {:.4f}\n"
                       "  metres:     CD {:.5f} m^2  HD {:.3f} m  EMD {:.3f} m  SWD {:.3f} m\n"
                       "  scan-line fidelity {:.3f} beam spacings (ground truth {:.3f}; off-line {:.1f} %), coverage {:.1f} %\n",
                       j["model"].get<std::string>(), j["loss"].get<std::string>(), j["config"].get<std::string>(),
                       j["data"].get<std::string>(), j["split"].get<std::string>(), j["patches"].get<int>(),
                       j["points_in"].get<int>(), j["points_out"].get<int>(), v["cd"].get<double>(), v["hd"].get<double>(),
                       v["emd"].get<double>(), v["swd"].get<double>(), v["cd_m2"].get<double>(), v["hd_m"].get<double>(),
                       v["emd_m"].get<double>(), v["swd_m"].get<double>(), v["fidelity"].get<double>(),
                       j["ground_truth_fidelity"].get<double>(), 100 * v["off_line"].get<double>(),
                       100 * v["coverage"].get<double>());
  }
  if (a.out_file.empty()) {
    fmt::print("{}", text);
  } else {
    std::ofstream f(a.out_file);
    f << text;
    if (!f) throw std::runtime_error(fmt::format("{}: cannot write", a.out_file));
  }
}

void bench(const UpsampleArgs& a) {
  if (a.points < 8) throw UsageError(fmt::format("--points must be >= 8, got {}", a.points));
  upsampler::UpsamplerConfig c;
  try {
    c = upsampler::config_by_name(a.config);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const auto models = upsampler::model_names();
  if (std::find(models.begin(), models.end(), a.network) == models.end())
    throw UsageError(fmt::format("--model must be one of {}, got '{}'", fmt::join(models, ", "), a.network));
  c.model = a.network;
  if (c.model != "points") c.base = "duplicate", c.sensor_features = false;
  const auto b = upsampler::benchmark_forward(c, a.points, a.repeats, a.threads);
  if (a.format == "json") {
    fmt::print("{}\n", nlohmann::json{{"config", b.config}, {"model", c.model}, {"points", b.points}, {"forward_seconds", b.seconds},
                                      {"parameters", b.parameters}, {"megabytes", b.megabytes}, {"threads", b.threads},
                                      {"paper_forward_seconds_gpu", 0.2}, {"paper_megabytes", 22},
                                      {"provenance", provenance()}}
                                .dump(2));
  } else {
    fmt::print("bench: config {} model {} ({} parameters, {:.2f} MB): forward {:.3f} s per {}-point patch on {} CPU threads "
               "(paper: 0.2 s on a GPU, 22 MB)\n",
               b.config, c.model, b.parameters, b.megabytes, b.seconds, b.points, b.threads);
  }
}

}  // namespace

void add_upsample_command(CLI::App& app) {
  auto a = std::make_shared<UpsampleArgs>();
  CLI::App* up = app.add_subcommand("upsample", kUpsampleDescription);
  up->require_subcommand(1);

  CLI::App* t = up->add_subcommand("train", "Train the upsampler with one loss (checkpoint + JSON-lines log)");
  t->add_option("--loss", a->loss, fmt::format("Any metric: {} (--model ring: also huber, its default)", fmt::join(metrics::metric_names(), ", ")))
      ->capture_default_str();
  t->add_option("--patience", a->patience, "--model ring: stop after this many epochs without a better validation F@0.1 (0: never)")
      ->capture_default_str();
  t->add_option("--factor", a->factor, "--model ring: the k x task it learns (2, 4, 8: one ring in k kept; the model applies it)")
      ->capture_default_str();
  t->add_option("--config", a->config, "reference, quick, paper or smoke")->capture_default_str();
  t->add_option("--data", a->data, "sim, sim:N, kitti:DIR, kitti:DIR+sim or kitti:DIR+sim:N (the scans of the named "
                 "splits; sim:N: the first N streets of each)")->capture_default_str();
  add_split_flags(t, *a);
  t->add_option("--out", a->out, "Checkpoint MODEL.pt (written atomically after every epoch)");
  t->add_option("--log", a->log, "JSON-lines log (default MODEL.pt.jsonl)");
  t->add_flag("--resume", a->resume, "Continue from --out (refused when its provenance differs)");
  t->add_flag("--force", a->force, "With --resume: continue even when configuration, loss, seed, data, splits or revision differ");
  t->add_option("--epochs", a->epochs, "Override the configuration's epochs");
  t->add_option("--seed", a->seed, "Seed of weights, patches, augmentation, shuffling, projections")->capture_default_str();
  t->add_option("--loss-option", a->loss_options, "NAME=VALUE over the loss's defaults (pcdist metrics lists them), repeatable");
  t->add_option("--learning-rate", a->learning_rate, "Peak (initial) Adam learning rate (default: the configuration's)");
  t->add_option("--lr-schedule", a->lr_schedule, "constant or cosine (default: the configuration's)");
  t->add_option("--base", a->base, "duplicate (the paper's network) or interp (offsets on the interp baseline); default: the configuration's "
                 "(punet, 3pu, pugan: duplicate)");
  t->add_option("--sensor-features", a->sensor_features, "true: each point also sees its direction and log distance to the sensor; "
                 "default: the configuration's (punet, 3pu, pugan: false)");
  t->add_flag("--fixed-directions", a->fixed_directions, "swd/sgw losses: one fixed set of directions instead of new ones every step");
  t->add_option("--threads", a->train_threads, "Threads (0: all cores; the result depends on it)")->capture_default_str();
  t->add_option("--model", a->network, "points (the reference network), ring (the ring refiner: interp + a learned "
                 "per-point correction), the baselines punet, 3pu, pugan (their published objectives), or fcae (the "
                 "PointNet autoencoder, reconstructs 2N-point patches)")->capture_default_str();
  t->callback([a, t] { train(*a, *t); });

  CLI::App* r = up->add_subcommand("run", "Upsample a whole low-resolution scan 2x (a ring refiner: by the factor it was trained for)");
  r->add_option("--model", a->model, "Trained MODEL.pt");
  r->add_option("IN", a->in, "Low-resolution scan");
  r->add_option("OUT", a->out_file, "Output scan (.bin .ply .pcd .xyz)");
  r->add_option("--threads", a->threads, "Threads (0: all cores)")->capture_default_str();
  r->add_option("--native-patches", a->native_patches, "P > 0: the native patch protocol: cut IN into non-overlapping patches of P points "
                 "(`pcdist partition`), run the network on each of their tiles of its own patch size alone, and write OUT/<stem>_<k>.ply "
                 "per patch (OUT: a folder; patch networks only)")->capture_default_str();
  add_point_read_flags(r, a->read);
  r->callback([a] { run_model(*a); });

  CLI::App* x_ = up->add_subcommand("export", "Copy a trained model without its optimiser state (for publishing)");
  x_->add_option("--model", a->model, "Trained MODEL.pt");
  x_->add_option("--out", a->out, "The copy");
  x_->callback([a] { export_model(*a); });

  CLI::App* e = up->add_subcommand("eval", "Score a model on held-out patches: CD HD EMD SWD, fidelity, coverage");
  e->add_option("--model", a->model, "Trained MODEL.pt");
  e->add_flag("--baseline", a->baseline, "Score the input duplicated (no model) instead");
  e->add_option("--config", a->config, "Patch size of --baseline from this configuration")->capture_default_str();
  e->add_option("--expect-config", a->expect_config, "Fail unless the model has this configuration");
  e->add_option("--data", a->data, "sim, sim:N, kitti:DIR or kitti:DIR+sim[:N]")->capture_default_str();
  add_split_flags(e, *a);
  e->add_option("--split", a->split, "val (held-out scans), train or all")->capture_default_str();
  e->add_option("--patches", a->patches, "Patches per scan (0: the model's configuration)")->capture_default_str();
  e->add_option("--format", a->format, "text or json")->capture_default_str();
  e->add_option("--out", a->out_file, "Write the report here instead of stdout");
  e->add_option("--dump", a->dump_dir, "Write input/output/target .xyz (metres) of one patch here");
  e->add_option("--dump-patch", a->dump_patch, "Which patch --dump writes")->capture_default_str();
  e->add_option("--threads", a->threads, "Threads (0: all cores)")->capture_default_str();
  e->callback([a] { eval(*a); });

  CLI::App* b = up->add_subcommand("bench", "Forward time per patch and model size of a configuration");
  b->add_option("--config", a->config, "quick, paper or smoke")->capture_default_str();
  b->add_option("--model", a->network, "points, punet, 3pu, pugan or fcae (its input is 2 n points of --config)")->capture_default_str();
  b->add_option("--points", a->points, "Input points per patch")->capture_default_str();
  b->add_option("--repeats", a->repeats, "Timed forward passes (median)")->capture_default_str();
  b->add_option("--format", a->format, "text or json")->capture_default_str();
  b->add_option("--threads", a->threads, "Threads (0: all cores)")->capture_default_str();
  b->callback([a] { bench(*a); });
}

}  // namespace pcdist::cli

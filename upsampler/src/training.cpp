#include "pcdist/upsampler/training.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <numbers>
#include <numeric>
#include <random>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "pcdist/provenance.hpp"
#include "pcdist/evaluate/precision_recall.hpp"
#include "pcdist/metrics_json/spec_json.hpp"
#include "pcdist/upsampler/checkpoint.hpp"
#include "pcdist/upsampler/input_normalizer.hpp"
#include "pcdist/upsampler/evaluation.hpp"
#include "pcdist/upsampler/losses.hpp"
#include "pcdist/upsampler/network.hpp"
#include "pcdist/upsampler/objective.hpp"
#include "pcdist/upsampler/runtime.hpp"

namespace pcdist::upsampler {

ResumeRefused::ResumeRefused(std::string path, std::vector<std::string> found)
    : std::runtime_error(fmt::format("{}: cannot resume, the checkpoint differs from this run in {} (TrainOptions::force "
                                     "resumes anyway)", path, fmt::join(found, "; "))),
      checkpoint(std::move(path)),
      differences(std::move(found)) {}

namespace {

torch::Tensor stack_targets(const std::vector<PatchPair>& pairs, const std::vector<std::size_t>& idx) {
  const auto& first = pairs[idx[0]].target;
  auto t = torch::empty({static_cast<std::int64_t>(idx.size()), first.rows(), 3}, torch::kFloat);
  for (std::size_t b = 0; b < idx.size(); ++b) {
    const Cloud& c = pairs[idx[b]].target;
    std::copy(c.data(), c.data() + c.size(), t[static_cast<std::int64_t>(b)].data_ptr<float>());
  }
  return t;
}

std::uint64_t mix(std::uint64_t a, std::uint64_t b) {
  std::uint64_t z = a * 0x9e3779b97f4a7c15ULL + b + 0x632be59bd9b4e019ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// Validation: the mean training loss (`loss`, fixed directions) and the normalised scores of score_patch
/// (no beams) of `net` on the held-out `pairs`; leaves `net` in training mode.
nlohmann::json validate_pairs(PatchModel& net, const std::vector<PatchPair>& pairs, const LossOptions& loss) {
  torch::NoGradGuard no_grad;
  net.eval();
  double cd = 0, hd = 0, emd = 0, swd = 0, f = 0, dropped = 0, kept = 0, uniform = 0, uniform_target = 0, loss_sum = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto pred = net.forward(network_input(net.config, pairs, {i}));
    const Cloud p = to_cloud(pred, 0);
    const auto s = score_patch(p, pairs[i].target, pairs[i].centre, pairs[i].scale, nullptr);
    cd += s.cd, hd += s.hd, emd += s.emd, swd += s.swd;
    f += s.f_01, dropped += s.dropped_recall_01, kept += s.kept_recall_01;
    uniform += s.uniform, uniform_target += s.uniform_target;
    loss_sum += metric_loss(p, pairs[i].target, loss);
  }
  net.train();
  const double n = static_cast<double>(pairs.size());
  return {{"loss", loss_sum / n}, {"cd", cd / n}, {"hd", hd / n}, {"emd", emd / n}, {"swd", swd / n},
          {"f_0.1", f / n}, {"dropped_recall_0.1", dropped / n}, {"kept_recall_0.1", kept / n},
          {"uniform", uniform / n}, {"uniform_target", uniform_target / n}};
}

/// The "seconds" of the last epoch line of a training log (the training time so far), 0 if there is none.
double logged_seconds(const std::string& log_path) {
  std::ifstream in(log_path);
  std::string line;
  double seconds = 0.0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (j.is_object() && j.contains("epoch") && j.contains("seconds") && j["seconds"].is_number()) seconds = j["seconds"].get<double>();
  }
  return seconds;
}

/// The training pairs of one epoch: the fixed set, or (redraw_patches) a fresh draw; augmented per pair.
std::vector<PatchPair> epoch_pairs(const UpsamplerConfig& config, const ScanSplit& split, std::uint64_t seed, int epoch,
                                   const std::vector<PatchPair>& fixed) {
  std::vector<PatchPair> pairs =
      config.redraw_patches ? make_pairs(split.train, config.patch_points, config.patches_per_scan,
                                         mix(seed, 1u << 24 | static_cast<std::uint64_t>(epoch)))
                            : fixed;
  if (config.augment) {
    std::mt19937_64 rng(mix(seed, 2u << 24 | static_cast<std::uint64_t>(epoch)));
    std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi);
    for (auto& p : pairs) {
      const double a = angle(rng);
      augment_pair(p, a, (rng() & 1u) != 0);
    }
  }
  return pairs;
}

/// A run's losses: the training loss (its "seed" redrawn per step for the metrics that have one) and the
/// validation's, which keeps one fixed set of directions.
struct RunLosses {
  LossOptions train, val;
  bool seeded = false;                   ///< the metric has a "seed" option (swd, sgw)
  std::uint64_t fixed_direction_seed = 0;
};

/// Everything a run trains with, made before its first step.
struct TrainingRun {
  UpsamplerConfig config;
  RunLosses loss;
  ScanSplit split;
  std::vector<PatchPair> fixed_train, val;  ///< the training pairs (unless redrawn per epoch) and the held-out ones
  std::int64_t total_steps = 0;             ///< of all epochs: the learning-rate schedule's length
  PatchModelPtr net;
  std::unique_ptr<torch::optim::Adam> adam;
  std::unique_ptr<torch::optim::Adam> critic_adam;  ///< a GAN's discriminator: its own optimiser
  CheckpointMeta meta;                               ///< provenance, and the progress so far
  std::string log_path;
  double earlier_seconds = 0.0;                      ///< training time of the runs this one resumes (from the log)
};

/// The configuration of the run, checked: config with options.epochs, and a baseline's published loss.
UpsamplerConfig run_config(const TrainOptions& o) {
  UpsamplerConfig config = o.config;
  if (o.epochs > 0) config.epochs = o.epochs;
  if (config.batch < 1 || config.epochs < 1 || config.patches_per_scan < 1 || config.val_patches_per_scan < 1)
    throw std::invalid_argument("train: batch, epochs and patches per scan must be >= 1");
  if (is_baseline_model(config.model) && o.loss != published_loss(config.model))
    throw std::invalid_argument(fmt::format("train: model {} trains with its published objective, whose metric is {}, not {}",
                                            config.model, published_loss(config.model), o.loss));
  return config;
}

/// training_loss with options.loss_options over it (a "seed" there ignored); @throws for a bad option.
RunLosses run_losses(const TrainOptions& o, const UpsamplerConfig& config) {
  RunLosses l;
  l.train = training_loss(o.loss, config);
  for (const auto& [k, v] : o.loss_options)
    if (k != "seed") l.train.options[k] = v;
  (void)metrics::find_metric(o.loss).resolve(l.train.options);  // bad loss option: fail before any work
  l.seeded = metrics::find_metric(o.loss).option("seed") != nullptr;
  l.fixed_direction_seed = mix(o.seed, 1u << 20);
  l.val = l.train;
  if (l.seeded) l.val.options["seed"] = static_cast<std::int64_t>(l.fixed_direction_seed);
  return l;
}

/// Set-up: configuration, losses, data, pairs, the seeded fresh network and its optimisers, provenance.
TrainingRun set_up(const TrainOptions& o) {
  TrainingRun run;
  run.config = run_config(o);
  const UpsamplerConfig& config = run.config;
  run.loss = run_losses(o, config);
  run.split = load_scans(o.data);
  run.fixed_train = make_pairs(run.split.train, config.patch_points, config.patches_per_scan, mix(o.seed, 1));
  run.val = make_pairs(run.split.val, config.patch_points, config.val_patches_per_scan, mix(o.seed, 2));
  const auto steps_per_epoch = static_cast<std::int64_t>((run.fixed_train.size() + static_cast<std::size_t>(config.batch) - 1) /
                                                         static_cast<std::size_t>(config.batch));
  run.total_steps = steps_per_epoch * config.epochs;

  torch::manual_seed(o.seed);
  run.net = make_model(config);
  run.adam = std::make_unique<torch::optim::Adam>(run.net->generator_parameters(), torch::optim::AdamOptions(config.learning_rate));
  if (run.net->discriminator())
    run.critic_adam = std::make_unique<torch::optim::Adam>(run.net->discriminator()->parameters(),
                                                           torch::optim::AdamOptions(config.learning_rate));
  run.meta = CheckpointMeta{config, o.loss, 0, 0, o.seed, o.data.describe(), o.loss_options, code_revision(), 0.0,
                            run.split.splits_hash, o.data.train_split, o.data.val_split};
  run.meta.loss_options.erase("seed");
  run.log_path = o.log.empty() ? o.out + ".jsonl" : o.log;
  return run;
}

/// The log's first line of this run: {"event": "start", provenance, ...}.
nlohmann::json start_line(const TrainOptions& o, const TrainingRun& run) {
  nlohmann::json start{{"event", "start"},         {"revision", run.meta.revision}, {"config", to_json(run.config)},
                       {"loss", o.loss},           {"seed", o.seed},                {"data", run.meta.data},
                       {"splits", {{"file_hash", run.meta.splits_hash}, {"train", run.meta.train_split},
                                   {"validation", run.meta.val_split}}},
                       {"train_scans", run.split.train.size()}, {"val_scans", run.split.val.size()},
                       {"train_patches_per_epoch", run.fixed_train.size()}, {"val_patches", run.val.size()},
                       {"threads", at::get_num_threads()}};
  start["provenance"] = provenance(o.seed);
  start["loss_options"] = nlohmann::json::object();
  for (const auto& [k, v] : run.loss.train.options) start["loss_options"][k] = metrics::to_json(v);
  return start;
}

/// With options.resume and an existing checkpoint: its provenance checked against the run's (ResumeRefused
/// unless force), its parameters, optimiser states and progress loaded, `start` made a "resume" line.
/// Otherwise the log is truncated (a fresh run starts a fresh log).
void resume_or_start(const TrainOptions& o, TrainingRun& run, nlohmann::json& start) {
  if (!(o.resume && std::filesystem::exists(o.out))) {
    std::ofstream(run.log_path, std::ios::trunc);
    return;
  }
  auto file = open_checkpoint(o.out);
  const auto differences = provenance_differences(checkpoint_meta(file), run.meta);
  if (!differences.empty() && !o.force) throw ResumeRefused(o.out, differences);
  const auto loaded = load_checkpoint(file, *run.net, run.adam.get(), run.critic_adam.get());
  run.meta.epoch = loaded.epoch;
  run.meta.step = loaded.step;
  run.meta.last_loss = loaded.last_loss;
  run.earlier_seconds = logged_seconds(run.log_path);
  start["event"] = "resume";
  start["from_epoch"] = run.meta.epoch;
  start["forced"] = differences;
}

/// What one epoch's steps leave for its log line.
struct EpochResult {
  double mean_loss = 0.0;     ///< mean training objective over its batches
  double lr = 0.0;            ///< at its last step
  int batches = 0;
  double critic_sum = 0.0;    ///< a GAN's discriminator objective, summed over the batches
  std::map<std::string, double> term_sums;
};

/// One epoch (0-based `epoch`): its pairs in a seeded order, one optimiser step per batch (for a GAN the
/// discriminator's step first); advances run.meta.step. @throws std::runtime_error on a non-finite loss.
EpochResult train_epoch(const TrainOptions& o, TrainingRun& run, int epoch) {
  const UpsamplerConfig& config = run.config;
  const auto train = epoch_pairs(config, run.split, o.seed, epoch, run.fixed_train);
  std::vector<std::size_t> order(train.size());
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(mix(o.seed, 1000 + static_cast<std::uint64_t>(epoch)));
  std::shuffle(order.begin(), order.end(), rng);
  EpochResult r;
  r.lr = config.learning_rate;
  double loss_sum = 0;
  LossOptions& loss = run.loss.train;
  for (std::size_t s = 0; s < order.size(); s += static_cast<std::size_t>(config.batch)) {
    std::vector<std::size_t> idx(order.begin() + static_cast<std::ptrdiff_t>(s),
                                 order.begin() + static_cast<std::ptrdiff_t>(std::min(order.size(), s + static_cast<std::size_t>(config.batch))));
    const auto input = network_input(config, train, idx), target = stack_targets(train, idx);
    if (run.loss.seeded)
      loss.options["seed"] = static_cast<std::int64_t>(
          config.redraw_directions ? mix(o.seed, 1u << 20 | static_cast<std::uint64_t>(run.meta.step + 1)) : run.loss.fixed_direction_seed);
    r.lr = learning_rate_at(config, run.meta.step, run.total_steps);
    for (auto& group : run.adam->param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(r.lr);
    const auto prediction = run.net->forward(input);
    if (run.critic_adam) {  // the discriminator's step on this batch, then the generator's against it
      for (auto& group : run.critic_adam->param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(0.1 * r.lr);
      run.critic_adam->zero_grad();
      const auto critic_value = discriminator_objective(*run.net, prediction, target);
      critic_value.backward();
      run.critic_adam->step();
      r.critic_sum += critic_value.item<double>();
      if (!std::isfinite(r.critic_sum))
        throw std::runtime_error(fmt::format("train: the discriminator's loss is {} at step {} (epoch {})", r.critic_sum,
                                             run.meta.step, epoch + 1));
    }
    run.adam->zero_grad();
    const auto objective = generator_objective(*run.net, prediction, target, loss);
    const auto& value = objective.total;
    value.backward();
    run.adam->step();
    for (const auto& [name, v] : objective.terms) r.term_sums[name] += v;
    const double v = value.item<double>();
    if (!std::isfinite(v))
      throw std::runtime_error(fmt::format("train: loss {} is {} at step {} (epoch {})", o.loss, v, run.meta.step, epoch + 1));
    loss_sum += v;
    ++r.batches;
    ++run.meta.step;
  }
  r.mean_loss = loss_sum / std::max(1, r.batches);
  return r;
}

/// After an epoch: the validation when due (every val_every epochs and the last), the checkpoint, the log
/// line and the progress line. @return the validation's scores (null when none was due).
nlohmann::json finish_epoch(const TrainOptions& o, TrainingRun& run, const EpochResult& r, double epoch_seconds,
                            double seconds, std::ofstream& log) {
  const UpsamplerConfig& config = run.config;
  const CheckpointMeta& meta = run.meta;
  nlohmann::json line{{"epoch", meta.epoch}, {"step", meta.step}, {"loss", r.mean_loss}, {"lr", r.lr},
                      {"loss_kind", o.loss}, {"seconds", seconds},
                      {"steps_per_second", r.batches / std::max(1e-9, epoch_seconds)}};
  if (r.term_sums.size() > 1)
    for (const auto& [name, v] : r.term_sums) line["terms"][name] = v / std::max(1, r.batches);
  if (run.critic_adam) line["discriminator_loss"] = r.critic_sum / std::max(1, r.batches);
  const bool validate = meta.epoch % std::max(1, config.val_every) == 0 || meta.epoch == config.epochs;
  if (validate) line["val"] = validate_pairs(*run.net, run.val, run.loss.val);
  save_checkpoint(o.out, *run.net, run.adam.get(), meta, run.critic_adam.get());
  log << line.dump() << '\n' << std::flush;
  if (o.progress)
    o.progress(validate ? fmt::format("epoch {}/{} step {} loss {:.5f} | val loss {:.5f} F@0.1 {:.3f} dropped R@0.1 {:.3f} | {:.0f} s",
                                      meta.epoch, config.epochs, meta.step, r.mean_loss, line["val"]["loss"].get<double>(),
                                      line["val"]["f_0.1"].get<double>(), line["val"]["dropped_recall_0.1"].get<double>(), seconds)
                        : fmt::format("epoch {}/{} step {} loss {:.5f} | {:.0f} s", meta.epoch, config.epochs, meta.step,
                                      r.mean_loss, seconds));
  return validate ? line["val"] : nlohmann::json();
}

}  // namespace

TrainSummary train_upsampler(const TrainOptions& o) {
  if (o.out.empty()) throw std::invalid_argument("train_upsampler: out (MODEL.pt) is required");
  const auto t0 = std::chrono::steady_clock::now();
  set_threads(o.threads);
  at::globalContext().setDeterministicAlgorithms(true, /*warn_only=*/false);
  TrainingRun run = set_up(o);
  const UpsamplerConfig& config = run.config;
  nlohmann::json start = start_line(o, run);
  resume_or_start(o, run, start);
  std::ofstream log(run.log_path, std::ios::app);
  if (!log) throw std::runtime_error(fmt::format("{}: cannot write log", run.log_path));
  if (run.meta.epoch < config.epochs) log << start.dump() << '\n' << std::flush;
  if (start["event"] == "start") {  // the untrained network (for base interp: the interp baseline itself)
    log << nlohmann::json{{"epoch", 0}, {"step", 0}, {"seconds", 0.0}, {"val", validate_pairs(*run.net, run.val, run.loss.val)}}.dump()
        << '\n' << std::flush;
  }

  TrainSummary summary;
  summary.train_patches = static_cast<int>(run.fixed_train.size());
  summary.val_patches = static_cast<int>(run.val.size());
  summary.first_loss = std::numeric_limits<double>::quiet_NaN();
  run.net->train();
  bool first = true;
  for (int epoch = run.meta.epoch; epoch < config.epochs; ++epoch) {
    const auto epoch_start = std::chrono::steady_clock::now();
    const EpochResult r = train_epoch(o, run, epoch);
    run.meta.epoch = epoch + 1;
    if (first) summary.first_loss = r.mean_loss, first = false;
    run.meta.last_loss = r.mean_loss;
    const double epoch_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - epoch_start).count();
    const double seconds = run.earlier_seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    auto validation = finish_epoch(o, run, r, epoch_seconds, seconds, log);
    if (!validation.is_null()) summary.last_validation = std::move(validation);
  }
  if (run.meta.epoch >= config.epochs && first && !std::filesystem::exists(o.out))
    save_checkpoint(o.out, *run.net, run.adam.get(), run.meta, run.critic_adam.get());
  summary.epochs = run.meta.epoch;
  summary.steps = run.meta.step;
  summary.last_loss = run.meta.last_loss;
  summary.seconds = run.earlier_seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace pcdist::upsampler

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

ResumeRefused::ResumeRefused(std::string checkpoint_path, std::vector<std::string> provenance_differences)
    : std::runtime_error(fmt::format("{}: cannot resume, the checkpoint differs from this run in {} (TrainOptions::force "
                                     "resumes anyway)", checkpoint_path, fmt::join(provenance_differences, "; "))),
      checkpoint(std::move(checkpoint_path)),
      differences(std::move(provenance_differences)) {}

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

}  // namespace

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

namespace {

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

}  // namespace

TrainSummary train_upsampler(const TrainOptions& o) {
  if (o.out.empty()) throw std::invalid_argument("train_upsampler: out (MODEL.pt) is required");
  const auto t0 = std::chrono::steady_clock::now();
  set_threads(o.threads);
  at::globalContext().setDeterministicAlgorithms(true, /*warn_only=*/false);
  UpsamplerConfig config = o.config;
  if (o.epochs > 0) config.epochs = o.epochs;
  if (config.batch < 1 || config.epochs < 1 || config.patches_per_scan < 1 || config.val_patches_per_scan < 1)
    throw std::invalid_argument("train: batch, epochs and patches per scan must be >= 1");
  if (is_baseline_model(config.model) && o.loss != published_loss(config.model))
    throw std::invalid_argument(fmt::format("train: model {} trains with its published objective, whose metric is {}, not {}",
                                            config.model, published_loss(config.model), o.loss));
  LossOptions loss = training_loss(o.loss, config);
  for (const auto& [k, v] : o.loss_options)
    if (k != "seed") loss.options[k] = v;
  (void)metrics::find_metric(o.loss).resolve(loss.options);  // bad --loss-option: fail before any work
  const bool seeded_loss = metrics::find_metric(o.loss).option("seed") != nullptr;
  const std::uint64_t fixed_direction_seed = mix(o.seed, 1u << 20);
  LossOptions val_loss = loss;
  if (seeded_loss) val_loss.options["seed"] = static_cast<std::int64_t>(fixed_direction_seed);

  const ScanSplit split = load_scans(o.data);
  const auto fixed_train = make_pairs(split.train, config.patch_points, config.patches_per_scan, mix(o.seed, 1));
  const auto val = make_pairs(split.val, config.patch_points, config.val_patches_per_scan, mix(o.seed, 2));
  const auto steps_per_epoch = static_cast<std::int64_t>((fixed_train.size() + static_cast<std::size_t>(config.batch) - 1) /
                                                         static_cast<std::size_t>(config.batch));
  const std::int64_t total_steps = steps_per_epoch * config.epochs;

  torch::manual_seed(o.seed);
  const PatchModelPtr net = make_model(config);
  torch::optim::Adam adam(net->generator_parameters(), torch::optim::AdamOptions(config.learning_rate));
  std::unique_ptr<torch::optim::Adam> critic_adam;  // a GAN's discriminator: its own optimiser, a tenth of the learning rate
  if (net->discriminator())
    critic_adam = std::make_unique<torch::optim::Adam>(net->discriminator()->parameters(), torch::optim::AdamOptions(config.learning_rate));
  CheckpointMeta meta{config, o.loss, 0, 0, o.seed, o.data.describe(), o.loss_options, code_revision(), 0.0};
  meta.loss_options.erase("seed");
  const std::string log_path = o.log.empty() ? o.out + ".jsonl" : o.log;
  double earlier_seconds = 0.0;  // training time of the runs this one resumes (from the log)
  nlohmann::json start{{"event", "start"},         {"revision", meta.revision}, {"config", to_json(config)},
                       {"loss", o.loss},           {"seed", o.seed},            {"data", meta.data},
                       {"train_scans", split.train.size()}, {"val_scans", split.val.size()},
                       {"train_patches_per_epoch", fixed_train.size()}, {"val_patches", val.size()},
                       {"threads", at::get_num_threads()}};
  start["provenance"] = provenance(o.seed);
  start["loss_options"] = nlohmann::json::object();
  for (const auto& [k, v] : loss.options) start["loss_options"][k] = metrics::to_json(v);
  if (o.resume && std::filesystem::exists(o.out)) {
    const auto old = read_checkpoint_meta(o.out);
    const auto differences = provenance_differences(old, meta);
    if (!differences.empty() && !o.force)
      throw ResumeRefused(o.out, differences);
    const auto loaded = load_checkpoint(o.out, *net, &adam, critic_adam.get());
    meta.epoch = loaded.epoch;
    meta.step = loaded.step;
    meta.last_loss = loaded.last_loss;
    earlier_seconds = logged_seconds(log_path);
    start["event"] = "resume";
    start["from_epoch"] = meta.epoch;
    start["forced"] = differences;
  } else {
    std::ofstream(log_path, std::ios::trunc);  // a fresh run starts a fresh log
  }
  std::ofstream log(log_path, std::ios::app);
  if (!log) throw std::runtime_error(fmt::format("{}: cannot write log", log_path));
  if (meta.epoch < config.epochs) log << start.dump() << '\n' << std::flush;
  if (start["event"] == "start") {  // the untrained network (for base interp: the interp baseline itself)
    log << nlohmann::json{{"epoch", 0}, {"step", 0}, {"seconds", 0.0}, {"val", validate_pairs(*net, val, val_loss)}}.dump() << '\n'
        << std::flush;
  }

  TrainSummary summary;
  summary.train_patches = static_cast<int>(fixed_train.size());
  summary.val_patches = static_cast<int>(val.size());
  summary.first_loss = std::numeric_limits<double>::quiet_NaN();
  net->train();
  bool first = true;
  for (int epoch = meta.epoch; epoch < config.epochs; ++epoch) {
    const auto epoch_start = std::chrono::steady_clock::now();
    const auto train = epoch_pairs(config, split, o.seed, epoch, fixed_train);
    std::vector<std::size_t> order(train.size());
    std::iota(order.begin(), order.end(), 0);
    std::mt19937_64 rng(mix(o.seed, 1000 + static_cast<std::uint64_t>(epoch)));
    std::shuffle(order.begin(), order.end(), rng);
    double loss_sum = 0, critic_sum = 0, lr = config.learning_rate;
    std::map<std::string, double> term_sums;
    int batches = 0;
    for (std::size_t s = 0; s < order.size(); s += static_cast<std::size_t>(config.batch)) {
      std::vector<std::size_t> idx(order.begin() + static_cast<std::ptrdiff_t>(s),
                                   order.begin() + static_cast<std::ptrdiff_t>(std::min(order.size(), s + static_cast<std::size_t>(config.batch))));
      const auto input = network_input(config, train, idx), target = stack_targets(train, idx);
      if (seeded_loss)
        loss.options["seed"] = static_cast<std::int64_t>(
            config.redraw_directions ? mix(o.seed, 1u << 20 | static_cast<std::uint64_t>(meta.step + 1)) : fixed_direction_seed);
      lr = learning_rate_at(config, meta.step, total_steps);
      for (auto& group : adam.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
      const auto prediction = net->forward(input);
      if (critic_adam) {  // the discriminator's step on this batch, then the generator's against it
        for (auto& group : critic_adam->param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(0.1 * lr);
        critic_adam->zero_grad();
        const auto critic_value = discriminator_objective(*net, prediction, target);
        critic_value.backward();
        critic_adam->step();
        critic_sum += critic_value.item<double>();
        if (!std::isfinite(critic_sum))
          throw std::runtime_error(fmt::format("train: the discriminator's loss is {} at step {} (epoch {})", critic_sum, meta.step, epoch + 1));
      }
      adam.zero_grad();
      const auto objective = generator_objective(*net, prediction, target, loss);
      const auto& value = objective.total;
      value.backward();
      adam.step();
      for (const auto& [name, v] : objective.terms) term_sums[name] += v;
      const double v = value.item<double>();
      if (!std::isfinite(v))
        throw std::runtime_error(fmt::format("train: loss {} is {} at step {} (epoch {})", o.loss, v, meta.step, epoch + 1));
      loss_sum += v;
      ++batches;
      ++meta.step;
    }
    meta.epoch = epoch + 1;
    const double mean_loss = loss_sum / std::max(1, batches);
    if (first) summary.first_loss = mean_loss, first = false;
    meta.last_loss = mean_loss;
    const double epoch_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - epoch_start).count();
    const double seconds = earlier_seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    nlohmann::json line{{"epoch", meta.epoch}, {"step", meta.step}, {"loss", mean_loss}, {"lr", lr},
                        {"loss_kind", o.loss}, {"seconds", seconds},
                        {"steps_per_second", batches / std::max(1e-9, epoch_seconds)}};
    if (term_sums.size() > 1)
      for (const auto& [name, v] : term_sums) line["terms"][name] = v / std::max(1, batches);
    if (critic_adam) line["discriminator_loss"] = critic_sum / std::max(1, batches);
    const bool validate = meta.epoch % std::max(1, config.val_every) == 0 || meta.epoch == config.epochs;
    if (validate) {
      line["val"] = validate_pairs(*net, val, val_loss);
      summary.last_validation = line["val"];
    }
    save_checkpoint(o.out, *net, &adam, meta, critic_adam.get());
    log << line.dump() << '\n' << std::flush;
    if (o.progress)
      o.progress(validate ? fmt::format("epoch {}/{} step {} loss {:.5f} | val loss {:.5f} F@0.1 {:.3f} dropped R@0.1 {:.3f} | {:.0f} s",
                                        meta.epoch, config.epochs, meta.step, mean_loss, line["val"]["loss"].get<double>(),
                                        line["val"]["f_0.1"].get<double>(), line["val"]["dropped_recall_0.1"].get<double>(), seconds)
                          : fmt::format("epoch {}/{} step {} loss {:.5f} | {:.0f} s", meta.epoch, config.epochs, meta.step,
                                        mean_loss, seconds));
  }
  if (meta.epoch >= config.epochs && first && !std::filesystem::exists(o.out)) save_checkpoint(o.out, *net, &adam, meta, critic_adam.get());
  summary.epochs = meta.epoch;
  summary.steps = meta.step;
  summary.last_loss = meta.last_loss;
  summary.seconds = earlier_seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace pcdist::upsampler

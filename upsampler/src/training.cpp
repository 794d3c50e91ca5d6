#include "pcdist/upsampler/training.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>
#include <omp.h>

#include "pcdist/upsampler/checkpoint.hpp"
#include "pcdist/upsampler/evaluation.hpp"
#include "pcdist/upsampler/losses.hpp"
#include "pcdist/upsampler/network.hpp"

namespace pcdist::upsampler {

void set_threads(int threads) {
  const int n = threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  at::set_num_threads(n);
  omp_set_num_threads(n);
}

namespace {

torch::Tensor stack(const std::vector<PatchPair>& pairs, const std::vector<std::size_t>& idx, bool target) {
  const auto& first = target ? pairs[idx[0]].target : pairs[idx[0]].input;
  auto t = torch::empty({static_cast<std::int64_t>(idx.size()), first.rows(), 3}, torch::kFloat);
  for (std::size_t b = 0; b < idx.size(); ++b) {
    const Cloud& c = target ? pairs[idx[b]].target : pairs[idx[b]].input;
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

nlohmann::json validate_pairs(UpsamplerNet& net, const std::vector<PatchPair>& pairs) {
  torch::NoGradGuard no_grad;
  net->eval();
  double cd = 0, hd = 0, emd = 0, swd = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto pred = net->forward(stack(pairs, {i}, false));
    const auto s = score_patch(to_cloud(pred, 0), pairs[i].target, pairs[i].centre, pairs[i].scale, nullptr);
    cd += s.cd, hd += s.hd, emd += s.emd, swd += s.swd;
  }
  net->train();
  const double n = static_cast<double>(pairs.size());
  return {{"cd", cd / n}, {"hd", hd / n}, {"emd", emd / n}, {"swd", swd / n}};
}

namespace {

/// The "seconds" of the last line of a training log (the training time so far), 0 if there is none.
double logged_seconds(const std::string& log_path) {
  std::ifstream in(log_path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  if (last.empty()) return 0.0;
  const auto j = nlohmann::json::parse(last, nullptr, /*allow_exceptions=*/false);
  return j.is_object() && j.contains("seconds") && j["seconds"].is_number() ? j["seconds"].get<double>() : 0.0;
}

}  // namespace

TrainSummary train_upsampler(const TrainOptions& o) {
  if (o.out.empty()) throw std::invalid_argument("train: --out MODEL.pt is required");
  const auto t0 = std::chrono::steady_clock::now();
  set_threads(o.threads);
  UpsamplerConfig config = o.config;
  if (o.epochs > 0) config.epochs = o.epochs;
  if (config.batch < 1 || config.epochs < 1 || config.patches_per_scan < 1 || config.val_patches_per_scan < 1)
    throw std::invalid_argument("train: batch, epochs and patches per scan must be >= 1");

  const ScanSplit split = load_scans(o.data);
  const auto train = make_pairs(split.train, config.patch_points, config.patches_per_scan, mix(o.seed, 1));
  const auto val = make_pairs(split.val, config.patch_points, config.val_patches_per_scan, mix(o.seed, 2));

  torch::manual_seed(o.seed);
  UpsamplerNet net(config);
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(config.learning_rate));
  CheckpointMeta meta{config, o.loss, 0, 0, o.seed, o.data.describe()};
  const std::string log_path = o.log.empty() ? o.out + ".jsonl" : o.log;
  double earlier_seconds = 0.0;  // training time of the runs this one resumes (from the log)
  if (o.resume && std::filesystem::exists(o.out)) {
    const auto old = read_checkpoint_meta(o.out);
    if (old.loss != o.loss || old.seed != o.seed || old.config.name != config.name || old.data != o.data.describe())
      throw std::runtime_error(fmt::format("{}: trained with --loss {} --config {} --seed {}, cannot resume with --loss {} "
                                           "--config {} --seed {} (data {} vs {})",
                                           o.out, old.loss, old.config.name, old.seed, o.loss,
                                           config.name, o.seed, old.data, o.data.describe()));
    const auto loaded = load_checkpoint(o.out, net, &adam);
    meta.epoch = loaded.epoch;
    meta.step = loaded.step;
    earlier_seconds = logged_seconds(log_path);
  } else {
    std::ofstream(log_path, std::ios::trunc);  // a fresh run starts a fresh log
  }
  std::ofstream log(log_path, std::ios::app);
  if (!log) throw std::runtime_error(fmt::format("{}: cannot write log", log_path));

  TrainSummary summary;
  summary.train_patches = static_cast<int>(train.size());
  summary.val_patches = static_cast<int>(val.size());
  net->train();
  bool first = true;
  for (int epoch = meta.epoch; epoch < config.epochs; ++epoch) {
    std::vector<std::size_t> order(train.size());
    std::iota(order.begin(), order.end(), 0);
    std::mt19937_64 rng(mix(o.seed, 1000 + static_cast<std::uint64_t>(epoch)));
    std::shuffle(order.begin(), order.end(), rng);
    double loss_sum = 0;
    int batches = 0;
    for (std::size_t s = 0; s < order.size(); s += static_cast<std::size_t>(config.batch)) {
      std::vector<std::size_t> idx(order.begin() + static_cast<std::ptrdiff_t>(s),
                                   order.begin() + static_cast<std::ptrdiff_t>(std::min(order.size(), s + static_cast<std::size_t>(config.batch))));
      const auto input = stack(train, idx, false), target = stack(train, idx, true);
      LossOptions lo = training_loss(o.loss, config);
      if (metrics::find_metric(o.loss).option("seed"))  // new directions every step
        lo.options["seed"] = static_cast<std::int64_t>(mix(o.seed, 1u << 20 | static_cast<std::uint64_t>(meta.step)));
      adam.zero_grad();
      const auto loss = point_cloud_loss(net->forward(input), target, lo);
      loss.backward();
      adam.step();
      loss_sum += loss.item<double>();
      ++batches;
      ++meta.step;
    }
    meta.epoch = epoch + 1;
    const double mean_loss = loss_sum / std::max(1, batches);
    if (first) summary.first_loss = mean_loss, first = false;
    summary.last_loss = mean_loss;
    const double seconds = earlier_seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    nlohmann::json line{{"epoch", meta.epoch}, {"step", meta.step}, {"loss", mean_loss},
                        {"loss_kind", o.loss}, {"seconds", seconds}};
    const bool validate = meta.epoch % std::max(1, config.val_every) == 0 || meta.epoch == config.epochs;
    if (validate) {
      line["val"] = validate_pairs(net, val);
      summary.last_validation = line["val"];
    }
    save_checkpoint(o.out, net, &adam, meta);
    log << line.dump() << '\n' << std::flush;
    if (o.progress)
      o.progress(validate ? fmt::format("epoch {}/{} step {} loss {:.5f} | val cd {:.5f} hd {:.4f} emd {:.4f} swd {:.4f} | {:.0f} s",
                                        meta.epoch, config.epochs, meta.step, mean_loss, line["val"]["cd"].get<double>(),
                                        line["val"]["hd"].get<double>(), line["val"]["emd"].get<double>(),
                                        line["val"]["swd"].get<double>(), seconds)
                          : fmt::format("epoch {}/{} step {} loss {:.5f} | {:.0f} s", meta.epoch, config.epochs, meta.step,
                                        mean_loss, seconds));
  }
  if (meta.epoch >= config.epochs && first) save_checkpoint(o.out, net, &adam, meta);  // nothing left to run
  summary.epochs = meta.epoch;
  summary.steps = meta.step;
  summary.seconds = earlier_seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace pcdist::upsampler

#include "pcdist/upsampler/ring_refiner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <numeric>
#include <random>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "pcdist/lidar/decimation.hpp"
#include "pcdist/metrics/nearest_neighbors.hpp"
#include "pcdist/metrics/validation.hpp"
#include "pcdist/provenance.hpp"
#include "pcdist/upsampler/checkpoint.hpp"
#include "pcdist/upsampler/runtime.hpp"

namespace pcdist::upsampler {
namespace {
constexpr double kMinRange = 0.1;  // metres: the clamp of the features' ranges
constexpr double kWithin = 0.1;    // metres: the held-out score's threshold (the evaluation's 0.1 m)

struct RefinerNetImpl : torch::nn::Module {
  explicit RefinerNetImpl(int hidden)
      : l1(register_module("l1", torch::nn::Linear(kRingRefinerFeatures, hidden))),
        l2(register_module("l2", torch::nn::Linear(hidden, hidden))),
        l3(register_module("l3", torch::nn::Linear(hidden, 3))) {
    torch::NoGradGuard no_grad;
    l3->weight.zero_();
    l3->bias.zero_();
  }
  torch::Tensor forward(const torch::Tensor& x) { return l3(torch::relu(l2(torch::relu(l1(x))))); }
  torch::nn::Linear l1, l2, l3;
};
TORCH_MODULE(RefinerNet);

/// The standardisation of the features (training-set mean and standard deviation).
struct Standardiser {
  std::vector<float> mean, scale;
  [[nodiscard]] torch::Tensor apply(const RefinerFeatures& f) const {
    auto t = torch::from_blob(const_cast<float*>(f.data()), {f.rows(), kRingRefinerFeatures}, torch::kFloat).clone();
    return (t - torch::tensor(mean)) / torch::tensor(scale);
  }
};

struct RefinerMeta {
  int hidden = 64;
  Standardiser standardiser;
  nlohmann::json provenance;  // revision, data, seed, options, epoch, last_loss
};

void save(const std::filesystem::path& path, RefinerNet& net, const RefinerMeta& meta) {
  nlohmann::json j = meta.provenance;
  j["format"] = kRingRefinerFormat;
  j["hidden"] = meta.hidden;
  j["feature_mean"] = meta.standardiser.mean;
  j["feature_scale"] = meta.standardiser.scale;
  torch::serialize::OutputArchive archive, model;
  archive.write("meta", c10::IValue(j.dump()));
  net->save(model);
  archive.write("model", model);
  save_archive_atomically(path, archive);
}

RefinerNet load_refiner(CheckpointFile& file, RefinerMeta& meta) {
  const std::string path = file.path.string();
  if (file.format() != kRingRefinerFormat) throw std::runtime_error(fmt::format("{}: not a pcdist ring-refiner checkpoint", path));
  const auto& j = file.header;
  try {
    meta.hidden = j.at("hidden").get<int>();
    meta.standardiser.mean = j.at("feature_mean").get<std::vector<float>>();
    meta.standardiser.scale = j.at("feature_scale").get<std::vector<float>>();
    if (meta.standardiser.mean.size() != kRingRefinerFeatures || meta.standardiser.scale.size() != kRingRefinerFeatures)
      throw std::invalid_argument("feature statistics of the wrong size");
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: bad ring-refiner header: {}", path, e.what()));
  }
  meta.provenance = j;
  RefinerNet net(meta.hidden);
  try {
    torch::serialize::InputArchive model;
    file.archive.read("model", model);
    net->load(model);
  } catch (const c10::Error& e) {
    throw std::runtime_error(fmt::format("{}: cannot load parameters: {}", path,
                                         std::string(e.what_without_backtrace()).substr(0, 200)));
  }
  net->eval();
  return net;
}

/// new point + local-frame offset -> metres.
Eigen::RowVector3f apply_offset(const Eigen::RowVector3f& p, float radial, float tangential, float vertical) {
  const double r = std::hypot(p(0), p(1));
  const double c = r > 0 ? p(0) / r : 1.0, s = r > 0 ? p(1) / r : 0.0;
  return {static_cast<float>(p(0) + radial * c - tangential * s), static_cast<float>(p(1) + radial * s + tangential * c),
          p(2) + vertical};
}

struct SampleSet {
  RefinerFeatures features;
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> target;
};

SampleSet matched_samples(const std::vector<ScanData>& scans, double max_match_m) {
  std::vector<RefinerSamples> all;
  Eigen::Index n = 0;
  for (const auto& s : scans) {
    all.push_back(refiner_samples(s, max_match_m));
    n += std::count(all.back().matched.begin(), all.back().matched.end(), 1);
  }
  SampleSet out;
  out.features.resize(n, kRingRefinerFeatures);
  out.target.resize(n, 3);
  Eigen::Index k = 0;
  for (const auto& a : all)
    for (Eigen::Index i = 0; i < a.features.rows(); ++i)
      if (a.matched[static_cast<std::size_t>(i)]) {
        out.features.row(k) = a.features.row(i);
        out.target.row(k++) = a.target.row(i);
      }
  return out;
}

torch::Tensor to_tensor(const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& m) {
  return torch::from_blob(const_cast<float*>(m.data()), {m.rows(), 3}, torch::kFloat).clone();
}

/// Held-out loss and the fraction of samples whose corrected point is within kWithin of its target.
std::pair<double, double> validate(RefinerNet& net, const torch::Tensor& x, const torch::Tensor& y, double huber_m) {
  torch::NoGradGuard no_grad;
  net->eval();
  const auto pred = net->forward(x);
  const double loss = torch::nn::functional::smooth_l1_loss(pred, y, torch::nn::functional::SmoothL1LossFuncOptions().beta(huber_m)).item<double>();
  const double within = ((pred - y).norm(2, 1) <= kWithin).to(torch::kDouble).mean().item<double>();
  net->train();
  return {loss, within};
}
}  // namespace

RefinerFeatures refiner_features(const Cloud& low, const lidar::RingUpsampling& up) {
  const Eigen::Index N = low.rows();
  RefinerFeatures f(up.new_points, kRingRefinerFeatures);
  for (Eigen::Index k = 0; k < up.new_points; ++k) {
    const auto n = up.points.row(N + k);
    const auto u = low.row(up.source[static_cast<std::size_t>(N + k)]);
    const double rn = std::max(kMinRange, std::hypot(double(n(0)), double(n(1))));
    const double ru = std::max(kMinRange, std::hypot(double(u(0)), double(u(1))));
    const double rl = 2 * rn - ru;
    const double en = std::atan2(double(n(2)), rn), eu = std::atan2(double(u(2)), ru);
    f.row(k) << static_cast<float>(std::log(rn)), static_cast<float>(std::log(ru)), static_cast<float>((ru - rl) / rn),
        static_cast<float>(10 * en), static_cast<float>(100 * (eu - en)), u(2) - n(2), n(2);
  }
  return f;
}

RefinerSamples refiner_samples(const ScanData& scan, double max_match_m) {
  const auto kept = lidar::decimate_indices(scan.ring, lidar::KeepRings::even);
  const auto n_dropped = static_cast<Eigen::Index>(scan.ring.size() - kept.size());
  if (kept.empty() || n_dropped == 0)
    throw std::invalid_argument(fmt::format("refiner_samples: scan {} needs points on even and odd rings", scan.name));
  Cloud low(static_cast<Eigen::Index>(kept.size()), 3), dropped(n_dropped, 3);
  std::vector<int> low_ring;
  std::vector<char> is_kept(scan.ring.size(), 0);
  for (std::size_t i = 0; i < kept.size(); ++i) {
    low.row(static_cast<Eigen::Index>(i)) = scan.points.row(kept[i]);
    low_ring.push_back(scan.ring[static_cast<std::size_t>(kept[i])]);
    is_kept[static_cast<std::size_t>(kept[i])] = 1;
  }
  for (Eigen::Index i = 0, k = 0; i < scan.points.rows(); ++i)
    if (!is_kept[static_cast<std::size_t>(i)]) dropped.row(k++) = scan.points.row(i);
  const auto up = lidar::upsample_rings(low, low_ring);
  if (up.new_points == 0) throw std::invalid_argument(fmt::format("refiner_samples: interp makes no point on scan {}", scan.name));
  const Cloud made = up.points.bottomRows(up.new_points);
  const auto nn = metrics::nearest_neighbors(made, dropped, metrics::NeighborSearch::kd_tree);
  RefinerSamples s;
  s.features = refiner_features(low, up);
  s.target.resize(up.new_points, 3);
  s.matched.resize(static_cast<std::size_t>(up.new_points));
  for (Eigen::Index k = 0; k < up.new_points; ++k) {
    const Eigen::RowVector3f p = made.row(k), d = dropped.row(nn.index[static_cast<std::size_t>(k)]) - p;
    const double r = std::hypot(p(0), p(1));
    const double c = r > 0 ? p(0) / r : 1.0, sn = r > 0 ? p(1) / r : 0.0;
    s.target.row(k) << static_cast<float>(c * d(0) + sn * d(1)), static_cast<float>(-sn * d(0) + c * d(1)), d(2);
    s.matched[static_cast<std::size_t>(k)] = std::sqrt(nn.squared_distance[static_cast<std::size_t>(k)]) <= max_match_m;
  }
  return s;
}

RingRefinerSummary train_ring_refiner(const RingRefinerOptions& o) {
  if (o.out.empty()) throw std::invalid_argument("train_ring_refiner: out (MODEL.pt) is required");
  if (o.epochs < 1) throw std::invalid_argument(fmt::format("train_ring_refiner: epochs must be >= 1, got {}", o.epochs));
  if (o.batch < 1) throw std::invalid_argument(fmt::format("train_ring_refiner: batch must be >= 1, got {}", o.batch));
  if (o.hidden < 1) throw std::invalid_argument(fmt::format("train_ring_refiner: hidden must be >= 1, got {}", o.hidden));
  if (!(o.learning_rate > 0 && o.learning_rate < 1))
    throw std::invalid_argument(fmt::format("train_ring_refiner: learning rate must be in (0, 1), got {}", o.learning_rate));
  if (!(o.huber_m > 0) || !(o.max_match_m > 0))
    throw std::invalid_argument("train_ring_refiner: huber_m and max_match_m must be > 0");
  const auto t0 = std::chrono::steady_clock::now();
  set_threads(o.threads);
  at::globalContext().setDeterministicAlgorithms(true, /*warn_only=*/false);
  torch::manual_seed(o.seed);
  const auto split = load_scans(o.data);
  const auto train = matched_samples(split.train, o.max_match_m), val = matched_samples(split.val, o.max_match_m);
  if (train.features.rows() < o.batch)
    throw std::invalid_argument(fmt::format("train_ring_refiner: {} training samples, fewer than a batch ({})",
                                            train.features.rows(), o.batch));
  RefinerMeta meta;
  meta.hidden = o.hidden;
  for (int c = 0; c < kRingRefinerFeatures; ++c) {
    const auto col = train.features.col(c).cast<double>();
    const double mean = col.mean(), sd = std::sqrt((col.array() - mean).square().mean());
    meta.standardiser.mean.push_back(static_cast<float>(mean));
    meta.standardiser.scale.push_back(static_cast<float>(sd > 1e-9 ? sd : 1.0));
  }
  const auto x = meta.standardiser.apply(train.features), y = to_tensor(train.target);
  const auto vx = meta.standardiser.apply(val.features), vy = to_tensor(val.target);
  RefinerNet net(o.hidden);
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(o.learning_rate));
  const nlohmann::json options = {{"epochs", o.epochs},   {"batch", o.batch},         {"learning_rate", o.learning_rate},
                                  {"hidden", o.hidden},   {"huber_m", o.huber_m},     {"max_match_m", o.max_match_m},
                                  {"lr_schedule", "cosine"}, {"lr_final_fraction", 0.05}};
  meta.provenance = {{"model", "ring_refiner"}, {"revision", code_revision()}, {"data", o.data.describe()},
                     {"splits", {{"file_hash", split.splits_hash}, {"train", o.data.train_split}, {"validation", o.data.val_split}}},
                     {"seed", o.seed}, {"options", options}, {"threads", o.threads}};
  std::ofstream log(o.log.empty() ? o.out + ".jsonl" : o.log);
  if (!log) throw std::runtime_error(fmt::format("{}: cannot write the log", o.log.empty() ? o.out + ".jsonl" : o.log));
  auto start = meta.provenance;
  start["event"] = "start";
  start["provenance"] = provenance(o.seed);
  start["train_samples"] = train.features.rows();
  start["val_samples"] = val.features.rows();
  start["train_scans"] = split.train.size();
  start["val_scans"] = split.val.size();
  start["feature_mean"] = meta.standardiser.mean;
  start["feature_scale"] = meta.standardiser.scale;
  log << start.dump() << '\n';
  RingRefinerSummary summary;
  summary.train_samples = train.features.rows();
  summary.val_samples = val.features.rows();
  {
    const auto [loss, within] = validate(net, vx, vy, o.huber_m);
    summary.val_within_interp = summary.val_within = within;
    log << nlohmann::json{{"epoch", 0}, {"step", 0}, {"val_loss", loss}, {"val_within_0.1", within}}.dump() << '\n';
  }
  const std::int64_t n = train.features.rows(), per_epoch = n / o.batch, total = per_epoch * o.epochs;
  std::mt19937_64 rng(o.seed);
  std::vector<std::int64_t> order(static_cast<std::size_t>(n));
  std::int64_t step = 0;
  for (int epoch = 1; epoch <= o.epochs; ++epoch) {
    const auto e0 = std::chrono::steady_clock::now();
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    const auto perm = torch::tensor(order, torch::kLong);
    double sum = 0;
    double lr = o.learning_rate;
    for (std::int64_t b = 0; b < per_epoch; ++b, ++step) {
      const double t = static_cast<double>(step) / static_cast<double>(std::max<std::int64_t>(1, total - 1));
      lr = o.learning_rate * (0.05 + 0.95 * 0.5 * (1 + std::cos(std::numbers::pi * t)));
      for (auto& group : adam.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
      const auto idx = perm.narrow(0, b * o.batch, o.batch);
      const auto loss = torch::nn::functional::smooth_l1_loss(net->forward(x.index_select(0, idx)), y.index_select(0, idx),
                                                              torch::nn::functional::SmoothL1LossFuncOptions().beta(o.huber_m));
      adam.zero_grad();
      loss.backward();
      adam.step();
      sum += loss.item<double>();
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - e0).count();
    summary.last_loss = sum / static_cast<double>(per_epoch);
    if (!std::isfinite(summary.last_loss))
      throw std::runtime_error(fmt::format("train_ring_refiner: the loss became {} at epoch {}", summary.last_loss, epoch));
    const auto [vloss, within] = validate(net, vx, vy, o.huber_m);
    summary.val_within = within;
    meta.provenance["epoch"] = epoch;
    meta.provenance["last_loss"] = summary.last_loss;
    save(o.out, net, meta);
    log << nlohmann::json{{"epoch", epoch},
                          {"step", step},
                          {"loss", summary.last_loss},
                          {"lr", lr},
                          {"val_loss", vloss},
                          {"val_within_0.1", within},
                          {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()},
                          {"steps_per_second", static_cast<double>(per_epoch) / seconds}}
               .dump()
        << '\n'
        << std::flush;
    if (o.progress)
      o.progress(fmt::format("epoch {}/{} step {} loss {:.5f} | val loss {:.5f} within 0.1 m {:.3f} (interp {:.3f})", epoch,
                             o.epochs, step, summary.last_loss, vloss, within, summary.val_within_interp));
  }
  summary.epochs = o.epochs;
  summary.steps = step;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

bool is_ring_refiner(const std::string& path) {
  try {
    return open_checkpoint(path).format() == kRingRefinerFormat;
  } catch (const std::exception&) {
    return false;
  }
}

namespace {
/// interp, then the refiner's offsets on the new points (file comment).
class RingRefinerUpsampler final : public ScanUpsampler {
 public:
  explicit RingRefinerUpsampler(CheckpointFile& file) : name_(file.path.string()), net_(load_refiner(file, meta_)) {}

  Cloud upsample(const Cloud& low, const std::vector<int>& ring, UpsampleStats* stats) const override {
    const auto t0 = std::chrono::steady_clock::now();
    metrics::require_valid_cloud(low, "pcdist::upsampler::ScanUpsampler::upsample", "scan");
    const auto up = lidar::upsample_rings(low, ring);
    Cloud out = up.points;
    if (up.new_points > 0) {
      torch::NoGradGuard no_grad;
      const auto offsets = net_->forward(meta_.standardiser.apply(refiner_features(low, up))).contiguous();
      const auto a = offsets.accessor<float, 2>();
      for (Eigen::Index k = 0; k < up.new_points; ++k)
        out.row(low.rows() + k) = apply_offset(up.points.row(low.rows() + k), a[k][0], a[k][1], a[k][2]);
    }
    if (stats) {
      stats->patches = 1;
      stats->input_points = low.rows();
      stats->output_points = out.rows();
      stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    return out;
  }

  [[nodiscard]] UpsamplerInfo info() const override {
    UpsamplerInfo i;
    i.name = name_;
    i.config = "ring_refiner";
    i.epochs = meta_.provenance.value("epoch", 0);
    return i;
  }

 private:
  std::string name_;
  RefinerMeta meta_;
  mutable RefinerNet net_;  // forward is not const
};
}  // namespace

std::unique_ptr<ScanUpsampler> load_ring_refiner(CheckpointFile& file) { return std::make_unique<RingRefinerUpsampler>(file); }

Cloud refine_scan(const std::string& model, const Cloud& low, const std::vector<int>& ring, UpsampleStats* stats, int threads) {
  set_threads(threads);
  auto file = open_checkpoint(model);
  return load_ring_refiner(file)->upsample(low, ring, stats);
}

}  // namespace pcdist::upsampler

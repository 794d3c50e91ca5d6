// Training of the ring refiner (ring_refiner.hpp): Huber supervision to assigned true points, or a set loss
// between the refined new points of a patch and the dropped-ring points of the same patch; both scored on
// validation by one rule (F-score at 0.1 m of the new points against the dropped rings), best epoch kept.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <numeric>
#include <random>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "pcdist/metrics/nearest_neighbors.hpp"
#include "pcdist/metrics_json/spec_json.hpp"
#include "pcdist/provenance.hpp"
#include "pcdist/upsampler/losses.hpp"
#include "pcdist/upsampler/ring_refiner.hpp"
#include "pcdist/upsampler/runtime.hpp"
#include "ring_refiner_net.hpp"

namespace pcdist::upsampler {
namespace {
using refiner::RefinerNet;

constexpr double kRefinerWithin = 0.1;  // metres: the validation threshold (the evaluation's 0.1 m)
constexpr Eigen::Index kRefinerMinPatchPoints = 8;  // a set-loss patch needs this many points on both sides

torch::Tensor refiner_rows_tensor(const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& m) {
  return torch::from_blob(const_cast<float*>(m.data()), {m.rows(), 3}, torch::kFloat).clone();
}

/// One scan's samples with their standardised features (the tensors the steps and the validation use).
struct RefinerScan {
  RefinerSamples samples;
  torch::Tensor x, made;  // M x 7 standardised, M x 3 metres
};

/// The Huber samples: the matched rows of every scan (features standardised, local-frame targets).
std::pair<torch::Tensor, torch::Tensor> refiner_matched_rows(const std::vector<RefinerScan>& scans) {
  std::vector<torch::Tensor> xs, ys;
  for (const auto& s : scans) {
    std::vector<std::int64_t> rows;
    for (std::size_t i = 0; i < s.samples.matched.size(); ++i)
      if (s.samples.matched[i]) rows.push_back(static_cast<std::int64_t>(i));
    const auto idx = torch::tensor(rows, torch::kLong);
    xs.push_back(s.x.index_select(0, idx));
    ys.push_back(refiner_rows_tensor(s.samples.target).index_select(0, idx));
  }
  return {torch::cat(xs), torch::cat(ys)};
}

/// One set-loss patch: its new points (their features and interp positions) and its dropped-ring points.
struct RefinerSetPatch {
  torch::Tensor x, made, truth;  // M x 7, M x 3, K x 3
};

/// The patches of one scan: key (ring / (2 rings_per_patch), azimuth sector) for new and dropped points alike.
std::vector<RefinerSetPatch> refiner_set_patches(const RefinerScan& s, int rings_per_patch, int sectors) {
  const auto key = [&](float x, float y, int ring) {
    const double a = std::atan2(double(y), double(x)) + std::numbers::pi;  // [0, 2 pi]
    const int sector = std::min(sectors - 1, static_cast<int>(a / (2 * std::numbers::pi) * sectors));
    return std::pair{ring / (2 * rings_per_patch), sector};
  };
  std::map<std::pair<int, int>, std::pair<std::vector<std::int64_t>, std::vector<std::int64_t>>> groups;
  const auto& m = s.samples;
  for (Eigen::Index i = 0; i < m.made.rows(); ++i)
    groups[key(m.made(i, 0), m.made(i, 1), m.made_ring[static_cast<std::size_t>(i)])].first.push_back(i);
  for (Eigen::Index i = 0; i < m.dropped.rows(); ++i)
    groups[key(m.dropped(i, 0), m.dropped(i, 1), m.dropped_ring[static_cast<std::size_t>(i)])].second.push_back(i);
  const auto truth = refiner_rows_tensor(m.dropped);
  std::vector<RefinerSetPatch> out;
  for (const auto& [k, g] : groups) {
    if (static_cast<Eigen::Index>(g.first.size()) < kRefinerMinPatchPoints || static_cast<Eigen::Index>(g.second.size()) < kRefinerMinPatchPoints)
      continue;
    const auto made_idx = torch::tensor(g.first, torch::kLong), truth_idx = torch::tensor(g.second, torch::kLong);
    out.push_back({s.x.index_select(0, made_idx), s.made.index_select(0, made_idx), truth.index_select(0, truth_idx)});
  }
  return out;
}

/// A random subset of `k` rows of `t` (all of them when it has k).
torch::Tensor refiner_random_rows(const torch::Tensor& t, std::int64_t k, std::mt19937_64& rng) {
  if (t.size(0) == k) return t;
  std::vector<std::int64_t> idx(static_cast<std::size_t>(t.size(0)));
  std::iota(idx.begin(), idx.end(), 0);
  std::shuffle(idx.begin(), idx.end(), rng);
  idx.resize(static_cast<std::size_t>(k));
  return t.index_select(0, torch::tensor(idx, torch::kLong));
}

struct RefinerValidation {
  double huber_loss = 0, within = 0;  // on the matched samples (the supervised loss and its 0.1 m hit rate)
  double precision = 0, recall = 0, f = 0;  // new points vs dropped rings at 0.1 m (the selection rule)
};

/// Scores the refiner on the validation scans (no gradient).
RefinerValidation validate_refiner(RefinerNet& net, const std::vector<RefinerScan>& scans, const torch::Tensor& vx, const torch::Tensor& vy,
                    double huber_m) {
  torch::NoGradGuard no_grad;
  net->eval();
  RefinerValidation v;
  const auto pred = net->forward(vx);
  v.huber_loss = torch::nn::functional::smooth_l1_loss(pred, vy, torch::nn::functional::SmoothL1LossFuncOptions().beta(huber_m))
                     .item<double>();
  v.within = ((pred - vy).norm(2, 1) <= kRefinerWithin).to(torch::kDouble).mean().item<double>();
  std::int64_t made_hits = 0, made_total = 0, truth_hits = 0, truth_total = 0;
  const double r2 = kRefinerWithin * kRefinerWithin;
  for (const auto& s : scans) {
    const auto placed = refiner::place(s.made, net->forward(s.x)).contiguous();
    const Cloud refined = Eigen::Map<const Cloud>(placed.data_ptr<float>(), placed.size(0), 3);
    const auto to_truth = metrics::nearest_neighbors(refined, s.samples.dropped, metrics::NeighborSearch::kd_tree);
    const auto to_made = metrics::nearest_neighbors(s.samples.dropped, refined, metrics::NeighborSearch::kd_tree);
    made_hits += std::count_if(to_truth.squared_distance.begin(), to_truth.squared_distance.end(), [&](double d) { return d <= r2; });
    truth_hits += std::count_if(to_made.squared_distance.begin(), to_made.squared_distance.end(), [&](double d) { return d <= r2; });
    made_total += refined.rows();
    truth_total += s.samples.dropped.rows();
  }
  v.precision = static_cast<double>(made_hits) / static_cast<double>(std::max<std::int64_t>(1, made_total));
  v.recall = static_cast<double>(truth_hits) / static_cast<double>(std::max<std::int64_t>(1, truth_total));
  v.f = v.precision + v.recall > 0 ? 2 * v.precision * v.recall / (v.precision + v.recall) : 0.0;
  net->train();
  return v;
}

nlohmann::json refiner_validation_json(const RefinerValidation& v) {
  return {{"val_loss", v.huber_loss}, {"val_within_0.1", v.within}, {"val_precision", v.precision},
          {"val_recall", v.recall},   {"val_f", v.f}};
}

void check_refiner_options(const RingRefinerOptions& o) {
  const auto bad = [](const std::string& what) { throw std::invalid_argument("train_ring_refiner: " + what); };
  if (o.out.empty()) bad("out (MODEL.pt) is required");
  if (o.epochs < 1) bad(fmt::format("epochs must be >= 1, got {}", o.epochs));
  if (o.batch < 1) bad(fmt::format("batch must be >= 1, got {}", o.batch));
  if (o.hidden < 1) bad(fmt::format("hidden must be >= 1, got {}", o.hidden));
  if (!(o.learning_rate > 0 && o.learning_rate < 1)) bad(fmt::format("learning rate must be in (0, 1), got {}", o.learning_rate));
  if (!(o.huber_m > 0) || !(o.max_match_m > 0)) bad("huber_m and max_match_m must be > 0");
  if (o.patch_rings < 1) bad(fmt::format("patch_rings must be >= 1, got {}", o.patch_rings));
  if (o.patch_sectors < 1) bad(fmt::format("patch_sectors must be >= 1, got {}", o.patch_sectors));
  if (o.patches_per_step < 1) bad(fmt::format("patches_per_step must be >= 1, got {}", o.patches_per_step));
  if (o.patience < 0) bad(fmt::format("patience must be >= 0, got {}", o.patience));
  if (o.factor != 2 && o.factor != 4 && o.factor != 8) bad(fmt::format("factor must be 2, 4 or 8, got {}", o.factor));
  if (o.loss == "huber") {
    if (!o.loss_options.empty()) bad("loss options apply to a set loss, not to huber");
  } else {
    (void)metrics::find_metric(o.loss).resolve(o.loss_options);  // unknown metric or bad option: its own message
  }
}
}  // namespace

RingRefinerSummary train_ring_refiner(const RingRefinerOptions& o) {
  check_refiner_options(o);
  const bool supervised = o.loss == "huber";
  LossOptions set_loss;
  if (!supervised) {
    set_loss.metric = o.loss;
    set_loss.options = o.loss_options;
    // Sinkhorn trains on OT_eps (the quantity its gradient is of) unless debiased or told otherwise
    if (metrics::find_metric(o.loss).option("regularized") && !set_loss.options.contains("regularized"))
      set_loss.options["regularized"] = true;
  }
  const auto t0 = std::chrono::steady_clock::now();
  set_threads(o.threads);
  at::globalContext().setDeterministicAlgorithms(true, /*warn_only=*/false);
  torch::manual_seed(o.seed);
  const auto split = load_scans(o.data);
  std::vector<RefinerScan> train, val;
  for (const auto& s : split.train) train.push_back({refiner_samples(s, o.max_match_m, o.factor), {}, {}});
  for (const auto& s : split.val) val.push_back({refiner_samples(s, o.max_match_m, o.factor), {}, {}});
  refiner::RefinerMeta meta;
  meta.hidden = o.hidden;
  {
    Eigen::Index rows = 0;
    for (const auto& s : train) rows += s.samples.features.rows();
    RefinerFeatures all(rows, kRingRefinerFeatures);
    Eigen::Index r = 0;
    for (const auto& s : train) {
      all.middleRows(r, s.samples.features.rows()) = s.samples.features;
      r += s.samples.features.rows();
    }
    for (int c = 0; c < kRingRefinerFeatures; ++c) {
      const auto col = all.col(c).cast<double>();
      const double mean = col.mean(), sd = std::sqrt((col.array() - mean).square().mean());
      meta.standardiser.mean.push_back(static_cast<float>(mean));
      meta.standardiser.scale.push_back(static_cast<float>(sd > 1e-9 ? sd : 1.0));
    }
  }
  for (auto* scans : {&train, &val})
    for (auto& s : *scans) {
      s.x = meta.standardiser.apply(s.samples.features);
      s.made = refiner_rows_tensor(s.samples.made);
    }
  const auto [x, y] = refiner_matched_rows(train);
  const auto [vx, vy] = refiner_matched_rows(val);
  std::vector<RefinerSetPatch> patches;
  if (!supervised)
    for (const auto& s : train) {
      auto p = refiner_set_patches(s, o.patch_rings, o.patch_sectors);
      patches.insert(patches.end(), std::make_move_iterator(p.begin()), std::make_move_iterator(p.end()));
    }
  const std::int64_t units = supervised ? x.size(0) : static_cast<std::int64_t>(patches.size());
  const std::int64_t per_step = supervised ? o.batch : o.patches_per_step;
  if (units < per_step)
    throw std::invalid_argument(fmt::format("train_ring_refiner: {} training {}, fewer than a step's {}", units,
                                            supervised ? "samples" : "patches", per_step));
  const bool equal_sizes = !supervised && metrics::find_metric(o.loss).equal_sizes;
  // sliced losses draw new directions every step (as the point networks do) unless a seed is given
  const bool redraw_seed = !supervised && metrics::find_metric(o.loss).option("seed") && !o.loss_options.contains("seed");
  RefinerNet net(o.hidden);
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(o.learning_rate));
  nlohmann::json options = {{"epochs", o.epochs},   {"learning_rate", o.learning_rate}, {"hidden", o.hidden},
                            {"max_match_m", o.max_match_m}, {"lr_schedule", "cosine"}, {"lr_final_fraction", 0.05},
                            {"patience", o.patience}};
  if (supervised) {
    options["batch"] = o.batch;
    options["huber_m"] = o.huber_m;
  } else {
    options["patch_rings"] = o.patch_rings;
    options["patch_sectors"] = o.patch_sectors;
    options["patches_per_step"] = o.patches_per_step;
    if (redraw_seed) options["directions"] = "new every step: seed = run seed x 1000003 + step";
  }
  nlohmann::json loss_options = nlohmann::json::object();
  for (const auto& [k, v] : set_loss.options) loss_options[k] = metrics::to_json(v);
  meta.provenance = {{"model", "ring_refiner"}, {"revision", code_revision()}, {"data", o.data.describe()},
                     {"splits", {{"file_hash", split.splits_hash}, {"train", o.data.train_split}, {"validation", o.data.val_split}}},
                     {"seed", o.seed}, {"factor", o.factor}, {"loss", o.loss}, {"loss_options", loss_options}, {"options", options}, {"threads", o.threads}};
  const std::string log_path = o.log.empty() ? o.out + ".jsonl" : o.log;
  std::ofstream log(log_path);
  if (!log) throw std::runtime_error(fmt::format("{}: cannot write the log", log_path));
  auto start = meta.provenance;
  start["event"] = "start";
  start["provenance"] = provenance(o.seed);
  start["train_samples"] = x.size(0);
  start["val_samples"] = vx.size(0);
  start["train_scans"] = split.train.size();
  start["val_scans"] = split.val.size();
  if (!supervised) start["train_patches"] = patches.size();
  start["feature_mean"] = meta.standardiser.mean;
  start["feature_scale"] = meta.standardiser.scale;
  log << start.dump() << '\n';
  RingRefinerSummary summary;
  summary.train_samples = x.size(0);
  summary.val_samples = vx.size(0);
  {
    const auto v = validate_refiner(net, val, vx, vy, o.huber_m);
    summary.val_within_interp = summary.val_within = v.within;
    summary.val_f_interp = summary.val_f = v.f;
    auto line = refiner_validation_json(v);
    line["epoch"] = 0;
    line["step"] = 0;
    log << line.dump() << '\n';
    meta.provenance["epoch"] = 0;
    meta.provenance["best_epoch"] = 0;
    refiner::save_refiner(o.out, net, meta);  // interp until an epoch beats it on validation
  }
  const std::int64_t steps_per_epoch = units / per_step, total = steps_per_epoch * o.epochs;
  std::mt19937_64 rng(o.seed);
  std::vector<std::int64_t> order(static_cast<std::size_t>(units));
  std::int64_t step = 0;
  std::string stop_reason = "epochs";
  int epoch = 1;
  for (; epoch <= o.epochs; ++epoch) {
    const auto e0 = std::chrono::steady_clock::now();
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    const auto perm = torch::tensor(order, torch::kLong);
    double sum = 0, lr = o.learning_rate;
    for (std::int64_t b = 0; b < steps_per_epoch; ++b, ++step) {
      const double t = static_cast<double>(step) / static_cast<double>(std::max<std::int64_t>(1, total - 1));
      lr = o.learning_rate * (0.05 + 0.95 * 0.5 * (1 + std::cos(std::numbers::pi * t)));
      for (auto& group : adam.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
      torch::Tensor loss;
      if (supervised) {
        const auto idx = perm.narrow(0, b * o.batch, o.batch);
        loss = torch::nn::functional::smooth_l1_loss(net->forward(x.index_select(0, idx)), y.index_select(0, idx),
                                                     torch::nn::functional::SmoothL1LossFuncOptions().beta(o.huber_m));
      } else {
        if (redraw_seed) set_loss.options["seed"] = static_cast<std::int64_t>(o.seed * 1000003u + static_cast<std::uint64_t>(step));
        std::vector<torch::Tensor> terms;
        for (std::int64_t k = 0; k < per_step; ++k) {
          const auto& p = patches[static_cast<std::size_t>(order[static_cast<std::size_t>(b * per_step + k)])];
          auto placed = refiner::place(p.made, net->forward(p.x));
          auto truth = p.truth;
          if (equal_sizes) {
            const auto n = std::min(placed.size(0), truth.size(0));
            placed = refiner_random_rows(placed, n, rng);
            truth = refiner_random_rows(truth, n, rng);
          }
          terms.push_back(point_cloud_loss(placed.unsqueeze(0), truth.unsqueeze(0), set_loss));
        }
        loss = torch::stack(terms).mean();
      }
      adam.zero_grad();
      loss.backward();
      adam.step();
      sum += loss.item<double>();
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - e0).count();
    summary.last_loss = sum / static_cast<double>(steps_per_epoch);
    if (!std::isfinite(summary.last_loss))
      throw std::runtime_error(fmt::format("train_ring_refiner: the loss became {} at epoch {}", summary.last_loss, epoch));
    const auto v = validate_refiner(net, val, vx, vy, o.huber_m);
    summary.val_within = v.within;
    const bool best = v.f > summary.val_f;
    meta.provenance["epoch"] = epoch;
    meta.provenance["last_loss"] = summary.last_loss;
    if (best) {
      summary.val_f = v.f;
      summary.best_epoch = epoch;
      meta.provenance["best_epoch"] = epoch;
      refiner::save_refiner(o.out, net, meta);
    }
    auto line = refiner_validation_json(v);
    line.update({{"epoch", epoch},
                 {"step", step},
                 {"loss", summary.last_loss},
                 {"lr", lr},
                 {"best", best},
                 {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()},
                 {"steps_per_second", static_cast<double>(steps_per_epoch) / seconds}});
    log << line.dump() << '\n' << std::flush;
    if (o.progress)
      o.progress(fmt::format("epoch {}/{} step {} loss {:.5f} | val F@0.1 {:.4f} (best {:.4f} at epoch {}; interp {:.4f})", epoch,
                             o.epochs, step, summary.last_loss, v.f, summary.val_f, summary.best_epoch, summary.val_f_interp));
    if (o.patience > 0 && epoch - summary.best_epoch >= o.patience) {
      stop_reason = "patience";
      break;
    }
  }
  summary.epochs = std::min(epoch, o.epochs);
  summary.steps = step;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  log << nlohmann::json{{"event", "stop"}, {"reason", stop_reason}, {"epochs", summary.epochs}, {"best_epoch", summary.best_epoch},
                        {"val_f", summary.val_f}, {"val_f_interp", summary.val_f_interp}, {"seconds", summary.seconds}}
             .dump()
      << '\n';
  return summary;
}

}  // namespace pcdist::upsampler

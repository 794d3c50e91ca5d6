#include "pcdist/upsampler/ring_refiner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "pcdist/lidar/decimation.hpp"
#include "pcdist/metrics/nearest_neighbors.hpp"
#include "pcdist/metrics/validation.hpp"
#include "pcdist/upsampler/checkpoint.hpp"
#include "pcdist/upsampler/runtime.hpp"
#include "ring_refiner_net.hpp"

namespace pcdist::upsampler {
namespace refiner {

RefinerNetImpl::RefinerNetImpl(int hidden)
    : l1(register_module("l1", torch::nn::Linear(kRingRefinerFeatures, hidden))),
      l2(register_module("l2", torch::nn::Linear(hidden, hidden))),
      l3(register_module("l3", torch::nn::Linear(hidden, 3))) {
  torch::NoGradGuard no_grad;
  l3->weight.zero_();
  l3->bias.zero_();
}

torch::Tensor RefinerNetImpl::forward(const torch::Tensor& x) { return l3(torch::relu(l2(torch::relu(l1(x))))); }

torch::Tensor Standardiser::apply(const RefinerFeatures& f) const {
  auto t = torch::from_blob(const_cast<float*>(f.data()), {f.rows(), kRingRefinerFeatures}, torch::kFloat).clone();
  return (t - torch::tensor(mean)) / torch::tensor(scale);
}

void save_refiner(const std::filesystem::path& path, RefinerNet& net, const RefinerMeta& meta) {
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

torch::Tensor place(const torch::Tensor& made, const torch::Tensor& offsets) {
  const auto x = made.select(1, 0), y = made.select(1, 1);
  const auto r = torch::hypot(x, y);
  const auto moving = r > 0;
  const auto c = torch::where(moving, x / r.clamp_min(1e-30), torch::ones_like(r));
  const auto s = torch::where(moving, y / r.clamp_min(1e-30), torch::zeros_like(r));
  const auto o0 = offsets.select(1, 0), o1 = offsets.select(1, 1), o2 = offsets.select(1, 2);
  return made + torch::stack({o0 * c - o1 * s, o0 * s + o1 * c, o2}, 1);
}

}  // namespace refiner

namespace {
constexpr double kMinRange = 0.1;  // metres: the clamp of the features' ranges
}  // namespace

RefinerFeatures refiner_features(const Cloud& low, const lidar::RingUpsampling& up) {
  const Eigen::Index N = low.rows();
  RefinerFeatures f(up.new_points, kRingRefinerFeatures);
  for (Eigen::Index k = 0; k < up.new_points; ++k) {
    const auto n = up.points.row(N + k);
    const auto u = low.row(up.source[static_cast<std::size_t>(N + k)]);
    const double rn = std::max(kMinRange, std::hypot(double(n(0)), double(n(1))));
    const double ru = std::max(kMinRange, std::hypot(double(u(0)), double(u(1))));
    const double t = up.fraction.empty() ? 0.5 : up.fraction[static_cast<std::size_t>(k)];
    const double rl = t == 0.5 ? 2 * rn - ru : (rn - (1 - t) * ru) / t;
    const double en = std::atan2(double(n(2)), rn), eu = std::atan2(double(u(2)), ru);
    f.row(k) << static_cast<float>(std::log(rn)), static_cast<float>(std::log(ru)), static_cast<float>((ru - rl) / rn),
        static_cast<float>(10 * en), static_cast<float>(100 * (eu - en)), u(2) - n(2), n(2);
  }
  return f;
}

RefinerSamples refiner_samples(const ScanData& scan, double max_match_m, int factor) {
  lidar::check_decimation_factor(factor, "refiner_samples");
  const auto kept = lidar::decimate_indices(scan.ring, lidar::KeepRings::even, factor);
  const auto n_dropped = static_cast<Eigen::Index>(scan.ring.size() - kept.size());
  if (kept.empty() || n_dropped == 0)
    throw std::invalid_argument(
        fmt::format("refiner_samples: scan {} needs points on kept and dropped rings (factor {})", scan.name, factor));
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
  lidar::RingUpsampleOptions interp;
  interp.factor = factor;
  const auto up = lidar::upsample_rings(low, low_ring, interp);
  if (up.new_points == 0) throw std::invalid_argument(fmt::format("refiner_samples: interp makes no point on scan {}", scan.name));
  const Cloud made = up.points.bottomRows(up.new_points);
  const auto nn = metrics::nearest_neighbors(made, dropped, metrics::NeighborSearch::kd_tree);
  RefinerSamples s;
  s.made = made;
  s.made_ring.assign(up.ring.end() - up.new_points, up.ring.end());
  s.dropped = dropped;
  for (Eigen::Index i = 0; i < scan.points.rows(); ++i)
    if (!is_kept[static_cast<std::size_t>(i)]) s.dropped_ring.push_back(scan.ring[static_cast<std::size_t>(i)]);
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
  explicit RingRefinerUpsampler(CheckpointFile& file) : name_(file.path.string()), net_(refiner::load_refiner(file, meta_)) {
    interp_.factor = meta_.provenance.value("factor", 2);
    lidar::check_decimation_factor(interp_.factor, name_.c_str());
  }

  Cloud upsample(const Cloud& low, const std::vector<int>& ring, UpsampleStats* stats) const override {
    const auto t0 = std::chrono::steady_clock::now();
    metrics::require_valid_cloud(low, "pcdist::upsampler::ScanUpsampler::upsample", "scan");
    const auto up = lidar::upsample_rings(low, ring, interp_);
    Cloud out = up.points;
    if (up.new_points > 0) {
      torch::NoGradGuard no_grad;
      Cloud made = up.points.bottomRows(up.new_points);
      const auto made_t = torch::from_blob(made.data(), {made.rows(), 3}, torch::kFloat);
      const auto placed = refiner::place(made_t, net_->forward(meta_.standardiser.apply(refiner_features(low, up)))).contiguous();
      out.bottomRows(up.new_points) = Eigen::Map<const Cloud>(placed.data_ptr<float>(), up.new_points, 3);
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
  refiner::RefinerMeta meta_;
  lidar::RingUpsampleOptions interp_;  // interp at the checkpoint's factor
  mutable refiner::RefinerNet net_;  // forward is not const
};
}  // namespace

std::unique_ptr<ScanUpsampler> load_ring_refiner(CheckpointFile& file) { return std::make_unique<RingRefinerUpsampler>(file); }

Cloud refine_scan(const std::string& model, const Cloud& low, const std::vector<int>& ring, UpsampleStats* stats, int threads) {
  set_threads(threads);
  auto file = open_checkpoint(model);
  return load_ring_refiner(file)->upsample(low, ring, stats);
}

}  // namespace pcdist::upsampler

#include "pcdist/upsampler/dataset.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <tuple>
#include <utility>

#include <fmt/format.h>

#include "pcdist/evaluate/splits.hpp"
#include "pcdist/lidar/decimation.hpp"
#include "pcdist/lidar/patches.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/ring_upsampling.hpp"
#include "pcdist/lidar/rings.hpp"
#include "pcdist/lidar/sensor.hpp"
#include "pcdist/lidar/simulator.hpp"
#include "pcdist/upsampler/input_normalizer.hpp"

namespace pcdist::upsampler {

std::string DataSpec::describe() const {
  const std::string sim = sim_scans < 0 ? std::string("sim") : fmt::format("sim:{}", sim_scans);
  if (!kitti) return sim;
  return sim_scans != 0 ? fmt::format("kitti:{}+{}", dir, sim) : fmt::format("kitti:{}", dir);
}

namespace {
int parse_sim_count(std::string_view text, std::string_view whole) {
  if (text == "sim") return -1;
  const std::string n(text.substr(4));
  int count = 0;
  try {
    std::size_t used = 0;
    count = std::stoi(n, &used);
    if (used != n.size()) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw std::invalid_argument(fmt::format("data '{}': expected sim:N with an integer N", whole));
  }
  if (count < 1) throw std::invalid_argument(fmt::format("data '{}': need at least 1 simulated street per split", whole));
  return count;
}
}  // namespace

DataSpec parse_data_spec(std::string_view text) {
  DataSpec s;
  if (text == "sim" || text.starts_with("sim:")) {
    s.sim_scans = parse_sim_count(text, text);
    return s;
  }
  if (text.starts_with("kitti:") && text.size() > 6) {
    s.kitti = true;
    std::string_view dir = text.substr(6);
    s.sim_scans = 0;
    if (const auto plus = dir.rfind("+sim"); plus != std::string_view::npos &&
                                              (dir.substr(plus + 1) == "sim" || dir.substr(plus + 1).starts_with("sim:"))) {
      s.sim_scans = parse_sim_count(dir.substr(plus + 1), text);
      dir = dir.substr(0, plus);
    }
    if (dir.empty()) throw std::invalid_argument(fmt::format("data '{}': expected kitti:DIR", text));
    s.dir = std::string(dir);
    return s;
  }
  throw std::invalid_argument(fmt::format("data '{}': expected sim, sim:N, kitti:DIR, kitti:DIR+sim or kitti:DIR+sim:N", text));
}

Cloud interp_partners(const Cloud& low, const std::vector<int>& ring) {
  const auto up = lidar::upsample_rings(low, ring, {});
  Cloud partner = low;
  for (Eigen::Index k = low.rows(); k < up.points.rows(); ++k) partner.row(up.source[static_cast<std::size_t>(k)]) = up.points.row(k);
  return partner;
}

void add_interp_partners(ScanData& scan) {
  const auto kept = lidar::decimate_indices(scan.ring, lidar::KeepRings::even);
  Cloud low(static_cast<Eigen::Index>(kept.size()), 3);
  std::vector<int> low_ring(kept.size());
  for (std::size_t i = 0; i < kept.size(); ++i) low.row(static_cast<Eigen::Index>(i)) = scan.points.row(kept[i]), low_ring[i] = scan.ring[static_cast<std::size_t>(kept[i])];
  const Cloud p = interp_partners(low, low_ring);
  scan.partner = scan.points;
  for (std::size_t i = 0; i < kept.size(); ++i) scan.partner.row(kept[i]) = p.row(static_cast<Eigen::Index>(i));
}

void augment_pair(PatchPair& pair, double angle, bool mirror) {
  const double c = std::cos(angle), s = std::sin(angle), m = mirror ? -1.0 : 1.0;
  for (Cloud* cloud : {&pair.input, &pair.target, &pair.partner}) {
    for (Eigen::Index i = 0; i < cloud->rows(); ++i) {
      const double x = (*cloud)(i, 0), y = (*cloud)(i, 1);
      (*cloud)(i, 0) = static_cast<float>(c * x - s * y);
      (*cloud)(i, 1) = static_cast<float>(m * (s * x + c * y));
    }
  }
  const double x = pair.sensor.x(), y = pair.sensor.y();
  pair.sensor.x() = static_cast<float>(c * x - s * y);
  pair.sensor.y() = static_cast<float>(m * (s * x + c * y));
}

namespace {
/// The scans of one split: its KITTI files in `spec.dir` (when kitti) and its hdl64 streets.
std::vector<ScanData> split_scans(const DataSpec& spec, const evaluate::DataSplits& splits, const std::string& split) {
  std::vector<ScanData> out;
  if (spec.kitti) {
    for (const auto& f : evaluate::kitti_split_files(splits, spec.dir, split)) {
      ScanData s;
      s.name = f.filename().string();
      s.points = lidar::read_cloud(f);
      s.ring = lidar::rings_from_firing_order(s.points).ring;
      out.push_back(std::move(s));
    }
  }
  if (spec.sim_scans != 0) {
    auto seeds = evaluate::simulated_split_seeds(splits, "hdl64", split);
    const auto cap = static_cast<std::size_t>(spec.sim_scans);
    if (spec.sim_scans > 0 && seeds.size() > cap) seeds.resize(cap);
    const auto sensor = lidar::hdl64_sensor();
    for (const auto seed : seeds) {
      auto scan = lidar::simulate_street(sensor, seed);
      out.push_back({fmt::format("sim-{}", seed), std::move(scan.points), std::move(scan.ring), {}});
    }
  }
  for (auto& scan : out) add_interp_partners(scan);
  return out;
}
}  // namespace

ScanSplit load_scans(const DataSpec& spec, SplitsToLoad which) {
  const auto& names = evaluate::split_names();
  for (const std::string* split : {&spec.train_split, &spec.val_split})
    if (std::find(names.begin(), names.end(), *split) == names.end())
      throw std::invalid_argument(fmt::format("load_scans: unknown split '{}' (train, validation, test)", *split));
  if (spec.train_split == spec.val_split)
    throw std::invalid_argument(fmt::format("load_scans: the train and validation splits are both '{}'", spec.train_split));
  std::error_code ec;
  if (spec.kitti && !std::filesystem::is_directory(spec.dir, ec))
    throw std::runtime_error(fmt::format("load_scans: {}: not a folder of KITTI .bin scans", spec.dir));
  const auto file = spec.splits.empty() ? evaluate::default_splits_path() : std::filesystem::path(spec.splits);
  const auto splits = evaluate::read_splits(file);
  if (spec.kitti)  // every listed scan is there before any is read
    for (const auto& name : {spec.train_split, spec.val_split}) (void)evaluate::kitti_split_files(splits, spec.dir, name);
  ScanSplit split;
  split.splits_hash = splits.content_hash;
  const bool train = which != SplitsToLoad::validation, val = which != SplitsToLoad::train;
  if (train) split.train = split_scans(spec, splits, spec.train_split);
  if (val) split.val = split_scans(spec, splits, spec.val_split);
  for (const auto& [scans, name, wanted] :
       {std::tuple{&split.train, spec.train_split, train}, std::tuple{&split.val, spec.val_split, val}})
    if (wanted && scans->empty())
      throw std::runtime_error(fmt::format("load_scans: {}: split '{}' has no scans for data {}", file.string(), name,
                                           spec.describe()));
  return split;
}

std::vector<PatchPair> make_pairs(const std::vector<ScanData>& scans, std::int64_t n, int per_scan, std::uint64_t seed) {
  std::vector<PatchPair> out;
  std::string last_error;
  for (std::size_t s = 0; s < scans.size(); ++s) {
    lidar::PatchOptions po;
    po.points = n;
    po.keep = lidar::KeepRings::even;
    po.seed = seed ^ (0x9e3779b97f4a7c15ULL * (s + 1));
    std::vector<lidar::Patch> patches;
    try {
      patches = lidar::extract_patches(scans[s].points, scans[s].ring, po, per_scan);
    } catch (const std::runtime_error& e) {
      last_error = fmt::format("{}: {}", scans[s].name, e.what());
      continue;
    }
    for (auto& p : patches) {
      const InputNormalizer normalizer = normalizer_of(p.low);
      PatchPair pair;
      pair.input = normalizer.apply(p.low);
      pair.target = normalizer.apply(p.full);
      if (scans[s].partner.rows() == scans[s].points.rows()) {
        Cloud partner(p.low.rows(), 3);
        for (Eigen::Index j = 0; j < p.low.rows(); ++j) partner.row(j) = scans[s].partner.row(p.low_index[static_cast<std::size_t>(j)]);
        pair.partner = normalizer.apply(partner);
      }
      pair.input_points = std::move(p.low);
      pair.centre = normalizer.centre;
      pair.sensor = (-normalizer.centre / normalizer.scale).cast<float>();
      pair.scale = normalizer.scale;
      pair.scan = static_cast<int>(s);
      out.push_back(std::move(pair));
    }
  }
  if (out.empty())
    throw std::runtime_error(last_error.empty() ? std::string("make_pairs: no scans") : last_error);
  return out;
}

}  // namespace pcdist::upsampler

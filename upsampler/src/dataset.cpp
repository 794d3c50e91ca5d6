#include "pcdist/upsampler/dataset.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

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
  if (!kitti) return fmt::format("sim:{}", sim_scans);
  return sim_scans > 0 ? fmt::format("kitti:{}+sim:{}", dir, sim_scans) : fmt::format("kitti:{}", dir);
}

namespace {
int parse_sim_count(std::string_view text, std::string_view whole) {
  if (text == "sim") return DataSpec{}.sim_scans;
  const std::string n(text.substr(4));
  int count = 0;
  try {
    std::size_t used = 0;
    count = std::stoi(n, &used);
    if (used != n.size()) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw std::invalid_argument(fmt::format("data '{}': expected sim:N with an integer N", whole));
  }
  if (count < 2) throw std::invalid_argument(fmt::format("data '{}': need at least 2 simulated scans", whole));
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
  throw std::invalid_argument(fmt::format("data '{}': expected sim, sim:N, kitti:DIR or kitti:DIR+sim:N", text));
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

ScanSplit load_scans(const DataSpec& spec) {
  if (spec.val_scans < 1) throw std::invalid_argument("load_scans: val_scans must be >= 1");
  ScanSplit split;
  auto add = [&](std::vector<ScanData> all) {  // the last val_scans of a source are held out
    const auto n_train = all.size() - static_cast<std::size_t>(spec.val_scans);
    for (std::size_t i = 0; i < all.size(); ++i) {
      add_interp_partners(all[i]);
      (i < n_train ? split.train : split.val).push_back(std::move(all[i]));
    }
  };
  if (spec.kitti) {
    std::vector<ScanData> all;
    std::error_code ec;
    if (!std::filesystem::is_directory(spec.dir, ec))
      throw std::runtime_error(fmt::format("{}: not a folder of KITTI .bin scans", spec.dir));
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(spec.dir))
      if (e.is_regular_file() && e.path().extension() == ".bin") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (static_cast<int>(files.size()) < spec.val_scans + 1)
      throw std::runtime_error(fmt::format("{}: has {} .bin scans, needs at least {} (train + {} held out)", spec.dir,
                                           files.size(), spec.val_scans + 1, spec.val_scans));
    for (const auto& f : files) {
      ScanData s;
      s.name = f.filename().string();
      s.points = lidar::read_cloud(f);
      s.ring = lidar::rings_from_firing_order(s.points).ring;
      all.push_back(std::move(s));
    }
    add(std::move(all));
  }
  if (!spec.kitti || spec.sim_scans > 0) {
    std::vector<ScanData> all;
    if (spec.sim_scans < spec.val_scans + 1)
      throw std::invalid_argument(fmt::format("sim:{}: needs more than {} scans", spec.sim_scans, spec.val_scans));
    const auto sensor = lidar::hdl64_sensor();
    for (int i = 1; i <= spec.sim_scans; ++i) {
      auto scan = lidar::simulate_street(sensor, static_cast<std::uint64_t>(i));
      all.push_back({fmt::format("sim-{}", i), std::move(scan.points), std::move(scan.ring), {}});
    }
    add(std::move(all));
  }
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

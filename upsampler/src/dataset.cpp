#include "pcdist/upsampler/dataset.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "pcdist/lidar/patches.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/rings.hpp"
#include "pcdist/lidar/sensor.hpp"
#include "pcdist/lidar/simulator.hpp"
#include "pcdist/upsampler/input_normalizer.hpp"

namespace pcdist::upsampler {

std::string DataSpec::describe() const {
  return kitti ? fmt::format("kitti:{}", dir) : fmt::format("sim:{}", sim_scans);
}

DataSpec parse_data_spec(std::string_view text) {
  DataSpec s;
  if (text == "sim") return s;
  if (text.starts_with("sim:")) {
    const std::string n(text.substr(4));
    try {
      std::size_t used = 0;
      s.sim_scans = std::stoi(n, &used);
      if (used != n.size()) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw std::invalid_argument(fmt::format("--data '{}': expected sim:N with an integer N", text));
    }
    if (s.sim_scans < 2) throw std::invalid_argument(fmt::format("--data '{}': need at least 2 scans", text));
    return s;
  }
  if (text.starts_with("kitti:") && text.size() > 6) {
    s.kitti = true;
    s.dir = std::string(text.substr(6));
    return s;
  }
  throw std::invalid_argument(fmt::format("--data '{}': expected sim, sim:N or kitti:DIR", text));
}

ScanSplit load_scans(const DataSpec& spec) {
  if (spec.val_scans < 1) throw std::invalid_argument("load_scans: val_scans must be >= 1");
  std::vector<ScanData> all;
  if (spec.kitti) {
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
  } else {
    if (spec.sim_scans < spec.val_scans + 1)
      throw std::invalid_argument(fmt::format("sim:{}: needs more than {} scans", spec.sim_scans, spec.val_scans));
    const auto sensor = lidar::hdl64_sensor();
    for (int i = 1; i <= spec.sim_scans; ++i) {
      auto scan = lidar::simulate_street(sensor, static_cast<std::uint64_t>(i));
      all.push_back({fmt::format("sim-{}", i), std::move(scan.points), std::move(scan.ring)});
    }
  }
  ScanSplit split;
  const auto n_train = all.size() - static_cast<std::size_t>(spec.val_scans);
  for (std::size_t i = 0; i < all.size(); ++i) (i < n_train ? split.train : split.val).push_back(std::move(all[i]));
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
      pair.input_points = std::move(p.low);
      pair.centre = normalizer.centre;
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

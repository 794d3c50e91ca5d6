#include "pcdist/evaluate/splits.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <set>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace pcdist::evaluate {
namespace {

void check_split_name(std::string_view split, const std::string& where) {
  const auto& names = split_names();
  if (std::find(names.begin(), names.end(), split) == names.end())
    throw std::invalid_argument(fmt::format("{}: unknown split '{}' (train, validation, test)", where, split));
}

/// "fnv1a64:<hex>" of `bytes` (64-bit FNV-1a).
std::string fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) h = (h ^ static_cast<std::uint64_t>(static_cast<unsigned char>(c))) * 0x100000001b3ULL;
  return fmt::format("fnv1a64:{:016x}", h);
}

}  // namespace

const std::vector<std::string>& split_names() {
  static const std::vector<std::string> names = {"train", "validation", "test"};
  return names;
}

DataSplits read_splits(const std::filesystem::path& path) {
  const std::string where = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open", where));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(fmt::format("{}: not JSON: {}", where, e.what()));
  }
  DataSplits out;
  out.content_hash = fnv1a64(text);
  try {
    std::map<std::string, std::string> split_of;  // every scan and "sensor seed", to find one in two splits
    auto claim = [&](const std::string& item, const std::string& split) {
      const auto [it, fresh] = split_of.emplace(item, split);
      if (!fresh)
        throw std::invalid_argument(fmt::format("{}: {} is in two splits ({} and {})", where, item, it->second, split));
    };
    const nlohmann::json kitti = j.value("kitti", nlohmann::json::object());
    const nlohmann::json simulated = j.value("simulated", nlohmann::json::object());
    for (const auto& [split, names] : kitti.items()) {
      check_split_name(split, where + ": kitti");
      for (const auto& name : names) {
        claim("KITTI scan " + name.get<std::string>(), split);
        out.kitti[split].push_back(name.get<std::string>());
      }
    }
    for (const auto& [sensor, splits] : simulated.items()) {
      for (const auto& [split, range] : splits.items()) {
        check_split_name(split, fmt::format("{}: simulated {}", where, sensor));
        const auto first = range.at("first_seed").get<std::uint64_t>();
        const auto count = range.at("count").get<std::int64_t>();
        if (count < 1)
          throw std::invalid_argument(fmt::format("{}: simulated {} {}: count must be >= 1, got {}", where, sensor, split, count));
        auto& seeds = out.simulated[sensor][split];
        for (std::int64_t k = 0; k < count; ++k) {
          seeds.push_back(first + static_cast<std::uint64_t>(k));
          claim(fmt::format("{} street seed {}", sensor, seeds.back()), split);
        }
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(fmt::format("{}: malformed splits: {}", where, e.what()));
  }
  return out;
}

std::filesystem::path default_splits_path() { return std::filesystem::path(PCDIST_SOURCE_DIR) / "data" / "splits.json"; }

std::string split_of_kitti_scan(const DataSplits& splits, std::string_view name) {
  for (const auto& [split, names] : splits.kitti)
    if (std::find(names.begin(), names.end(), name) != names.end()) return split;
  return "";
}

std::vector<std::filesystem::path> kitti_split_files(const DataSplits& splits, const std::filesystem::path& dir,
                                                     std::string_view split) {
  check_split_name(split, "kitti_split_files");
  std::vector<std::filesystem::path> files;
  const auto it = splits.kitti.find(std::string(split));
  if (it == splits.kitti.end()) return files;
  for (const auto& name : it->second) {
    const auto file = dir / (name + ".bin");
    if (!std::filesystem::exists(file))
      throw std::runtime_error(fmt::format("{}: split '{}' lists {}, which is not there", dir.string(), split, name));
    files.push_back(file);
  }
  return files;
}

std::vector<std::uint64_t> simulated_split_seeds(const DataSplits& splits, std::string_view sensor,
                                                 std::string_view split) {
  check_split_name(split, "simulated_split_seeds");
  const auto s = splits.simulated.find(std::string(sensor));
  if (s == splits.simulated.end()) return {};
  const auto it = s->second.find(std::string(split));
  return it == s->second.end() ? std::vector<std::uint64_t>{} : it->second;
}

}  // namespace pcdist::evaluate

#include "pcdist/evaluate/ring_split.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <stdexcept>
#include <unordered_set>

#include <fmt/format.h>

namespace pcdist::evaluate {
namespace {

int ring_count(const std::vector<int>& ring, const char* function) {
  int top = -1;
  for (int r : ring) {
    if (r < 0) throw std::invalid_argument(fmt::format("{}: negative ring id {}", function, r));
    top = std::max(top, r);
  }
  return top + 1;
}

/// Fills the per-point flags and counts from ring_kept.
void finish(RingSplit& s, const std::vector<int>& ring) {
  std::vector<Eigen::Index> points(s.ring_kept.size(), 0);
  for (int r : ring) ++points[static_cast<std::size_t>(r)];
  s.point_dropped.resize(ring.size());
  for (std::size_t i = 0; i < ring.size(); ++i) s.point_dropped[i] = !s.ring_kept[static_cast<std::size_t>(ring[i])];
  for (std::size_t r = 0; r < points.size(); ++r) {
    if (points[r] == 0) continue;
    if (s.ring_kept[r]) ++s.kept_rings, s.kept_points += points[r];
    else ++s.dropped_rings, s.dropped_points += points[r];
  }
}

struct PointKey {
  std::uint32_t x, y, z;
  bool operator==(const PointKey&) const = default;
};
struct PointKeyHash {
  std::size_t operator()(const PointKey& k) const {
    std::uint64_t h = k.x * 0x9e3779b97f4a7c15ULL;
    h ^= (k.y + 0x632be59bd9b4e019ULL + (h << 6) + (h >> 2));
    h ^= (k.z + 0x94d049bb133111ebULL + (h << 6) + (h >> 2));
    return static_cast<std::size_t>(h);
  }
};
PointKey key_of(const Cloud& c, Eigen::Index i) {
  return {std::bit_cast<std::uint32_t>(c(i, 0)), std::bit_cast<std::uint32_t>(c(i, 1)),
          std::bit_cast<std::uint32_t>(c(i, 2))};
}

}  // namespace

RingSplit split_by_low(const Cloud& truth, const std::vector<int>& truth_ring, const Cloud& low) {
  if (truth_ring.size() != static_cast<std::size_t>(truth.rows()))
    throw std::invalid_argument(
        fmt::format("split_by_low: {} ring ids for {} ground-truth points", truth_ring.size(), truth.rows()));
  const int rings = ring_count(truth_ring, "split_by_low");
  std::unordered_set<PointKey, PointKeyHash> in_low;
  in_low.reserve(static_cast<std::size_t>(low.rows()));
  for (Eigen::Index i = 0; i < low.rows(); ++i) in_low.insert(key_of(low, i));
  std::vector<Eigen::Index> total(static_cast<std::size_t>(rings), 0), found(static_cast<std::size_t>(rings), 0);
  Eigen::Index matched = 0;
  for (Eigen::Index i = 0; i < truth.rows(); ++i) {
    const auto r = static_cast<std::size_t>(truth_ring[static_cast<std::size_t>(i)]);
    ++total[r];
    if (in_low.contains(key_of(truth, i))) ++found[r], ++matched;
  }
  if (matched == 0)
    throw std::runtime_error(
        "split_by_low: no point of the low-resolution input is a ground-truth point (is it the decimated ground truth?)");
  RingSplit s;
  s.method = "low";
  s.ring_kept.resize(static_cast<std::size_t>(rings));
  for (std::size_t r = 0; r < total.size(); ++r) s.ring_kept[r] = total[r] > 0 && 2 * found[r] >= total[r];
  finish(s, truth_ring);
  return s;
}

RingSplit split_by_parity(const std::vector<int>& truth_ring, lidar::KeepRings keep, int factor) {
  lidar::check_decimation_factor(factor, "split_by_parity");
  const int rings = ring_count(truth_ring, "split_by_parity");
  RingSplit s;
  s.method = "parity";
  s.ring_kept.resize(static_cast<std::size_t>(rings));
  for (int r = 0; r < rings; ++r) s.ring_kept[static_cast<std::size_t>(r)] = lidar::is_kept(r, keep, factor);
  finish(s, truth_ring);
  return s;
}

}  // namespace pcdist::evaluate

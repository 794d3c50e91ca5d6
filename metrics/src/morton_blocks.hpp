#pragma once
// Clouds in Morton (z-order) order for exact nearest-neighbour searches: the points sorted by their
// Morton code on a common 2^10-per-axis grid, stored as padded SIMD columns in blocks of kLanes points,
// each block and each group of ~sqrt(blocks) blocks with its bounding box. A search starts at the query's
// Morton position (neighbours in space are mostly neighbours in the order), then visits the groups by box
// distance, nearest first, skipping every box farther than the nearest point found: exact, like a
// kd-tree query, with the common case in a few contiguous blocks. Used by the early-break Hausdorff
// search. (As a plain nearest-neighbour search for Chamfer it measured slower than the brute-force pass
// up to 4096 points and than nanoflann's kd-tree at 16384, one thread: it pays off only with the early break;
// morton_block_search.hpp searches 8 queries at a time instead.)

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include <omp.h>

#include "pcdist/cloud.hpp"
#include "simd_lanes.hpp"

namespace pcdist::metrics::morton {

using simd::FloatLanes;
using simd::kLanes;

// Blocks on each side of the query's Morton position searched before the best-first search.
inline constexpr Eigen::Index kNearBlocks = 2;

/// Morton (z-order) codes on a 2^10 grid per axis over the bounding box of both clouds.
struct MortonGrid {
  std::array<float, 3> low{}, scale{};  // scale: cells per metre
  MortonGrid(const Cloud& a, const Cloud& b) {
    std::array<float, 3> hi{};
    for (int k = 0; k < 3; ++k) {
      low[k] = std::min(a.col(k).minCoeff(), b.col(k).minCoeff());
      hi[k] = std::max(a.col(k).maxCoeff(), b.col(k).maxCoeff());
      scale[k] = hi[k] > low[k] ? 1023.0f / (hi[k] - low[k]) : 0.0f;
    }
  }
  /// Spreads the low 10 bits of v to every third bit.
  static std::uint64_t spread(std::uint64_t v) {
    v = (v | (v << 16)) & 0x030000FFull;
    v = (v | (v << 8)) & 0x0300F00Full;
    v = (v | (v << 4)) & 0x030C30C3ull;
    v = (v | (v << 2)) & 0x09249249ull;
    return v;
  }
  [[nodiscard]] std::uint64_t code(const Cloud& c, Eigen::Index i) const {
    std::array<std::uint64_t, 3> cell{};
    for (int k = 0; k < 3; ++k) cell[k] = static_cast<std::uint64_t>(std::clamp((c(i, k) - low[k]) * scale[k], 0.0f, 1023.0f));
    return spread(cell[0]) | (spread(cell[1]) << 1) | (spread(cell[2]) << 2);
  }
};

/// A cloud in Morton order: codes, original rows, padded columns and each block's bounding box.
struct MortonCloud {
  std::vector<std::uint32_t> codes;
  std::vector<std::int32_t> rows;
  simd::PaddedColumns cols;
  std::vector<std::array<float, 6>> boxes;        // per block of kLanes points: min xyz, max xyz
  std::vector<std::array<float, 6>> super_boxes;  // per group of `group` consecutive blocks
  Eigen::Index group = 8;                         // blocks per group: ~sqrt(blocks), so both levels are short
  Eigen::Index points = 0;

  static std::vector<std::uint64_t> sorted_keys(const Cloud& c, const MortonGrid& grid) {
    std::vector<std::uint64_t> keys(static_cast<std::size_t>(c.rows()));  // code << 32 | row: ties by row
    for (Eigen::Index i = 0; i < c.rows(); ++i) keys[i] = grid.code(c, i) << 32 | static_cast<std::uint64_t>(i);
    // LSD radix sort on the 30 code bits, 10 at a time: stable, so equal codes stay in row order (the
    // same order as sorting the keys; 5-10x faster than std::sort at 4096 points)
    std::vector<std::uint64_t> scratch(keys.size());
    for (int shift = 32; shift < 62; shift += 10) {
      std::array<std::uint32_t, 1025> start{};
      for (const auto k : keys) ++start[((k >> shift) & 1023u) + 1];
      for (std::size_t d = 1; d < start.size(); ++d) start[d] += start[d - 1];
      for (const auto k : keys) scratch[start[(k >> shift) & 1023u]++] = k;
      keys.swap(scratch);
    }
    return keys;
  }
  static std::vector<std::int32_t> rows_of(const std::vector<std::uint64_t>& keys) {
    std::vector<std::int32_t> r(keys.size());
    for (std::size_t s = 0; s < keys.size(); ++s) r[s] = static_cast<std::int32_t>(keys[s] & 0xFFFFFFFFull);
    return r;
  }
  MortonCloud(const Cloud& c, const MortonGrid& grid) : MortonCloud(c, sorted_keys(c, grid)) {}
  MortonCloud(const Cloud& c, const std::vector<std::uint64_t>& keys)
      : rows(rows_of(keys)), cols(c, rows), points(c.rows()) {
    codes.resize(keys.size());
    for (std::size_t s = 0; s < keys.size(); ++s) codes[s] = static_cast<std::uint32_t>(keys[s] >> 32);
    const Eigen::Index blocks = cols.size() / kLanes;
    boxes.resize(static_cast<std::size_t>(blocks));
    for (Eigen::Index b = 0; b < blocks; ++b) {
      auto& box = boxes[b];
      box = {cols.x[b * kLanes], cols.y[b * kLanes], cols.z[b * kLanes], cols.x[b * kLanes], cols.y[b * kLanes], cols.z[b * kLanes]};
      for (Eigen::Index s = b * kLanes + 1; s < std::min((b + 1) * kLanes, points); ++s) {
        box[0] = std::min(box[0], cols.x[s]), box[3] = std::max(box[3], cols.x[s]);
        box[1] = std::min(box[1], cols.y[s]), box[4] = std::max(box[4], cols.y[s]);
        box[2] = std::min(box[2], cols.z[s]), box[5] = std::max(box[5], cols.z[s]);
      }
    }
    group = std::clamp<Eigen::Index>(static_cast<Eigen::Index>(std::sqrt(static_cast<double>(blocks))), 4, 256);
    super_boxes.resize(static_cast<std::size_t>((blocks + group - 1) / group));
    for (Eigen::Index b = 0; b < blocks; ++b) {
      auto& sup = super_boxes[b / group];
      if (b % group == 0) sup = boxes[b];
      for (int k = 0; k < 3; ++k) sup[k] = std::min(sup[k], boxes[b][k]), sup[k + 3] = std::max(sup[k + 3], boxes[b][k + 3]);
    }
  }
  [[nodiscard]] Eigen::Index blocks() const { return static_cast<Eigen::Index>(boxes.size()); }
};

/// Squared distance from p to a box, made a little smaller (relative 1e-5) so that rounding never lets a
/// box look farther than a point inside it.
inline float box_squared_distance(const std::array<float, 6>& box, float px, float py, float pz) {
  const float dx = std::max({box[0] - px, 0.0f, px - box[3]});
  const float dy = std::max({box[1] - py, 0.0f, py - box[4]});
  const float dz = std::max({box[2] - pz, 0.0f, pz - box[5]});
  return (dx * dx + dy * dy + dz * dz) * (1.0f - 1e-5f);
}

/// One query point and the nearest point found so far (its squared float distance and its row; ties
/// to the lowest row, as the brute-force pass).
struct Query {
  float x, y, z;
  float nearest = std::numeric_limits<float>::infinity();
  std::int32_t nearest_row = std::numeric_limits<std::int32_t>::max();
};

/// Scores block blk of `to` for q. `stop(block_min)`: abandon the search (the caller's early break).
/// @return false when stopped
template <class Stop>
bool scan_block(const MortonCloud& to, Eigen::Index blk, Query& q, const Stop& stop) {
  const FloatLanes d = simd::squared_distances(simd::broadcast(q.x), simd::broadcast(q.y), simd::broadcast(q.z), to.cols, blk * kLanes);
  const float block_min = simd::min_lane(d);  // padding lanes: ~3e36, never the nearest
  if (stop(block_min)) return false;
  if (block_min <= q.nearest) {
    for (int l = 0; l < kLanes; ++l) {
      const Eigen::Index s = blk * kLanes + l;
      if (d[l] < q.nearest || (d[l] == q.nearest && s < to.points && to.rows[s] < q.nearest_row)) {
        q.nearest = d[l];
        q.nearest_row = to.rows[s];
      }
    }
  }
  return true;
}

/// The nearest point of `to` for q, its search starting at `to`'s Morton position `start` (the
/// lower_bound of q's code in to.codes). @return false when `stop` ended it early
template <class Stop>
bool nearest_in(const MortonCloud& to, Eigen::Index start, Query& q, const Stop& stop) {
  const Eigen::Index blocks = to.blocks();
  const Eigen::Index b0 = std::min<Eigen::Index>(start / kLanes, blocks - 1);
  const Eigen::Index near_low = std::max<Eigen::Index>(0, b0 - kNearBlocks), near_high = std::min(blocks, b0 + kNearBlocks + 1);
  for (Eigen::Index step = 0; step <= 2 * kNearBlocks; ++step) {
    const Eigen::Index blk = step % 2 == 0 ? b0 + step / 2 : b0 - (step + 1) / 2;
    if (blk >= near_low && blk < near_high && !scan_block(to, blk, q, stop)) return false;
  }
  // best first: the groups by box distance, nearest first (selected one at a time: most searches end in
  // the first), until no group's box is nearer than the nearest point
  thread_local std::vector<float> group_distance;
  group_distance.resize(to.super_boxes.size());
  for (std::size_t g = 0; g < to.super_boxes.size(); ++g) group_distance[g] = box_squared_distance(to.super_boxes[g], q.x, q.y, q.z);
  for (;;) {
    const auto next = std::min_element(group_distance.begin(), group_distance.end());
    if (!(*next <= q.nearest)) break;  // also ends when all are visited (inf)
    *next = std::numeric_limits<float>::infinity();
    const Eigen::Index g = next - group_distance.begin();
    for (Eigen::Index blk = g * to.group; blk < std::min(blocks, (g + 1) * to.group); ++blk) {
      if ((blk >= near_low && blk < near_high) || box_squared_distance(to.boxes[blk], q.x, q.y, q.z) > q.nearest) continue;
      if (!scan_block(to, blk, q, stop)) return false;
    }
  }
  return true;
}

/// Calls visit(slot, start) for every point slot of `from` in Morton order, with start = the lower_bound
/// of its code in `to` (a merge pointer per thread), in parallel when asked (dynamic chunks of 256).
/// @return the OpenMP team size
template <class Visit>
int for_each_in_order(const MortonCloud& from, const MortonCloud& to, bool parallel, const Visit& visit) {
  int threads = 1;
#pragma omp parallel num_threads(parallel ? omp_get_max_threads() : 1)
  {
#pragma omp single nowait
    threads = omp_get_num_threads();
    Eigen::Index last = -2, start = 0;  // this thread's previous slot and its position in `to`
#pragma omp for schedule(dynamic, 256)
    for (Eigen::Index slot = 0; slot < from.points; ++slot) {
      const std::uint32_t code = from.codes[slot];
      if (slot != last + 1) start = std::lower_bound(to.codes.begin(), to.codes.end(), code) - to.codes.begin();
      while (start < to.points && to.codes[start] < code) ++start;
      last = slot;
      visit(slot, start);
    }
  }
  return threads;
}

}  // namespace pcdist::metrics::morton

#include "pcdist/lidar/rings.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "pcdist/metrics/validation.hpp"

namespace pcdist::lidar {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

void count_points(RingAssignment& a) {
  a.points.assign(static_cast<std::size_t>(a.rings), 0);
  for (const int r : a.ring) ++a.points[static_cast<std::size_t>(r)];
}

struct Polar {
  std::vector<double> r, z;
};

Polar polar(const Cloud& p) {
  Polar out;
  out.r.resize(static_cast<std::size_t>(p.rows()));
  out.z.resize(out.r.size());
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    out.r[i] = std::hypot(static_cast<double>(p(i, 0)), static_cast<double>(p(i, 1)));
    out.z[i] = p(i, 2);
  }
  return out;
}

void require_finite_option(double v, const char* function, const char* name) {
  if (!std::isfinite(v)) throw std::invalid_argument(fmt::format("{}: {} must be finite", function, name));
}

/// Least-squares line z = h + r t over the given points; false if degenerate.
bool fit_line(const Polar& pol, const std::vector<Eigen::Index>& idx, double& h, double& t, double& rms) {
  const double n = static_cast<double>(idx.size());
  if (idx.size() < 3) return false;
  double mr = 0, mz = 0;
  for (const auto i : idx) { mr += pol.r[i]; mz += pol.z[i]; }
  mr /= n; mz /= n;
  double srr = 0, srz = 0;
  for (const auto i : idx) { srr += (pol.r[i] - mr) * (pol.r[i] - mr); srz += (pol.r[i] - mr) * (pol.z[i] - mz); }
  if (srr / n < 0.01) return false;  // < 0.1 m std in range: offset and slope not separable
  t = srz / srr;
  h = mz - t * mr;
  double ss = 0;
  for (const auto i : idx) { const double e = pol.z[i] - h - t * pol.r[i]; ss += e * e; }
  rms = std::sqrt(ss / n);
  return true;
}

std::vector<RingFit> fit_groups(const Polar& pol, const std::vector<std::vector<Eigen::Index>>& groups) {
  const std::size_t R = groups.size();
  std::vector<RingFit> fits(R);
  std::vector<bool> ok(R, false);
  for (std::size_t k = 0; k < R; ++k) {
    double h = 0, t = 0, rms = 0;
    fits[k].points = static_cast<Eigen::Index>(groups[k].size());
    if (fit_line(pol, groups[k], h, t, rms)) {
      fits[k].offset_m = h;
      fits[k].elevation_rad = std::atan(t);
      fits[k].rms_m = rms;
      ok[k] = true;
    }
  }
  // Offsets are one per block of beams (KITTI: 0.20 m and 0.12 m): a ring whose points lie at
  // nearly one range (ground only) can fit a wild offset. Fits more than 0.1 m from the median
  // offset are treated like rings without a fit.
  std::vector<double> offsets;
  for (std::size_t k = 0; k < R; ++k)
    if (ok[k]) offsets.push_back(fits[k].offset_m);
  if (!offsets.empty()) {
    std::nth_element(offsets.begin(), offsets.begin() + offsets.size() / 2, offsets.end());
    const double median = offsets[offsets.size() / 2];
    for (std::size_t k = 0; k < R; ++k)
      if (ok[k] && std::abs(fits[k].offset_m - median) > 0.1) ok[k] = false;
  }
  for (std::size_t k = 0; k < R; ++k) {
    if (ok[k]) continue;
    double h = 0.0;  // nearest fitted ring's offset, else 0
    for (std::size_t d = 1; d < R; ++d) {
      if (k >= d && ok[k - d]) { h = fits[k - d].offset_m; break; }
      if (k + d < R && ok[k + d]) { h = fits[k + d].offset_m; break; }
    }
    double mr = 0, mz = 0;
    for (const auto i : groups[k]) { mr += pol.r[i]; mz += pol.z[i]; }
    const double n = std::max<double>(1.0, static_cast<double>(groups[k].size()));
    fits[k].offset_m = h;
    fits[k].elevation_rad = std::atan2(mz / n - h, mr / n);
    double ss = 0;
    for (const auto i : groups[k]) {
      const double e = pol.z[i] - h - std::tan(fits[k].elevation_rad) * pol.r[i];
      ss += e * e;
    }
    fits[k].rms_m = std::sqrt(ss / n);
  }
  return fits;
}

std::vector<std::vector<Eigen::Index>> groups_of(const RingAssignment& a) {
  std::vector<std::vector<Eigen::Index>> g(static_cast<std::size_t>(a.rings));
  for (std::size_t i = 0; i < a.ring.size(); ++i) g[static_cast<std::size_t>(a.ring[i])].push_back(static_cast<Eigen::Index>(i));
  return g;
}

}  // namespace

RingAssignment rings_from_firing_order(const Cloud& points, const FiringOrderOptions& options) {
  constexpr const char* fn = "pcdist::lidar::rings_from_firing_order";
  metrics::require_valid_cloud(points, fn, "points");
  require_finite_option(options.start_azimuth_rad, fn, "start_azimuth_rad");
  if (!(options.jump_rad > 0.0 && options.jump_rad < kTwoPi)) {
    throw std::invalid_argument(fmt::format("{}: jump_rad must be in (0, 2 pi), got {}", fn, options.jump_rad));
  }
  RingAssignment out;
  out.ring.resize(static_cast<std::size_t>(points.rows()));
  int ring = 0;
  double previous = 0.0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    double a = std::atan2(static_cast<double>(points(i, 1)), static_cast<double>(points(i, 0))) - options.start_azimuth_rad;
    if (options.azimuth_decreases) a = -a;
    a = std::fmod(a, kTwoPi);
    if (a < 0) a += kTwoPi;
    if (i > 0 && a < previous - options.jump_rad) ++ring;
    out.ring[static_cast<std::size_t>(i)] = ring;
    previous = a;
  }
  out.rings = ring + 1;
  count_points(out);
  return out;
}

std::vector<RingFit> fit_rings(const Cloud& points, const RingAssignment& rings) {
  if (static_cast<Eigen::Index>(rings.ring.size()) != points.rows()) {
    throw std::invalid_argument(fmt::format("pcdist::lidar::fit_rings: {} ring ids for {} points", rings.ring.size(), points.rows()));
  }
  return fit_groups(polar(points), groups_of(rings));
}

std::vector<int> match_rings_to_beams(const std::vector<double>& ring_elevation_rad, const BeamTable& table,
                                      double max_offset_rad, double* offset_rad) {
  constexpr const char* fn = "pcdist::lidar::match_rings_to_beams";
  validate_beam_table(table);
  const int R = static_cast<int>(ring_elevation_rad.size());
  const int B = table.beams();
  if (R > B) throw std::invalid_argument(fmt::format("{}: {} rings but the table '{}' has {} beams", fn, R, table.name, B));
  if (R == 0) return {};
  std::vector<int> order(static_cast<std::size_t>(R));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return ring_elevation_rad[a] > ring_elevation_rad[b]; });

  const double step = 0.0001;  // rad (0.006 deg)
  const int steps = static_cast<int>(std::ceil(std::max(0.0, max_offset_rad) / step));
  double best_cost = std::numeric_limits<double>::infinity();
  std::vector<int> best;
  double best_delta = 0.0;
  std::vector<double> cost(static_cast<std::size_t>(R * B));
  std::vector<int> from(static_cast<std::size_t>(R * B));
  for (int s = -steps; s <= steps; ++s) {
    const double delta = s * step;
    // cost[i][j]: best cost with sorted ring i at beam j
    for (int i = 0; i < R; ++i) {
      double prefix = std::numeric_limits<double>::infinity();
      int prefix_at = -1;
      for (int j = 0; j < B; ++j) {
        const double d = ring_elevation_rad[order[i]] - table.elevation_rad[j] - delta;
        double c = std::numeric_limits<double>::infinity();
        int f = -1;
        if (i == 0) {
          c = d * d;
        } else if (prefix_at >= 0) {
          c = prefix + d * d;
          f = prefix_at;
        }
        // feasibility: R - 1 - i rings must still fit after beam j
        if (B - 1 - j < R - 1 - i) c = std::numeric_limits<double>::infinity();
        if (i > 0) {  // update the prefix minimum of row i-1 over beams <= j
          const double prev = cost[(i - 1) * B + j];
          if (prev < prefix) { prefix = prev; prefix_at = j; }
        }
        cost[i * B + j] = c;
        from[i * B + j] = f;
      }
    }
    int end = -1;
    double c = std::numeric_limits<double>::infinity();
    for (int j = 0; j < B; ++j)
      if (cost[(R - 1) * B + j] < c) { c = cost[(R - 1) * B + j]; end = j; }
    if (c < best_cost - 1e-15) {
      best_cost = c;
      best_delta = delta;
      best.assign(static_cast<std::size_t>(R), -1);
      for (int i = R - 1, j = end; i >= 0; --i) {
        best[order[i]] = j;
        j = from[i * B + j];
      }
    }
  }
  if (offset_rad) *offset_rad = best_delta;
  return best;
}

RingAssignment with_beams(const Cloud& points, RingAssignment rings, const BeamTable& table) {
  const auto fits = fit_rings(points, rings);
  std::vector<double> e;
  for (const auto& f : fits) e.push_back(f.elevation_rad);
  rings.beam = match_rings_to_beams(e, table);
  return rings;
}

RingAssignment rings_from_elevation(const Cloud& points, const BeamTable& table, const ElevationOptions& options) {
  constexpr const char* fn = "pcdist::lidar::rings_from_elevation";
  metrics::require_valid_cloud(points, fn, "points");
  validate_beam_table(table);
  const Polar pol = polar(points);
  const std::size_t N = pol.r.size();
  RingAssignment out;
  out.ring.resize(N);

  if (!options.calibrate) {
    require_finite_option(options.vertical_offset_m, fn, "vertical_offset_m");
    for (std::size_t i = 0; i < N; ++i) out.ring[i] = nearest_beam(table, std::atan2(pol.z[i] - options.vertical_offset_m, pol.r[i]));
    out.rings = table.beams();
    out.beam.resize(static_cast<std::size_t>(out.rings));
    std::iota(out.beam.begin(), out.beam.end(), 0);
    count_points(out);
    return out;
  }
  if (!(options.max_offset_m >= 0.0 && options.offset_step_m > 0.0 && options.bin_rad > 0.0 &&
        options.min_separation_rad > 0.0 && options.min_peak_points >= 1 && options.refinement_iterations >= 0 &&
        std::isfinite(options.max_offset_m) && std::isfinite(options.bin_rad) && std::isfinite(options.offset_step_m))) {
    throw std::invalid_argument(fmt::format("{}: bad options (need max_offset_m >= 0, steps and bins > 0, min_peak_points >= 1)", fn));
  }

  // (1) Hough vote over (offset h, elevation e): cell (k, b) counts the points with
  //     atan2(z - h_k, r) in bin b. Each point votes once per offset, along a curve through its beam's cell.
  const double margin = 0.035;  // 2 deg around the table
  const double e_lo = table.elevation_rad.back() - margin, e_hi = table.elevation_rad.front() + margin;
  const int bins = static_cast<int>(std::ceil((e_hi - e_lo) / options.bin_rad)) + 1;
  const int H = 2 * static_cast<int>(std::round(options.max_offset_m / options.offset_step_m)) + 1;
  auto offset_of = [&](int k) { return -options.max_offset_m + k * options.offset_step_m; };
  auto bin_of = [&](std::size_t i, double h) {
    return static_cast<int>(std::floor((std::atan2(pol.z[i] - h, pol.r[i]) - e_lo) / options.bin_rad));
  };
  std::vector<std::int32_t> votes(static_cast<std::size_t>(H) * bins, 0);
  auto vote = [&](std::size_t i, int sign) {
    for (int k = 0; k < H; ++k) {
      const int b = bin_of(i, offset_of(k));
      if (b >= 0 && b < bins) votes[static_cast<std::size_t>(k) * bins + b] += sign;
    }
  };
  for (std::size_t i = 0; i < N; ++i) vote(i, +1);

  // (2) Sequential extraction: the strongest cell (3-bin window) is a beam; its points (residual
  //     below the tolerance of the refitted line) leave the vote, which removes their ridges.
  struct Beam { double e, h; };
  std::vector<Beam> found;
  std::vector<bool> taken(N, false);
  const double tolerance = 1.5 * options.bin_rad;
  auto residual = [&](std::size_t i, const Beam& b) { return std::abs(std::atan2(pol.z[i] - b.h, pol.r[i]) - b.e); };
  std::int32_t first_peak = 0;
  while (static_cast<int>(found.size()) < table.beams()) {
    std::int32_t best = 0;
    int best_k = 0, best_b = 0;
    for (int k = 0; k < H; ++k) {
      const std::int32_t* row = votes.data() + static_cast<std::size_t>(k) * bins;
      for (int b = 1; b + 1 < bins; ++b) {
        const std::int32_t w = row[b - 1] + row[b] + row[b + 1];
        if (w > best) { best = w; best_k = k; best_b = b; }
      }
    }
    if (found.empty()) first_peak = best;
    if (best < std::max<std::int32_t>(options.min_peak_points, first_peak / 100)) break;
    Beam beam{e_lo + (best_b + 0.5) * options.bin_rad, offset_of(best_k)};
    std::vector<Eigen::Index> members;
    for (int it = 0; it <= options.refinement_iterations; ++it) {
      members.clear();
      for (std::size_t i = 0; i < N; ++i)
        if (!taken[i] && residual(i, beam) < tolerance) members.push_back(static_cast<Eigen::Index>(i));
      double h = 0, t = 0, rms = 0;
      if (it == options.refinement_iterations || !fit_line(pol, members, h, t, rms) || std::abs(h) > options.max_offset_m) break;
      beam = {std::atan(t), h};
    }
    if (members.empty()) {  // cannot happen with a positive vote, but never loop forever
      votes[static_cast<std::size_t>(best_k) * bins + best_b] = 0;
      continue;
    }
    for (const auto i : members) { taken[static_cast<std::size_t>(i)] = true; vote(static_cast<std::size_t>(i), -1); }
    found.push_back(beam);
  }
  if (found.empty()) throw std::runtime_error(fmt::format("{}: no beam found in {} points", fn, N));
  std::sort(found.begin(), found.end(), [](const Beam& a, const Beam& b) { return a.e > b.e; });

  // (3) every point to the beam with the smallest angular residual
  for (std::size_t i = 0; i < N; ++i) {
    double best_r = std::numeric_limits<double>::infinity();
    int arg = 0;
    for (std::size_t k = 0; k < found.size(); ++k) {
      const double res = residual(i, found[k]);
      if (res < best_r) { best_r = res; arg = static_cast<int>(k); }
    }
    out.ring[i] = arg;
  }
  // (4) rings numbered by fitted elevation (descending), beams without points dropped, matched to the table
  out.rings = static_cast<int>(found.size());
  count_points(out);
  std::vector<std::vector<Eigen::Index>> groups;
  for (auto& g : groups_of(out))
    if (!g.empty()) groups.push_back(std::move(g));
  const auto fits = fit_groups(pol, groups);
  std::vector<int> order(groups.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return fits[a].elevation_rad > fits[b].elevation_rad; });
  std::vector<double> elevations;
  for (std::size_t r = 0; r < order.size(); ++r) {
    for (const auto i : groups[order[r]]) out.ring[static_cast<std::size_t>(i)] = static_cast<int>(r);
    elevations.push_back(fits[order[r]].elevation_rad);
  }
  out.rings = static_cast<int>(groups.size());
  count_points(out);
  out.beam = match_rings_to_beams(elevations, table);
  return out;
}

RingAgreement ring_agreement(const RingAssignment& a, const RingAssignment& b) {
  if (a.ring.size() != b.ring.size()) {
    throw std::invalid_argument(fmt::format("pcdist::lidar::ring_agreement: {} vs {} points", a.ring.size(), b.ring.size()));
  }
  RingAgreement out;
  out.points = static_cast<Eigen::Index>(a.ring.size());
  if (out.points == 0) return out;
  const bool beams = a.beam.size() == static_cast<std::size_t>(a.rings) && b.beam.size() == static_cast<std::size_t>(b.rings);
  std::vector<std::vector<Eigen::Index>> table(static_cast<std::size_t>(a.rings), std::vector<Eigen::Index>(static_cast<std::size_t>(b.rings), 0));
  for (std::size_t i = 0; i < a.ring.size(); ++i) {
    ++table[a.ring[i]][b.ring[i]];
    if (beams && a.beam[a.ring[i]] == b.beam[b.ring[i]]) ++out.same_beam;
  }
  Eigen::Index majority = 0;
  for (const auto& row : table) majority += row.empty() ? 0 : *std::max_element(row.begin(), row.end());
  out.beam_fraction = static_cast<double>(out.same_beam) / static_cast<double>(out.points);
  out.partition_fraction = static_cast<double>(majority) / static_cast<double>(out.points);
  return out;
}

RingAssignment rings_from_column(const Eigen::MatrixXf& extras, const std::vector<std::string>& names) {
  RingAssignment out;
  const auto it = std::find(names.begin(), names.end(), "ring");
  if (it == names.end()) return out;
  const auto col = static_cast<Eigen::Index>(it - names.begin());
  out.ring.resize(static_cast<std::size_t>(extras.rows()));
  int max_id = -1;
  for (Eigen::Index i = 0; i < extras.rows(); ++i) {
    const float v = extras(i, col);
    if (!(v >= 0.0f) || v != std::round(v) || v > 1e6f) {
      throw std::runtime_error(fmt::format("ring column: point {} has ring {}, not a non-negative integer", i, v));
    }
    out.ring[static_cast<std::size_t>(i)] = static_cast<int>(v);
    max_id = std::max(max_id, static_cast<int>(v));
  }
  out.rings = max_id + 1;
  count_points(out);
  return out;
}

RingSource parse_ring_source(std::string_view name) {
  if (name == "auto") return RingSource::automatic;
  if (name == "column") return RingSource::column;
  if (name == "order") return RingSource::firing_order;
  if (name == "elevation") return RingSource::elevation;
  throw std::invalid_argument(fmt::format("ring source: expected auto, column, order or elevation, got '{}'", name));
}

RingAssignment assign_rings(const PointFile& file, RingSource source, const BeamTable& table) {
  if (source == RingSource::automatic || source == RingSource::column) {
    RingAssignment r = rings_from_column(file.extras, file.extra_names);
    if (r.rings > 0) return r;
    if (source == RingSource::column) throw std::runtime_error("the file has no \"ring\" column");
    source = RingSource::firing_order;
  }
  if (source == RingSource::firing_order) return rings_from_firing_order(file.points);
  RingAssignment e = rings_from_elevation(file.points, table);
  RingAssignment out;  // ids = matched beams
  out.ring.resize(e.ring.size());
  for (std::size_t i = 0; i < e.ring.size(); ++i) out.ring[i] = e.beam[static_cast<std::size_t>(e.ring[i])];
  out.rings = table.beams();
  count_points(out);
  out.beam.resize(static_cast<std::size_t>(out.rings));
  std::iota(out.beam.begin(), out.beam.end(), 0);
  return out;
}

}  // namespace pcdist::lidar

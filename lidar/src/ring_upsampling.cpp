#include "pcdist/lidar/ring_upsampling.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "pcdist/lidar/decimation.hpp"
#include "pcdist/lidar/ring_fit.hpp"
#include "pcdist/metrics/validation.hpp"

namespace pcdist::lidar {
namespace {

constexpr const char* kFunction = "pcdist::lidar::upsample_rings";
constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// One input ring: its points in input order and, for neighbour search, sorted by azimuth.
struct Ring {
  int id = 0;       ///< input id
  int out_id = 0;   ///< id in the output
  double elevation_rad = 0.0, tan_elevation = 0.0, offset_m = 0.0;  ///< fitted beam
  std::vector<Eigen::Index> members;  ///< input order
  std::vector<Eigen::Index> by_azimuth;  ///< the members sorted by azimuth
  std::vector<double> azimuth;        ///< of by_azimuth[k], ascending, in (-pi, pi]
  std::vector<double> range;          ///< horizontal range of by_azimuth[k]
};

double azimuth_of(const Cloud& p, Eigen::Index i) { return std::atan2(static_cast<double>(p(i, 1)), static_cast<double>(p(i, 0))); }
double range_of(const Cloud& p, Eigen::Index i) { return std::hypot(static_cast<double>(p(i, 0)), static_cast<double>(p(i, 1))); }

/// b - a, wrapped to [0, 2 pi): how far b lies after a in azimuth.
double azimuth_after(double a, double b) {
  const double d = std::fmod(b - a, kTwoPi);
  return d < 0 ? d + kTwoPi : d;
}

void validate(const Cloud& points, const std::vector<int>& ring, const RingUpsampleOptions& o) {
  metrics::require_valid_cloud(points, kFunction, "points");
  if (static_cast<Eigen::Index>(ring.size()) != points.rows())
    throw std::invalid_argument(fmt::format("{}: {} ring ids for {} points", kFunction, ring.size(), points.rows()));
  for (std::size_t i = 0; i < ring.size(); ++i)
    if (ring[i] < 0) throw std::invalid_argument(fmt::format("{}: point {} has ring {}", kFunction, i, ring[i]));
  if (!(o.depth_tolerance >= 0.0 && o.depth_tolerance < 1.0))
    throw std::invalid_argument(fmt::format("{}: depth_tolerance must be in [0, 1), got {}", kFunction, o.depth_tolerance));
  if (!(o.azimuth_window_rad > 0.0 && o.azimuth_window_rad <= std::numbers::pi))
    throw std::invalid_argument(fmt::format("{}: azimuth_window_rad must be in (0, pi], got {}", kFunction, o.azimuth_window_rad));
  check_decimation_factor(o.factor, kFunction);
}

/// The rings of the scan, top first (fitted elevation, descending), with output ids.
std::vector<Ring> rings_of(const Cloud& points, const std::vector<int>& ring, int factor) {
  const FittedRingIds fitted = fit_ring_ids(points, ring, RingNumbering::present_ids);
  std::vector<Ring> rings(fitted.ids.size());
  for (std::size_t i = 0; i < ring.size(); ++i)
    rings[static_cast<std::size_t>(fitted.index[i])].members.push_back(static_cast<Eigen::Index>(i));
  for (std::size_t k = 0; k < rings.size(); ++k) rings[k].id = fitted.ids[k];
  const auto& fits = fitted.fits;
  const bool one_residue =
      std::all_of(rings.begin(), rings.end(), [&](const Ring& r) { return r.id % factor == rings.front().id % factor; });
  for (std::size_t k = 0; k < rings.size(); ++k) {
    Ring& r = rings[k];
    r.out_id = one_residue ? r.id : factor * r.id;
    r.elevation_rad = fits[k].elevation_rad;
    r.tan_elevation = std::tan(r.elevation_rad);
    r.offset_m = fits[k].offset_m;
    r.by_azimuth = r.members;
    std::stable_sort(r.by_azimuth.begin(), r.by_azimuth.end(),
                     [&](Eigen::Index a, Eigen::Index b) { return azimuth_of(points, a) < azimuth_of(points, b); });
    for (const auto i : r.by_azimuth) { r.azimuth.push_back(azimuth_of(points, i)); r.range.push_back(range_of(points, i)); }
  }
  std::stable_sort(rings.begin(), rings.end(), [](const Ring& a, const Ring& b) { return a.elevation_rad > b.elevation_rad; });
  return rings;
}

/// The points of `ring` just before and just after azimuth a (cyclically) and their distances.
struct Bracket {
  std::size_t before = 0, after = 0;
  double to_before = 0.0, to_after = 0.0;  ///< azimuth distances, >= 0
};

Bracket bracket(const Ring& ring, double a) {
  const std::size_t n = ring.azimuth.size();
  const auto at = static_cast<std::size_t>(std::lower_bound(ring.azimuth.begin(), ring.azimuth.end(), a) - ring.azimuth.begin());
  Bracket b;
  b.after = at % n;
  b.before = (at + n - 1) % n;
  b.to_after = azimuth_after(a, ring.azimuth[b.after]);
  b.to_before = azimuth_after(ring.azimuth[b.before], a);
  return b;
}

/// Two ranges of one ring side by side are on one surface when they differ by at most t (relative).
bool same_surface_along_ring(double r0, double r1, double t) { return std::abs(r0 - r1) <= t * std::min(r0, r1); }

/// The ring's range at azimuth a: blended linearly between the neighbours within the window, the
/// nearer one across a depth jump or when only one is in the window; none without a neighbour.
std::optional<double> range_at(const Ring& ring, double a, const RingUpsampleOptions& o) {
  const Bracket b = bracket(ring, a);
  const bool before = b.to_before <= o.azimuth_window_rad, after = b.to_after <= o.azimuth_window_rad;
  if (!before && !after) return std::nullopt;
  const double r0 = ring.range[b.before], r1 = ring.range[b.after];
  if (before && after && b.to_before + b.to_after > 0.0 && same_surface_along_ring(r0, r1, o.depth_tolerance))
    return r0 + (r1 - r0) * b.to_before / (b.to_before + b.to_after);
  return (before && (!after || b.to_before <= b.to_after)) ? r0 : r1;
}

/// The input index of the point of `ring` nearest to azimuth a within the window.
std::optional<Eigen::Index> nearest_in_azimuth(const Ring& ring, double a, double window) {
  const Bracket b = bracket(ring, a);
  if (std::min(b.to_before, b.to_after) > window) return std::nullopt;
  return ring.by_azimuth[b.to_before <= b.to_after ? b.before : b.after];
}

/// The continuity test of the file comment: is the lower ring's range r_l on a surface through
/// the upper point (r_u, z_u) that faces the sensor (between horizontal and vertical, within t)?
bool continuous(double r_u, double z_u, double r_l, const Ring& lower, double t) {
  double r_flat = r_u;
  if (lower.tan_elevation < 0.0 && z_u < lower.offset_m) r_flat = std::min(r_u, (z_u - lower.offset_m) / lower.tan_elevation);
  return r_l >= (1.0 - t) * r_flat && r_l <= (1.0 + t) * r_u;
}

/// (1 - t) a + t b; for t = 1/2 exactly (a + b) / 2, the 2x task's expression.
double lerp(double a, double b, double t) { return t == 0.5 ? 0.5 * (a + b) : (1.0 - t) * a + t * b; }

/// The output id of new ring j (1 .. factor-1) between `upper` and `lower`: u + j (l - u) / factor.
int new_ring_id(const Ring& upper, const Ring& lower, int j, int factor) {
  return upper.out_id + j * (lower.out_id - upper.out_id) / factor;
}

/// New ring j's beam between `upper` and `lower` (t = j / factor of the way down), and the weight w of the lower ring.
struct NewBeam {
  double tan_elevation = 0.0, offset_m = 0.0, weight_lower = 0.5;
};

NewBeam new_beam(const Ring& upper, const Ring& lower, const BeamTable* table, int j, int factor) {
  const double t = static_cast<double>(j) / factor;
  double e = lerp(upper.elevation_rad, lower.elevation_rad, t);
  NewBeam b;
  b.weight_lower = t;
  if (table) {
    const auto& T = table->elevation_rad;
    const auto beam = static_cast<std::size_t>(upper.id + j * (lower.id - upper.id) / factor);
    e += T[beam] - lerp(T[static_cast<std::size_t>(upper.id)], T[static_cast<std::size_t>(lower.id)], t);
    const double span = upper.elevation_rad - lower.elevation_rad;
    if (span > 0.0) b.weight_lower = (upper.elevation_rad - e) / span;
  }
  b.tan_elevation = std::tan(e);
  b.offset_m = lerp(upper.offset_m, lower.offset_m, t);
  return b;
}

void require_beam_ids(const std::vector<Ring>& rings, const BeamTable& table) {
  validate_beam_table(table);
  for (const Ring& r : rings) {
    if (r.out_id != r.id)
      throw std::invalid_argument(fmt::format("{}: with the beam table '{}' the ring ids must be the original beam ids of the "
                                              "full scan (one parity, e.g. 0, 2, 4); got mixed parity (consecutive ids?)",
                                              kFunction, table.name));
    if (r.id >= table.beams())
      throw std::invalid_argument(fmt::format("{}: ring id {} is not a beam of the table '{}' ({} beams)", kFunction, r.id, table.name, table.beams()));
  }
}

/// New points as they are made (appended to the input at the end) and the counts.
struct NewPoints {
  std::vector<Eigen::Vector3f> xyz;
  std::vector<int> ring;
  std::vector<Eigen::Index> source;
  std::vector<double> fraction;
  Eigen::Index interpolated = 0, discontinuities = 0, gaps = 0;

  void add(const Eigen::Vector3f& p, int ring_id, Eigen::Index from, double t) {
    xyz.push_back(p);
    ring.push_back(ring_id);
    source.push_back(from);
    fraction.push_back(t);
  }
};

/// interp's points of new ring j between `upper` and `lower`.
void interpolate_ring(const Cloud& points, const Ring& upper, const Ring& lower, const RingUpsampleOptions& o, int j, NewPoints& out) {
  const NewBeam beam = new_beam(upper, lower, o.beams, j, o.factor);
  const int id = new_ring_id(upper, lower, j, o.factor);
  for (const auto i : upper.members) {
    const double a = azimuth_of(points, i), r_u = range_of(points, i), z_u = points(i, 2);
    const auto r_l = range_at(lower, a, o);
    if (!r_l) { ++out.gaps; continue; }
    double r = r_u;
    if (continuous(r_u, z_u, *r_l, lower, o.depth_tolerance)) {
      r = (1.0 - beam.weight_lower) * r_u + beam.weight_lower * *r_l;
      ++out.interpolated;
    } else {
      ++out.discontinuities;
    }
    out.add(Eigen::Vector3d(r * std::cos(a), r * std::sin(a), beam.offset_m + r * beam.tan_elevation).cast<float>(), id, i,
            static_cast<double>(j) / o.factor);
  }
}

/// midpoint's points of new ring j between `upper` and `lower`: (1 - t) p + t q, t = j / factor.
void midpoint_ring(const Cloud& points, const Ring& upper, const Ring& lower, const RingUpsampleOptions& o, int j, NewPoints& out) {
  const int id = new_ring_id(upper, lower, j, o.factor);
  const double t = static_cast<double>(j) / o.factor;
  for (const auto i : upper.members) {
    const auto q = nearest_in_azimuth(lower, azimuth_of(points, i), o.azimuth_window_rad);
    if (!q) { ++out.gaps; continue; }
    if (!continuous(range_of(points, i), points(i, 2), range_of(points, *q), lower, o.depth_tolerance)) {
      ++out.discontinuities;
      continue;
    }
    const Eigen::RowVector3d mid = t == 0.5 ? Eigen::RowVector3d(0.5 * (points.row(i).cast<double>() + points.row(*q).cast<double>()))
                                            : Eigen::RowVector3d((1.0 - t) * points.row(i).cast<double>() + t * points.row(*q).cast<double>());
    out.add(mid.transpose().cast<float>(), id, i, t);
    ++out.interpolated;
  }
}

}  // namespace

UpsampleMethod parse_upsample_method(std::string_view name) {
  if (name == "duplicate") return UpsampleMethod::duplicate;
  if (name == "interp") return UpsampleMethod::interp;
  if (name == "midpoint") return UpsampleMethod::midpoint;
  throw std::invalid_argument(fmt::format("upsample method: expected duplicate, interp or midpoint, got '{}'", name));
}

std::string_view to_string(UpsampleMethod method) {
  switch (method) {
    case UpsampleMethod::duplicate: return "duplicate";
    case UpsampleMethod::interp: return "interp";
    case UpsampleMethod::midpoint: return "midpoint";
  }
  return "?";
}

RingUpsampling upsample_rings(const Cloud& points, const std::vector<int>& ring, const RingUpsampleOptions& options) {
  validate(points, ring, options);
  const std::vector<Ring> rings = rings_of(points, ring, options.factor);
  if (options.method == UpsampleMethod::interp && options.beams) require_beam_ids(rings, *options.beams);
  std::vector<int> out_id(ring.size());
  for (const Ring& r : rings)
    for (const auto i : r.members) out_id[static_cast<std::size_t>(i)] = r.out_id;
  NewPoints added;
  if (options.method == UpsampleMethod::duplicate) {
    for (int copy = 1; copy < options.factor; ++copy)
      for (Eigen::Index i = 0; i < points.rows(); ++i) added.add(points.row(i).transpose(), out_id[static_cast<std::size_t>(i)], i, 0.0);
  }
  for (std::size_t k = 0; k + 1 < rings.size(); ++k) {
    for (int j = 1; j < options.factor; ++j) {
      if (options.method == UpsampleMethod::interp) interpolate_ring(points, rings[k], rings[k + 1], options, j, added);
      if (options.method == UpsampleMethod::midpoint) midpoint_ring(points, rings[k], rings[k + 1], options, j, added);
    }
  }

  RingUpsampling out;
  const Eigen::Index n = points.rows(), m = static_cast<Eigen::Index>(added.xyz.size());
  out.points.resize(n + m, 3);
  out.points.topRows(n) = points;
  for (Eigen::Index k = 0; k < m; ++k) out.points.row(n + k) = added.xyz[static_cast<std::size_t>(k)].transpose();
  out.ring = std::move(out_id);
  out.ring.insert(out.ring.end(), added.ring.begin(), added.ring.end());
  out.source.resize(static_cast<std::size_t>(n));
  std::iota(out.source.begin(), out.source.end(), Eigen::Index{0});
  out.source.insert(out.source.end(), added.source.begin(), added.source.end());
  out.fraction = std::move(added.fraction);
  out.new_points = m;
  out.interpolated = added.interpolated;
  out.discontinuities = added.discontinuities;
  out.gaps = added.gaps;
  out.kept_rings = static_cast<int>(rings.size());
  return out;
}

}  // namespace pcdist::lidar

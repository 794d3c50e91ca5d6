#include "pcdist/metrics/hausdorff.hpp"

#include <algorithm>
#include <cmath>

#include "directed_hausdorff.hpp"
#include "pcdist/metrics/validation.hpp"

namespace pcdist::metrics {
namespace {

/// Index of the largest nearest-neighbour distance (the first one on ties).
Eigen::Index arg_max(const NearestNeighbors& nn) {
  Eigen::Index best = 0;
  for (Eigen::Index i = 1; i < static_cast<Eigen::Index>(nn.squared_distance.size()); ++i) {
    if (nn.squared_distance[i] > nn.squared_distance[best]) best = i;
  }
  return best;
}

/// Both directed distances from every nearest neighbour (the full search: keep_indices, or a search named).
HausdorffResult from_all_neighbours(const Cloud& x, const Cloud& y, const HausdorffOptions& options) {
  const BidirectionalNeighbors nn = bidirectional_nearest_neighbors(x, y, options.search);
  const Eigen::Index fx = arg_max(nn.x_to_y);
  const Eigen::Index by = arg_max(nn.y_to_x);
  HausdorffResult result;
  result.threads = nn.threads;
  result.forward = std::sqrt(nn.x_to_y.squared_distance[fx]);
  result.backward = std::sqrt(nn.y_to_x.squared_distance[by]);
  result.forward_pair = {static_cast<std::int32_t>(fx), nn.x_to_y.index[fx]};
  result.backward_pair = {nn.y_to_x.index[by], static_cast<std::int32_t>(by)};
  if (options.keep_indices) {
    result.nearest_in_y = nn.x_to_y.index;
    result.nearest_in_x = nn.y_to_x.index;
  }
  return result;
}

/// Both directed distances by the early-break search (directed_hausdorff.hpp).
HausdorffResult early_break(const Cloud& x, const Cloud& y) {
  const EarlyBreakHausdorff h = early_break_hausdorff(x, y);
  HausdorffResult result;
  result.threads = h.threads;
  result.forward = std::sqrt(h.forward.squared);
  result.backward = std::sqrt(h.backward.squared);
  result.forward_pair = {h.forward.from, h.forward.nearest};
  result.backward_pair = {h.backward.nearest, h.backward.from};
  return result;
}

}  // namespace

HausdorffResult hausdorff(const Cloud& x, const Cloud& y, const HausdorffOptions& options) {
  require_valid_pair(x, y, "pcdist::metrics::hausdorff");
  const bool full = options.keep_indices || options.search != NeighborSearch::automatic;
  HausdorffResult result = full ? from_all_neighbours(x, y, options) : early_break(x, y);
  const bool forward_wins = result.forward >= result.backward;
  result.value = forward_wins ? result.forward : result.backward;
  result.x_index = forward_wins ? result.forward_pair[0] : result.backward_pair[0];
  result.y_index = forward_wins ? result.forward_pair[1] : result.backward_pair[1];

  if (options.compute_gradient) {
    // d/dx_a ||x_a - y_b|| = (x_a - y_b) / ||x_a - y_b||, at the attaining pair only.
    result.gradient = CloudGradient::Zero(x.rows(), 3);
    if (result.value > 0.0) {
      for (int k = 0; k < 3; ++k) {
        const double diff = static_cast<double>(x(result.x_index, k)) - static_cast<double>(y(result.y_index, k));
        result.gradient(result.x_index, k) = static_cast<float>(diff / result.value);
      }
    }
  }
  return result;
}

}  // namespace pcdist::metrics

namespace pcdist::metrics {

MetricSpec hausdorff_spec() {
  MetricSpec s;
  s.name = "hd";
  s.title = "Hausdorff distance";
  s.definition = "max(max_x min_y d(x,y), max_y min_x d(x,y)), d Euclidean, m";
  s.evaluator = [](const Cloud& x, const Cloud& y, const MetricOptions&, GradientRequest g) {
    const auto r = hausdorff(x, y, {.compute_gradient = g.x});
    MetricOutput out{.value = r.value, .status = r.status};
    if (g.x) out.gradient_x = r.gradient;
    if (g.y) {
      // the value is d(x_a, y_b) for the attaining pair: d/dy_b = (y_b - x_a) / d, zero elsewhere
      out.gradient_y = CloudGradient::Zero(y.rows(), 3);
      const Eigen::Vector3d d = (y.row(r.y_index) - x.row(r.x_index)).cast<double>().transpose();
      if (d.norm() > 0.0) out.gradient_y.row(r.y_index) = (d / d.norm()).cast<float>().transpose();
    }
    out.params = {{"forward", r.forward}, {"backward", r.backward}};
    return out;
  };
  return s;
}

}  // namespace pcdist::metrics

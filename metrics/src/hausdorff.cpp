#include "pcdist/metrics/hausdorff.hpp"

#include <algorithm>
#include <cmath>

#include "directed_hausdorff.hpp"
#include "pcdist/metrics/validation.hpp"
#include "spec_output.hpp"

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
    result.distances_x_to_y = nn.x_to_y.distance();
    result.distances_y_to_x = nn.y_to_x.distance();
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

  // d/dx_a ||x_a - y_b|| = (x_a - y_b) / ||x_a - y_b|| = -d/dy_b, at the attaining pair only.
  auto unit_at = [&](Eigen::Index rows, Eigen::Index at, double sign) {
    CloudGradient g = CloudGradient::Zero(rows, 3);
    if (result.value > 0.0) {
      for (int k = 0; k < 3; ++k) {
        const double diff = static_cast<double>(x(result.x_index, k)) - static_cast<double>(y(result.y_index, k));
        g(at, k) = static_cast<float>(sign * diff / result.value);
      }
    }
    return g;
  };
  if (options.compute_gradient) result.gradient = unit_at(x.rows(), result.x_index, 1.0);
  if (options.compute_gradient_y) result.gradient_y = unit_at(y.rows(), result.y_index, -1.0);
  return result;
}

}  // namespace pcdist::metrics

namespace pcdist::metrics {

MetricSpec hausdorff_spec() {
  MetricSpec s;
  s.name = "hd";
  s.title = "Hausdorff distance";
  s.definition = "max(max_x min_y d(x,y), max_y min_x d(x,y)), d Euclidean, m";
  s.evaluator = [](const Cloud& x, const Cloud& y, const MetricOptions&, EvaluationRequest request) {
    auto r = hausdorff(x, y, {.compute_gradient = request.gradient_x, .compute_gradient_y = request.gradient_y,
                              .keep_indices = request.details});
    MetricOutput out = detail::spec_output(r, {{"forward", r.forward}, {"backward", r.backward}});
    if (request.details) {
      out.details.scalars = {{"x_index", std::int64_t{r.x_index}}, {"y_index", std::int64_t{r.y_index}}};
      out.details.indices = {{"nearest_in_y", std::move(r.nearest_in_y)}, {"nearest_in_x", std::move(r.nearest_in_x)}};
      out.details.vectors = {{"distances_x_to_y", std::move(r.distances_x_to_y)},
                             {"distances_y_to_x", std::move(r.distances_y_to_x)}};
    }
    return out;
  };
  return s;
}

}  // namespace pcdist::metrics

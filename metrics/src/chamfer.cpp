#include "pcdist/metrics/chamfer.hpp"

#include <cmath>

#include "pcdist/metrics/validation.hpp"
#include "spec_output.hpp"

namespace pcdist::metrics {
namespace {

/// mean over query points of d^2 (squared) or d; summed serially so the thread count cannot matter.
double directed_mean(const NearestNeighbors& nn, bool squared) {
  double sum = 0.0;
  for (double d2 : nn.squared_distance) sum += squared ? d2 : std::sqrt(d2);
  return sum / static_cast<double>(nn.squared_distance.size());
}

/// sum over query points of weight * (d^2 or d), the weights summing to 1; serial like directed_mean.
double directed_weighted_mean(const NearestNeighbors& nn, bool squared, const std::vector<double>& weights) {
  double sum = 0.0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    const double d2 = nn.squared_distance[i];
    sum += weights[i] * (squared ? d2 : std::sqrt(d2));
  }
  return sum;
}

/// Adds weight * d(d^q)/dp of the pair (p = x_i, y_j) to row i: q = 2 -> 2 (x - y); q = 1 -> (x - y) / d.
void add_pair_gradient(CloudGradient& grad, const Cloud& x, Eigen::Index i, const Cloud& y, Eigen::Index j,
                       double squared_distance, bool squared, double weight) {
  double scale = 2.0 * weight;
  if (!squared) {
    if (squared_distance == 0.0) return;  // subgradient 0 at coincident points
    scale = weight / std::sqrt(squared_distance);
  }
  for (int k = 0; k < 3; ++k) {
    const double diff = static_cast<double>(x(i, k)) - static_cast<double>(y(j, k));
    grad(i, k) = static_cast<float>(grad(i, k) + scale * diff);
  }
}

}  // namespace

ChamferResult chamfer(const Cloud& x, const Cloud& y, const ChamferOptions& options) {
  require_valid_pair(x, y, "pcdist::metrics::chamfer");
  require_weight_counts(options.x_weights, options.y_weights, x, y, "pcdist::metrics::chamfer");
  const BidirectionalNeighbors nn = bidirectional_nearest_neighbors(x, y, options.search);

  ChamferResult result;
  result.forward = options.x_weights.empty() ? directed_mean(nn.x_to_y, options.squared)
                                             : directed_weighted_mean(nn.x_to_y, options.squared, options.x_weights);
  result.backward = options.y_weights.empty() ? directed_mean(nn.y_to_x, options.squared)
                                              : directed_weighted_mean(nn.y_to_x, options.squared, options.y_weights);
  result.value = result.forward + result.backward;
  result.threads = nn.threads;

  // d/dp of both means, p a point of `a` (X for gradient, Y for gradient_y): its own nearest in `b`
  // (nn_ab, weight 1/#a or a_i) and every point of `b` whose nearest it is (nn_ba, weight 1/#b or b_j).
  auto gradient_of = [&](const Cloud& a, const Cloud& b, const NearestNeighbors& nn_ab, const NearestNeighbors& nn_ba,
                         const std::vector<double>& weights_a, const std::vector<double>& weights_b) {
    CloudGradient g = CloudGradient::Zero(a.rows(), 3);
    const double wa = 1.0 / static_cast<double>(a.rows());
    const double wb = 1.0 / static_cast<double>(b.rows());
    if (weights_a.empty()) {
      for (Eigen::Index i = 0; i < a.rows(); ++i)
        add_pair_gradient(g, a, i, b, nn_ab.index[i], nn_ab.squared_distance[i], options.squared, wa);
    } else {
      for (Eigen::Index i = 0; i < a.rows(); ++i)
        add_pair_gradient(g, a, i, b, nn_ab.index[i], nn_ab.squared_distance[i], options.squared, weights_a[i]);
    }
    if (weights_b.empty()) {
      for (Eigen::Index j = 0; j < b.rows(); ++j)
        add_pair_gradient(g, a, nn_ba.index[j], b, j, nn_ba.squared_distance[j], options.squared, wb);
    } else {
      for (Eigen::Index j = 0; j < b.rows(); ++j)
        add_pair_gradient(g, a, nn_ba.index[j], b, j, nn_ba.squared_distance[j], options.squared, weights_b[j]);
    }
    return g;
  };
  if (options.compute_gradient)
    result.gradient = gradient_of(x, y, nn.x_to_y, nn.y_to_x, options.x_weights, options.y_weights);
  if (options.compute_gradient_y)
    result.gradient_y = gradient_of(y, x, nn.y_to_x, nn.x_to_y, options.y_weights, options.x_weights);
  if (options.keep_indices) {
    result.nearest_in_y = nn.x_to_y.index;
    result.nearest_in_x = nn.y_to_x.index;
    result.distances_x_to_y = nn.x_to_y.distance();
    result.distances_y_to_x = nn.y_to_x.distance();
  }
  return result;
}

}  // namespace pcdist::metrics

namespace pcdist::metrics {

MetricSpec chamfer_spec() {
  MetricSpec s;
  s.name = "cd";
  s.title = "Chamfer distance";
  s.definition = "mean_x min_y d(x,y)^q + mean_y min_x d(x,y)^q, q = 2 (squared) or 1";
  s.weights = WeightSupport::general;
  s.options = {{.name = "squared", .cli_flag = "squared", .type = OptionType::boolean, .default_value = true,
                .help = "true: squared distances (PyTorch3D, PU-GAN), m^2; false: plain distances, m"}};
  s.evaluator = [](const Cloud& x, const Cloud& y, const MetricOptions& o, EvaluationRequest request) {
    const bool squared = o.boolean("squared");
    auto r = chamfer(x, y, {.squared = squared, .compute_gradient = request.gradient_x,
                            .compute_gradient_y = request.gradient_y, .keep_indices = request.details,
                            .x_weights = o.weights().x, .y_weights = o.weights().y});
    MetricOutput out = detail::spec_output(r, {{"squared", squared}, {"forward", r.forward}, {"backward", r.backward}});
    if (request.details) {
      out.details.indices = {{"nearest_in_y", std::move(r.nearest_in_y)}, {"nearest_in_x", std::move(r.nearest_in_x)}};
      out.details.vectors = {{"distances_x_to_y", std::move(r.distances_x_to_y)},
                             {"distances_y_to_x", std::move(r.distances_y_to_x)}};
    }
    return out;
  };
  return s;
}

}  // namespace pcdist::metrics

#include "pcdist/metrics/chamfer.hpp"

#include <cmath>

#include "pcdist/metrics/validation.hpp"

namespace pcdist::metrics {
namespace {

/// mean over query points of d^2 (squared) or d; summed serially so the thread count cannot matter.
double directed_mean(const NearestNeighbors& nn, bool squared) {
  double sum = 0.0;
  for (double d2 : nn.squared_distance) sum += squared ? d2 : std::sqrt(d2);
  return sum / static_cast<double>(nn.squared_distance.size());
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
  const BidirectionalNeighbors nn = bidirectional_nearest_neighbors(x, y, options.search);

  ChamferResult result;
  result.forward = directed_mean(nn.x_to_y, options.squared);
  result.backward = directed_mean(nn.y_to_x, options.squared);
  result.value = result.forward + result.backward;
  result.threads = nn.threads;

  if (options.compute_gradient) {
    result.gradient = CloudGradient::Zero(x.rows(), 3);
    const double wx = 1.0 / static_cast<double>(x.rows());
    const double wy = 1.0 / static_cast<double>(y.rows());
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      add_pair_gradient(result.gradient, x, i, y, nn.x_to_y.index[i], nn.x_to_y.squared_distance[i],
                        options.squared, wx);
    }
    for (Eigen::Index j = 0; j < y.rows(); ++j) {
      add_pair_gradient(result.gradient, x, nn.y_to_x.index[j], y, j, nn.y_to_x.squared_distance[j],
                        options.squared, wy);
    }
  }
  if (options.keep_indices) {
    result.nearest_in_y = nn.x_to_y.index;
    result.nearest_in_x = nn.y_to_x.index;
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
  s.options = {{.name = "squared", .cli_flag = "squared", .type = OptionType::boolean, .default_value = true,
                .help = "true: squared distances (PyTorch3D, PU-GAN), m^2; false: plain distances, m"}};
  s.evaluator = [](const Cloud& x, const Cloud& y, const MetricOptions& o, GradientRequest g) {
    const bool squared = o.boolean("squared");
    const auto r = chamfer(x, y, {.squared = squared, .compute_gradient = g.x, .keep_indices = g.y});
    MetricOutput out{.value = r.value, .status = r.status};
    if (g.x) out.gradient_x = r.gradient;
    if (g.y) {
      // d/dy_j of both means: the x whose nearest is y_j (forward term) and y_j's own nearest x (backward term).
      const double nx = static_cast<double>(x.rows()), ny = static_cast<double>(y.rows());
      Eigen::MatrixXd gy = Eigen::MatrixXd::Zero(y.rows(), 3);
      auto add = [&](Eigen::Index j, Eigen::Index i, double weight) {
        const Eigen::Vector3d d = (y.row(j) - x.row(i)).cast<double>().transpose();
        const double n = d.norm();
        const double scale = squared ? 2.0 : (n > 0.0 ? 1.0 / n : 0.0);
        gy.row(j) += weight * scale * d.transpose();
      };
      for (Eigen::Index i = 0; i < x.rows(); ++i) add(r.nearest_in_y[static_cast<std::size_t>(i)], i, 1.0 / nx);
      for (Eigen::Index j = 0; j < y.rows(); ++j) add(j, r.nearest_in_x[static_cast<std::size_t>(j)], 1.0 / ny);
      out.gradient_y = gy.cast<float>();
    }
    out.params = {{"squared", squared}, {"forward", r.forward}, {"backward", r.backward}};
    return out;
  };
  return s;
}

}  // namespace pcdist::metrics

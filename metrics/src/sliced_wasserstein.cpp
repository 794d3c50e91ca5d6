#include "pcdist/metrics/sliced_wasserstein.hpp"

#include <algorithm>
#include <cmath>
#include <vector>
#include <stdexcept>

#include <fmt/format.h>

#include "parallel_policy.hpp"
#include "pcdist/metrics/validation.hpp"
#include "slicing.hpp"
#include "spec_output.hpp"

namespace pcdist::metrics {
namespace {

constexpr std::string_view kFunction = "pcdist::metrics::sliced_wasserstein";

/// W_p^p between the uniform empirical measures of two sorted projections, integrating
/// |F_X^-1(t) - F_Y^-1(t)|^p over t in [0, 1] segment by segment. Quantile breakpoints are i/n
/// and j/m, compared exactly in integers (i m vs j n). With GX (GY), coef_x (coef_y) receives
/// d W_p^p / d x_k for every point k of X (d / d y_k for Y), input order; the flags are template
/// parameters so that the value-only loop carries no test for them.
template <bool GX, bool GY>
double wasserstein_1d(const detail::SortedProjection& px, const detail::SortedProjection& py, int p, double* coef_x,
                      double* coef_y) {
  const auto n = static_cast<std::int64_t>(px.order.size());
  const auto m = static_cast<std::int64_t>(py.order.size());
  // d |diff|^p / d diff times the segment length; diff = x - y, so d / d y is its negative
  auto derivative = [p](double diff, double len) { return p == 1 ? len * ((diff > 0.0) - (diff < 0.0)) : 2.0 * len * diff; };
  double cost = 0.0;
  if (n == m) {
    const double w = 1.0 / static_cast<double>(n);
    for (std::int64_t r = 0; r < n; ++r) {
      const double diff = px.sorted(r) - py.sorted(r);
      cost += p == 1 ? std::abs(diff) : diff * diff;
      if constexpr (GX) coef_x[px.order[r]] = derivative(diff, w);
      if constexpr (GY) coef_y[py.order[r]] = -derivative(diff, w);
    }
    return cost * w;
  }
  const double unit = 1.0 / (static_cast<double>(n) * static_cast<double>(m));
  std::int64_t i = 0, j = 0, t = 0;  // t: position in [0, n m]
  while (i < n && j < m) {
    const std::int64_t next_x = (i + 1) * m, next_y = (j + 1) * n;
    const std::int64_t end = std::min(next_x, next_y);
    const double len = static_cast<double>(end - t) * unit;
    const double diff = px.sorted(i) - py.sorted(j);
    cost += (p == 1 ? std::abs(diff) : diff * diff) * len;
    if constexpr (GX) coef_x[px.order[i]] += derivative(diff, len);
    if constexpr (GY) coef_y[py.order[j]] -= derivative(diff, len);
    t = end;
    if (next_x == end) ++i;
    if (next_y == end) ++j;
  }
  return cost;
}

/// wasserstein_1d between the weighted measures sum_i a_i delta_{x_i}, sum_j b_j delta_{y_j} (a, b in
/// input order, each summing to 1): the segments end at the merged cumulative weights of the sorted
/// projections; the last breakpoint of each side is 1 exactly, so both walks end together. Zero
/// weights give empty segments (no cost, no gradient).
double weighted_wasserstein_1d(const detail::SortedProjection& px, const detail::SortedProjection& py, int p,
                               const std::vector<double>& a, const std::vector<double>& b, double* coef_x,
                               double* coef_y) {
  const std::size_t n = px.order.size(), m = py.order.size();
  auto derivative = [p](double diff, double len) { return p == 1 ? len * ((diff > 0.0) - (diff < 0.0)) : 2.0 * len * diff; };
  double cost = 0.0, t = 0.0, next_x = a[px.order[0]], next_y = b[py.order[0]];
  std::size_t i = 0, j = 0;
  while (i < n && j < m) {
    if (i + 1 == n) next_x = 1.0;
    if (j + 1 == m) next_y = 1.0;
    const double end = std::min(next_x, next_y);
    const double len = end - t;
    if (len > 0.0) {
      const double diff = px.sorted(i) - py.sorted(j);
      cost += (p == 1 ? std::abs(diff) : diff * diff) * len;
      if (coef_x != nullptr) coef_x[px.order[i]] += derivative(diff, len);
      if (coef_y != nullptr) coef_y[py.order[j]] -= derivative(diff, len);
      t = end;
    }
    const bool step_x = next_x == end, step_y = next_y == end;
    if (step_x && ++i < n) next_x += a[px.order[i]];
    if (step_y && ++j < m) next_y += b[py.order[j]];
  }
  return cost;
}

std::vector<double> uniform_weights(Eigen::Index rows) {
  return std::vector<double>(static_cast<std::size_t>(rows), 1.0 / static_cast<double>(rows));
}

/// wasserstein_1d for the coefficient blocks given (null: not asked for).
double wasserstein_1d(const detail::SortedProjection& px, const detail::SortedProjection& py, int p, double* coef_x,
                      double* coef_y) {
  if (coef_x && coef_y) return wasserstein_1d<true, true>(px, py, p, coef_x, coef_y);
  if (coef_x) return wasserstein_1d<true, false>(px, py, p, coef_x, coef_y);
  if (coef_y) return wasserstein_1d<false, true>(px, py, p, coef_x, coef_y);
  return wasserstein_1d<false, false>(px, py, p, coef_x, coef_y);
}

}  // namespace

SlicedWassersteinResult sliced_wasserstein(const Cloud& x, const Cloud& y, const SlicedWassersteinOptions& options) {
  require_valid_pair(x, y, kFunction);
  require_weight_counts(options.x_weights, options.y_weights, x, y, kFunction);
  if (options.p != 1 && options.p != 2) {
    throw std::invalid_argument(fmt::format("{}: p must be 1 or 2, got {}", kFunction, options.p));
  }
  const bool any_gradient = options.compute_gradient || options.compute_gradient_y;
  detail::DirectionChunks chunks(options.directions, options.projections, options.seed, kFunction,
                                 any_gradient ? detail::DirectionChunks::kGradientChunk
                                              : detail::DirectionChunks::kValueChunk);
  const int L = chunks.total();

  struct Workspace {
    detail::SortedProjection px, py;
    std::vector<std::uint64_t> sort_buffer;  // shared by px and py
  };
  const bool parallel = parallel::kSlicedMinProjectedPoints <= static_cast<double>(L) * static_cast<double>(x.rows() + y.rows());
  const detail::SlicedGradients gradients{.x_rows = options.compute_gradient ? x.rows() : 0,
                                          .y_rows = options.compute_gradient_y ? y.rows() : 0};
  const bool weighted = !options.x_weights.empty() || !options.y_weights.empty();
  const detail::SlicedSum s = weighted
      ? detail::sum_over_directions<Workspace>(
            chunks, gradients, parallel, options.progress,
            [&, a = options.x_weights.empty() ? uniform_weights(x.rows()) : options.x_weights,
             b = options.y_weights.empty() ? uniform_weights(y.rows()) : options.y_weights](
                Workspace& w, const double* theta, double* coef_x, double* coef_y) {
              w.px.compute(x, theta, w.sort_buffer);
              w.py.compute(y, theta, w.sort_buffer);
              return weighted_wasserstein_1d(w.px, w.py, options.p, a, b, coef_x, coef_y);
            })
      : detail::sum_over_directions<Workspace>(
            chunks, gradients, parallel, options.progress,
            [&](Workspace& w, const double* theta, double* coef_x, double* coef_y) {
              w.px.compute(x, theta, w.sort_buffer);
              w.py.compute(y, theta, w.sort_buffer);
              return wasserstein_1d(w.px, w.py, options.p, coef_x, coef_y);
            });
  const double mean = s.sum / L;

  SlicedWassersteinResult result;
  result.iterations = L;
  result.threads = s.threads;
  result.value = options.p == 1 ? mean : std::sqrt(mean);
  // p = 1: d (1/L) sum_l W_1 ;  p = 2: d sqrt(S) = dS / (2 sqrt(S)), 0 at S = 0.
  double scale = 1.0 / L;
  if (options.p == 2) scale = result.value > 0.0 ? scale / (2.0 * result.value) : 0.0;
  if (options.compute_gradient) result.gradient = (s.gradient * scale).cast<float>();
  if (options.compute_gradient_y) result.gradient_y = (s.gradient_y * scale).cast<float>();
  return result;
}

}  // namespace pcdist::metrics

namespace pcdist::metrics {

MetricSpec sliced_wasserstein_spec() {
  MetricSpec s;
  s.name = "swd";
  s.title = "Sliced Wasserstein distance";
  s.definition = "p = 1: (1/L) sum_l W_1(theta_l#X, theta_l#Y); p = 2: ((1/L) sum_l W_2^2)^(1/2); m";
  s.weights = WeightSupport::general;
  s.options = {detail::projections_option(),
               {.name = "p", .cli_flag = "p", .type = OptionType::integer, .default_value = std::int64_t{1},
                .help = "exponent: 1 (the paper's loss) or 2", .choices = {"1", "2"}},
               detail::seed_option()};
  s.evaluator = [](const Cloud& x, const Cloud& y, const MetricOptions& o, EvaluationRequest request) {
    const SlicedWassersteinOptions so{.projections = static_cast<int>(o.integer("projections")),
                                      .p = static_cast<int>(o.integer("p")),
                                      .seed = static_cast<std::uint64_t>(o.integer("seed")),
                                      .compute_gradient = request.gradient_x,
                                      .compute_gradient_y = request.gradient_y,
                                      .progress = o.progress(),
                                      .x_weights = o.weights().x,
                                      .y_weights = o.weights().y};
    auto r = sliced_wasserstein(x, y, so);
    MetricOutput out = detail::spec_output(r, {{"projections", std::int64_t{so.projections}}, {"p", std::int64_t{so.p}},
                                               {"seed", static_cast<std::int64_t>(so.seed)}});
    if (request.details) out.details.matrices = {{"directions", random_directions(so.projections, so.seed)}};
    return out;
  };
  return s;
}

}  // namespace pcdist::metrics

#include "pcdist/metrics/sliced_gromov_wasserstein.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "parallel_policy.hpp"
#include "pcdist/metrics/validation.hpp"
#include "slicing.hpp"
#include "spec_output.hpp"

namespace pcdist::metrics {
namespace {

constexpr std::string_view kFunction = "pcdist::metrics::sliced_gromov_wasserstein";

/// Power sums of two paired sequences u_r, v_r (r = rank), enough for the 1D GW cost in O(n).
struct PairedSums {
  double n = 0, su = 0, sv = 0, suu = 0, svv = 0, suv = 0, suuv = 0, suvv = 0, suuvv = 0;
  double su3 = 0, sv3 = 0, su4 = 0, sv4 = 0;
};

/// sum_{i,k} (a_i - a_k)^2 (b_i - b_k)^2 = 2n S(a^2 b^2) - 4 S(a^2 b) S(b) - 4 S(a b^2) S(a)
///                                         + 2 S(a^2) S(b^2) + 4 S(a b)^2.
/// One formula for all three terms of C, so C(u, u) is exactly 0.
double cross(double n, double sa, double sb, double saa, double sbb, double sab, double saab, double sabb,
             double saabb) {
  return 2.0 * n * saabb - 4.0 * saab * sb - 4.0 * sabb * sa + 2.0 * saa * sbb + 4.0 * sab * sab;
}

/// n^2 C(u, v) = sum (a - b)^2 with a = (u_i - u_k)^2, b = (v_i - v_k)^2:  sum a^2 + sum b^2 - 2 sum a b.
double gw_cost_times_n2(const PairedSums& s) {
  const double aa = cross(s.n, s.su, s.su, s.suu, s.suu, s.suu, s.su3, s.su3, s.su4);
  const double bb = cross(s.n, s.sv, s.sv, s.svv, s.svv, s.svv, s.sv3, s.sv3, s.sv4);
  const double ab = cross(s.n, s.su, s.sv, s.suu, s.svv, s.suv, s.suuv, s.suvv, s.suuvv);
  return std::max(0.0, aa + bb - 2.0 * ab);
}

/// u: centred sorted projection of X; v: centred projection of Y in the order it is paired with u.
PairedSums paired_sums(const std::vector<double>& u, const std::vector<double>& v) {
  PairedSums s;
  s.n = static_cast<double>(u.size());
  for (std::size_t r = 0; r < u.size(); ++r) {
    const double a = u[r], b = v[r], aa = a * a, bb = b * b;
    s.su += a;
    s.sv += b;
    s.suu += aa;
    s.svv += bb;
    s.suv += a * b;
    s.suuv += aa * b;
    s.suvv += a * bb;
    s.suuvv += aa * bb;
    s.su3 += aa * a;
    s.sv3 += bb * b;
    s.su4 += aa * aa;
    s.sv4 += bb * bb;
  }
  return s;
}

/// d C / d u_r = (8 / n^2) sum_k [ (u_r - u_k)^3 - (v_r - v_k)^2 (u_r - u_k) ], in O(1) per r:
/// sum_k (u - u_k)^3 = n u^3 - 3 u^2 S(u) + 3 u S(u^2) - S(u^3);
/// sum_k (v - v_k)^2 (u - u_k) = n v^2 u - v^2 S(u) - 2 u v S(v) + 2 v S(u v) + u S(v^2) - S(u v^2).
double gw_cost_derivative(const PairedSums& s, double u, double v) {
  const double cubic = s.n * u * u * u - 3.0 * u * u * s.su + 3.0 * u * s.suu - s.su3;
  const double mixed = s.n * v * v * u - v * v * s.su - 2.0 * u * v * s.sv + 2.0 * v * s.suv + u * s.svv - s.suvv;
  return 8.0 / (s.n * s.n) * (cubic - mixed);
}

/// The sums of (v, u): C is symmetric in u and v, so d C / d v_r = gw_cost_derivative(swapped(s), v_r, u_r).
PairedSums swapped(const PairedSums& s) {
  PairedSums t = s;
  std::swap(t.su, t.sv);
  std::swap(t.suu, t.svv);
  std::swap(t.suuv, t.suvv);
  std::swap(t.su3, t.sv3);
  std::swap(t.su4, t.sv4);
  return t;
}

}  // namespace

SlicedGromovWassersteinResult sliced_gromov_wasserstein(const Cloud& x, const Cloud& y,
                                                        const SlicedGromovWassersteinOptions& options) {
  require_equal_size_pair(x, y, kFunction);
  const bool any_gradient = options.compute_gradient || options.compute_gradient_y;
  detail::DirectionChunks chunks(options.directions, options.projections, options.seed, kFunction,
                                 any_gradient ? detail::DirectionChunks::kGradientChunk
                                              : detail::DirectionChunks::kValueChunk);
  const int L = chunks.total();
  const auto n = static_cast<std::size_t>(x.rows());

  struct Workspace {
    detail::SortedProjection px, py;
    std::vector<std::uint64_t> sort_buffer;  // shared by px and py
    std::vector<double> u, v, v_reversed;
  };
  const bool parallel = parallel::kSlicedMinProjectedPoints <= static_cast<double>(L) * static_cast<double>(x.rows() + y.rows());
  const detail::SlicedGradients gradients{.x_rows = options.compute_gradient ? x.rows() : 0,
                                          .y_rows = options.compute_gradient_y ? y.rows() : 0};
  const detail::SlicedSum s = detail::sum_over_directions<Workspace>(
      chunks, gradients, parallel, options.progress,
      [&](Workspace& w, const double* theta, double* coef_x, double* coef_y) {
        w.px.compute(x, theta, w.sort_buffer);
        w.py.compute(y, theta, w.sort_buffer);
        w.u.resize(n);
        w.v.resize(n);
        w.v_reversed.resize(n);
        // centring: C is translation invariant and the power sums lose less precision
        double mu = 0.0, mv = 0.0;
        for (std::size_t r = 0; r < n; ++r) {
          mu += w.px.value[r];
          mv += w.py.value[r];
        }
        mu /= static_cast<double>(n);
        mv /= static_cast<double>(n);
        for (std::size_t r = 0; r < n; ++r) {
          w.u[r] = w.px.sorted(r) - mu;
          w.v[r] = w.py.sorted(r) - mv;
          w.v_reversed[n - 1 - r] = w.v[r];
        }
        const PairedSums same = paired_sums(w.u, w.v);
        const PairedSums flipped = paired_sums(w.u, w.v_reversed);
        const double n2 = static_cast<double>(n) * static_cast<double>(n);
        const double c_same = gw_cost_times_n2(same) / n2;
        const double c_flipped = gw_cost_times_n2(flipped) / n2;
        const bool use_same = c_same <= c_flipped;
        const PairedSums& chosen = use_same ? same : flipped;
        const std::vector<double>& partner = use_same ? w.v : w.v_reversed;
        if (coef_x) {
          for (std::size_t r = 0; r < n; ++r) coef_x[w.px.order[r]] = gw_cost_derivative(chosen, w.u[r], partner[r]);
        }
        if (coef_y) {
          // partner[r] is the projection of the point of Y at rank r (same) or n - 1 - r (flipped)
          const PairedSums other = swapped(chosen);
          for (std::size_t r = 0; r < n; ++r) {
            const std::size_t rank = use_same ? r : n - 1 - r;
            coef_y[w.py.order[rank]] = gw_cost_derivative(other, partner[r], w.u[r]);
          }
        }
        return use_same ? c_same : c_flipped;
      });

  SlicedGromovWassersteinResult result;
  result.iterations = L;
  result.threads = s.threads;
  result.value = s.sum / L;
  if (options.compute_gradient) result.gradient = (s.gradient / L).cast<float>();
  if (options.compute_gradient_y) result.gradient_y = (s.gradient_y / L).cast<float>();
  return result;
}

}  // namespace pcdist::metrics

namespace pcdist::metrics {

MetricSpec sliced_gromov_wasserstein_spec() {
  MetricSpec s;
  s.name = "sgw";
  s.title = "Sliced Gromov-Wasserstein discrepancy";
  s.definition = "(1/L) sum_l min over identity / anti-identity matchings of the 1D GW cost, m^4";
  s.equal_sizes = true;
  s.options = {detail::projections_option(), detail::seed_option()};
  s.evaluator = [](const Cloud& x, const Cloud& y, const MetricOptions& o, EvaluationRequest request) {
    const SlicedGromovWassersteinOptions so{.projections = static_cast<int>(o.integer("projections")),
                                            .seed = static_cast<std::uint64_t>(o.integer("seed")),
                                            .compute_gradient = request.gradient_x,
                                            .compute_gradient_y = request.gradient_y,
                                            .progress = o.progress()};
    auto r = sliced_gromov_wasserstein(x, y, so);
    MetricOutput out =
        detail::spec_output(r, {{"projections", std::int64_t{so.projections}}, {"seed", static_cast<std::int64_t>(so.seed)}});
    if (request.details) out.details.matrices = {{"directions", random_directions(so.projections, so.seed)}};
    return out;
  };
  return s;
}

}  // namespace pcdist::metrics

#include "pcdist/metrics/emd_exact.hpp"

#include "pcdist/metrics/auction_emd.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "assignment_common.hpp"
#include "pcdist/metrics/validation.hpp"
#include "soa_cloud.hpp"
#include "spec_output.hpp"

// Jonker-Volgenant (LAPJV, Computing 1987) for the dense n x n assignment problem, minimisation, costs
// computed on the fly in double: column reduction with reduction transfer, then a shortest augmenting path (Dijkstra on reduced costs c_ij - v_j, with the
// column potentials v updated after each path) for every row still free. Optimal because the final
// potentials are dual feasible and tight on the assignment. O(n^3) worst case, O(n) extra memory.
// JV's augmenting row reduction is left out on purpose: on these near-tied geometric costs it runs
// long price wars (10x slower at n = 1024 than going straight to the shortest paths).
// Warm start (default): instead of the column reduction, the column potentials start at minus the
// auction's final prices (eps-optimal duals, AuctionEmdOptions::keep_prices) and each row takes its
// cheapest column if free. The optimum does not depend on the start; the paths get short. Measured
// (pcdist distance --metric emd_exact, 2 cores): KITTI patch 4096 points 30.7 s -> 1.35 s, uniform
// 4096 2.5 s -> 0.25 s, KITTI 1024 0.79 s -> 0.055 s, auction included.

namespace pcdist::metrics {
namespace {

constexpr std::string_view kName = "pcdist::metrics::emd_exact";

/// Centred double copy of both clouds with costs on the fly.
template <bool Squared>
class Costs {
 public:
  Costs(const Cloud& x, const Cloud& y) : n_(static_cast<std::int32_t>(x.rows())) {
    double centre[3] = {0.0, 0.0, 0.0};
    for (int k = 0; k < 3; ++k) {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (Eigen::Index i = 0; i < x.rows(); ++i) {
        lo = std::min({lo, static_cast<double>(x(i, k)), static_cast<double>(y(i, k))});
        hi = std::max({hi, static_cast<double>(x(i, k)), static_cast<double>(y(i, k))});
      }
      centre[k] = 0.5 * (lo + hi);
    }
    x_ = detail::SoaCloud<double>(x, centre);
    y_ = detail::SoaCloud<double>(y, centre);
  }
  double operator()(std::int32_t i, std::int32_t j) const {
    const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
    const double dx = x_.x[a] - y_.x[b], dy = x_.y[a] - y_.y[b], dz = x_.z[a] - y_.z[b];
    const double d2 = dx * dx + dy * dy + dz * dz;
    return Squared ? d2 : std::sqrt(d2);
  }
  /// out[j] = c(i, j) - v[j] for all j (vectorisable).
  void reduced_row(std::int32_t i, const double* v, double* out) const {
    const auto a = static_cast<std::size_t>(i);
    const double qx = x_.x[a], qy = x_.y[a], qz = x_.z[a];
    const double* __restrict bx = y_.x.data();
    const double* __restrict by = y_.y.data();
    const double* __restrict bz = y_.z.data();
    for (std::int32_t j = 0; j < n_; ++j) {
      const double dx = qx - bx[j], dy = qy - by[j], dz = qz - bz[j];
      const double d2 = dx * dx + dy * dy + dz * dz;
      out[j] = (Squared ? d2 : std::sqrt(d2)) - v[j];
    }
  }
  std::int32_t size() const { return n_; }

 private:
  std::int32_t n_;
  detail::SoaCloud<double> x_, y_;  // centred
};

template <bool Squared>
class Lapjv {
 public:
  explicit Lapjv(const Costs<Squared>& c)
      : c_(c), n_(c.size()), x_(static_cast<std::size_t>(n_), -1), y_(static_cast<std::size_t>(n_), -1),
        v_(static_cast<std::size_t>(n_), 0.0), row_(static_cast<std::size_t>(n_)) {}

  /// Solves from JV's column reduction, or from column potentials v0 when given (any v0 is valid:
  /// optimality comes from the augmentations; near-optimal v0 only makes the paths short).
  std::vector<std::int32_t> solve(int& paths, const std::vector<double>* v0) {
    std::vector<std::int32_t> free_rows = v0 != nullptr ? start_from(*v0) : column_reduction();
    paths = 0;
    std::vector<std::int32_t> pred(static_cast<std::size_t>(n_));
    std::vector<std::int32_t> cols(static_cast<std::size_t>(n_));
    std::vector<double> d(static_cast<std::size_t>(n_));
    for (const std::int32_t free_i : free_rows) {
      std::int32_t j = shortest_path(free_i, pred, cols, d);
      ++paths;
      std::int32_t i = -1;
      while (i != free_i) {  // augment along the path
        i = pred[static_cast<std::size_t>(j)];
        y_[static_cast<std::size_t>(j)] = i;
        std::swap(j, x_[static_cast<std::size_t>(i)]);
      }
    }
    return x_;
  }

 private:
  /// v = v0; each row to its cheapest column argmin_j c_ij - v_j if that column is still free (the row
  /// is then tight, as the augmentations require); returns the rows left free.
  std::vector<std::int32_t> start_from(const std::vector<double>& v0) {
    v_ = v0;
    std::vector<std::int32_t> free_rows;
    for (std::int32_t i = 0; i < n_; ++i) {
      c_.reduced_row(i, v_.data(), row_.data());
      const auto j = static_cast<std::size_t>(std::min_element(row_.begin(), row_.end()) - row_.begin());
      if (y_[j] < 0) {
        y_[j] = i;
        x_[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(j);
      } else {
        free_rows.push_back(i);
      }
    }
    return free_rows;
  }

  /// v_j = min_i c_ij, each column to its argmin row if that row is still free; then reduction transfer.
  std::vector<std::int32_t> column_reduction() {
    const auto n = static_cast<std::size_t>(n_);
    std::fill(v_.begin(), v_.end(), std::numeric_limits<double>::infinity());
    std::vector<std::int32_t> argmin(n, 0);
    std::vector<double> zero(n, 0.0);
    for (std::int32_t i = 0; i < n_; ++i) {
      c_.reduced_row(i, zero.data(), row_.data());
      for (std::size_t j = 0; j < n; ++j) {
        if (row_[j] < v_[j]) {
          v_[j] = row_[j];
          argmin[j] = i;
        }
      }
    }
    std::vector<char> unique(n, 1);
    for (std::size_t j = n; j-- > 0;) {
      const auto i = static_cast<std::size_t>(argmin[j]);
      if (x_[i] < 0) {
        x_[i] = static_cast<std::int32_t>(j);
        y_[j] = static_cast<std::int32_t>(i);
      } else {
        unique[i] = 0;
      }
    }
    std::vector<std::int32_t> free_rows;
    for (std::int32_t i = 0; i < n_; ++i) {
      const auto u = static_cast<std::size_t>(i);
      if (x_[u] < 0) {
        free_rows.push_back(i);
      } else if (unique[u]) {  // reduction transfer: v_j -= min_{k != j} (c_ik - v_k)
        const auto j = static_cast<std::size_t>(x_[u]);
        c_.reduced_row(i, v_.data(), row_.data());
        double m = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < n; ++k) {
          if (k != j) m = std::min(m, row_[k]);
        }
        if (m < std::numeric_limits<double>::infinity()) v_[j] -= m;
      }
    }
    return free_rows;
  }

  /// Dijkstra from free row `start` over reduced costs; returns a free column, fills pred, updates v.
  std::int32_t shortest_path(std::int32_t start, std::vector<std::int32_t>& pred, std::vector<std::int32_t>& cols,
                             std::vector<double>& d) {
    const auto n = static_cast<std::size_t>(n_);
    c_.reduced_row(start, v_.data(), d.data());
    for (std::size_t j = 0; j < n; ++j) {
      cols[j] = static_cast<std::int32_t>(j);
      pred[j] = start;
    }
    // cols[0, ready) scanned (done), [ready, todo) at the current minimum, [todo, n) the rest
    std::size_t ready = 0, lo = 0, hi = 0;
    std::int32_t final_j = -1;
    double mind = 0.0;
    while (final_j < 0) {
      if (lo == hi) {
        ready = lo;
        hi = lo + 1;
        mind = d[static_cast<std::size_t>(cols[lo])];
        for (std::size_t k = hi; k < n; ++k) {
          const auto j = cols[k];
          const double dj = d[static_cast<std::size_t>(j)];
          if (dj <= mind) {
            if (dj < mind) {
              hi = lo;
              mind = dj;
            }
            cols[k] = cols[hi];
            cols[hi++] = j;
          }
        }
        for (std::size_t k = lo; k < hi; ++k) {
          if (y_[static_cast<std::size_t>(cols[k])] < 0) {
            final_j = cols[k];
            break;
          }
        }
        if (final_j >= 0) break;
      }
      // scan the rows of the columns at the minimum
      while (lo != hi) {
        const std::int32_t j = cols[lo++];
        const std::int32_t i = y_[static_cast<std::size_t>(j)];
        const double h = c_(i, j) - v_[static_cast<std::size_t>(j)] - mind;
        for (std::size_t k = hi; k < n; ++k) {
          const std::int32_t jj = cols[k];
          const auto uj = static_cast<std::size_t>(jj);
          const double red = c_(i, jj) - v_[uj] - h;
          if (red < d[uj]) {
            d[uj] = red;
            pred[uj] = i;
            if (red == mind) {
              if (y_[uj] < 0) {
                final_j = jj;
                break;
              }
              cols[k] = cols[hi];
              cols[hi++] = jj;
            }
          }
        }
        if (final_j >= 0) break;
      }
    }
    for (std::size_t k = 0; k < ready; ++k) {  // potentials of the scanned columns
      const auto j = static_cast<std::size_t>(cols[k]);
      v_[j] += d[j] - mind;
    }
    return final_j;
  }

  const Costs<Squared>& c_;
  std::int32_t n_;
  std::vector<std::int32_t> x_;  // row -> column
  std::vector<std::int32_t> y_;  // column -> row
  std::vector<double> v_;        // column potentials
  std::vector<double> row_;
};

template <bool Squared>
std::vector<std::int32_t> solve(const Cloud& x, const Cloud& y, const std::vector<double>* v0, int& paths) {
  const Costs<Squared> costs(x, y);
  Lapjv<Squared> lap(costs);
  return lap.solve(paths, v0);
}

}  // namespace

EmdExactResult emd_exact(const Cloud& x, const Cloud& y, const EmdExactOptions& options) {
  require_equal_size_pair(x, y, kName);
  if (x.rows() > std::numeric_limits<std::int32_t>::max() / 2) {
    throw std::invalid_argument(fmt::format("{}: clouds of {} points are too large", kName, x.rows()));
  }
  EmdExactResult result;
  // Warm start: the auction's final prices p are near-optimal duals (v = -p), which turns JV's long
  // augmenting paths on near-tied real-scan costs into short ones.
  std::vector<double> v0;
  if (options.warm_start) {
    AuctionEmdResult a = auction_emd(x, y, {.cost = options.cost, .relative_gap = 1e-3, .keep_prices = true});
    v0 = std::move(a.prices);
    for (double& v : v0) v = -v;
  }
  const std::vector<double>* start = v0.size() == static_cast<std::size_t>(x.rows()) ? &v0 : nullptr;
  std::vector<std::int32_t> phi = options.cost == GroundCost::euclidean ? solve<false>(x, y, start, result.iterations)
                                                                        : solve<true>(x, y, start, result.iterations);
  result.value = assignment::assignment_value(x, y, phi, options.cost);
  if (options.compute_gradient || options.compute_gradient_y) {
    CloudGradient gx = assignment::assignment_gradient(x, y, phi, options.cost);
    if (options.compute_gradient_y) result.gradient_y = assignment::gradient_of_targets(gx, phi);
    if (options.compute_gradient) result.gradient = std::move(gx);
  }
  if (options.keep_assignment) result.assignment = std::move(phi);
  return result;
}

}  // namespace pcdist::metrics

namespace pcdist::metrics {

MetricSpec emd_exact_spec() {
  MetricSpec s;
  s.name = "emd_exact";
  s.title = "Earth mover's distance (exact assignment)";
  s.definition = "(1/n) min_phi sum_i ||x_i - y_phi(i)||, Jonker-Volgenant; O(n^3), for validation";
  s.equal_sizes = true;
  s.weights = WeightSupport::uniform;
  s.in_default_set = false;
  s.options = {{.name = "warm_start", .cli_flag = "emd-warm-start", .type = OptionType::boolean, .default_value = true,
                .help = "start from the auction's prices (same optimum, shorter augmenting paths)"}};
  s.evaluator = [](const Cloud& x, const Cloud& y, const MetricOptions& o, EvaluationRequest request) {
    const bool warm = o.boolean("warm_start");
    auto r = emd_exact(x, y, {.compute_gradient = request.gradient_x, .compute_gradient_y = request.gradient_y,
                              .keep_assignment = request.details, .warm_start = warm});
    MetricOutput out = detail::spec_output(
        r, {{"warm_start", warm}, {"cost", std::string("euclidean")}, {"augmentations", std::int64_t{r.iterations}}});
    if (request.details) {
      out.details.scalars = {{"gap_bound", 0.0}};
      out.details.indices = {{"assignment", std::move(r.assignment)}};
    }
    return out;
  };
  return s;
}

}  // namespace pcdist::metrics

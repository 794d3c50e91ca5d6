#pragma once
// The part every `<name>_spec()` evaluator shares: a metric result turned into a MetricOutput.

#include <utility>
#include <vector>

#include "pcdist/metrics/metric_spec.hpp"

namespace pcdist::metrics::detail {

/// value, status, gradient (d/dX) and gradient_y (d/dY) of any metric result, with `params`.
template <class Result>
MetricOutput spec_output(Result& r, std::vector<MetricParam> params) {
  MetricOutput out{.value = r.value, .status = r.status};
  out.gradient_x = std::move(r.gradient);
  out.gradient_y = std::move(r.gradient_y);
  out.params = std::move(params);
  return out;
}

}  // namespace pcdist::metrics::detail

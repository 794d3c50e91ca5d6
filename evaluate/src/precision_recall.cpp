#include "pcdist/evaluate/precision_recall.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace pcdist::evaluate {

std::optional<double> fraction_within(const std::vector<double>& squared_distance, double tau,
                                      const std::vector<char>* select) {
  if (!(tau > 0.0) || !std::isfinite(tau))
    throw std::invalid_argument(fmt::format("fraction_within: tau must be finite and > 0, got {}", tau));
  if (select && select->size() != squared_distance.size())
    throw std::invalid_argument(fmt::format("fraction_within: {} selection flags for {} distances", select->size(),
                                            squared_distance.size()));
  const double tau2 = tau * tau;
  std::size_t scored = 0, within = 0;
  for (std::size_t i = 0; i < squared_distance.size(); ++i) {
    if (select && !(*select)[i]) continue;
    ++scored;
    if (squared_distance[i] < tau2) ++within;
  }
  if (scored == 0) return std::nullopt;
  return static_cast<double>(within) / static_cast<double>(scored);
}

PrecisionRecall precision_recall(const std::vector<double>& prediction_to_truth,
                                 const std::vector<double>& truth_to_prediction, double tau,
                                 const std::vector<char>* prediction_select, const std::vector<char>* truth_select) {
  const auto p = fraction_within(prediction_to_truth, tau, prediction_select);
  const auto r = fraction_within(truth_to_prediction, tau, truth_select);
  if (!p || !r) throw std::invalid_argument("precision_recall: no scored point in the prediction or the ground truth");
  PrecisionRecall out;
  out.precision = *p;
  out.recall = *r;
  out.f = (*p + *r) > 0.0 ? 2.0 * *p * *r / (*p + *r) : 0.0;
  return out;
}

}  // namespace pcdist::evaluate

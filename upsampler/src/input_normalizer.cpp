#include "pcdist/upsampler/input_normalizer.hpp"

#include <algorithm>

#include "pcdist/metrics/validation.hpp"

namespace pcdist::upsampler {

Cloud InputNormalizer::apply(const Cloud& points) const {
  return ((points.cast<double>().rowwise() - centre.transpose()) / scale).cast<float>();
}

Cloud InputNormalizer::invert(const Cloud& normalised) const {
  return ((normalised.cast<double>() * scale).rowwise() + centre.transpose()).cast<float>();
}

InputNormalizer normalizer_of(const Cloud& input) {
  metrics::require_valid_cloud(input, "pcdist::upsampler::normalizer_of", "input");
  InputNormalizer n;
  n.centre = input.cast<double>().colwise().mean().transpose();
  double radius = 0.0;
  for (Eigen::Index r = 0; r < input.rows(); ++r)
    radius = std::max(radius, (input.row(r).cast<double>().transpose() - n.centre).norm());
  n.scale = std::max(radius, kMinInputScale);
  return n;
}

}  // namespace pcdist::upsampler

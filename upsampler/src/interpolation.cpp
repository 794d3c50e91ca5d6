#include "pcdist/upsampler/interpolation.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace pcdist::upsampler {

ThreeNearest three_nearest(const float* query, std::int64_t n, const float* reference, std::int64_t m) {
  if (m < 1) throw std::invalid_argument("three_nearest: no reference points");
  ThreeNearest out;
  out.index.resize(static_cast<std::size_t>(3 * n));
  out.weight.resize(static_cast<std::size_t>(3 * n));
  for (std::int64_t i = 0; i < n; ++i) {
    float bd[3] = {std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity(),
                   std::numeric_limits<float>::infinity()};
    std::int64_t bi[3] = {-1, -1, -1};
    const float qx = query[3 * i], qy = query[3 * i + 1], qz = query[3 * i + 2];
    for (std::int64_t j = 0; j < m; ++j) {
      const float dx = reference[3 * j] - qx, dy = reference[3 * j + 1] - qy, dz = reference[3 * j + 2] - qz;
      const float d = dx * dx + dy * dy + dz * dz;
      if (d < bd[2]) {  // strict: ties keep the lower index
        int slot = 2;
        while (slot > 0 && d < bd[slot - 1]) {
          bd[slot] = bd[slot - 1];
          bi[slot] = bi[slot - 1];
          --slot;
        }
        bd[slot] = d;
        bi[slot] = j;
      }
    }
    double w[3] = {0, 0, 0}, sum = 0;
    for (int s = 0; s < 3; ++s) {
      if (bi[s] < 0) {
        bi[s] = bi[s > 0 ? s - 1 : 0];
        continue;
      }
      w[s] = 1.0 / (std::sqrt(static_cast<double>(bd[s])) + 1e-8);
      sum += w[s];
    }
    for (int s = 0; s < 3; ++s) {
      out.index[static_cast<std::size_t>(3 * i + s)] = bi[s];
      out.weight[static_cast<std::size_t>(3 * i + s)] = static_cast<float>(w[s] / sum);
    }
  }
  return out;
}

torch::Tensor interpolate_features(const torch::Tensor& features, const torch::Tensor& query_xyz,
                                   const torch::Tensor& reference_xyz) {
  const auto b = features.size(0), c = features.size(1), m = features.size(2), n = query_xyz.size(1);
  if (reference_xyz.size(1) != m || query_xyz.size(0) != b || reference_xyz.size(0) != b)
    throw std::invalid_argument("interpolate_features: shapes of features, query and reference disagree");
  const auto q = query_xyz.detach().to(torch::kFloat).contiguous();
  const auto r = reference_xyz.detach().to(torch::kFloat).contiguous();
  auto index = torch::empty({b, n * 3}, torch::kLong);
  auto weight = torch::empty({b, n * 3}, torch::kFloat);
  for (std::int64_t s = 0; s < b; ++s) {
    const ThreeNearest t = three_nearest(q[s].data_ptr<float>(), n, r[s].data_ptr<float>(), m);
    std::copy(t.index.begin(), t.index.end(), index[s].data_ptr<std::int64_t>());
    std::copy(t.weight.begin(), t.weight.end(), weight[s].data_ptr<float>());
  }
  const auto gathered = features.gather(2, index.unsqueeze(1).expand({b, c, n * 3})).view({b, c, n, 3});
  return (gathered * weight.view({b, 1, n, 3}).to(features.dtype())).sum(3);
}

}  // namespace pcdist::upsampler

#include "pcdist/upsampler/grouping.hpp"

#include <algorithm>

#include "pcdist/upsampler/fps.hpp"

namespace pcdist::upsampler {

torch::Tensor sample_farthest(const torch::Tensor& xyz, std::int64_t m) {
  const auto points = xyz.detach().to(torch::kFloat).contiguous();
  const auto b = points.size(0), n = points.size(1);
  auto sample = torch::empty({b, m}, torch::kLong);
  for (std::int64_t s = 0; s < b; ++s) {
    const auto idx = farthest_point_sampling(points[s].data_ptr<float>(), n, m, 0);
    std::copy(idx.begin(), idx.end(), sample[s].data_ptr<std::int64_t>());
  }
  return sample;
}

torch::Tensor gather_rows(const torch::Tensor& rows, const torch::Tensor& index) {
  return rows.gather(1, index.unsqueeze(2).expand({index.size(0), index.size(1), rows.size(2)}));
}

torch::Tensor gather_columns(const torch::Tensor& features, const torch::Tensor& index) {
  const auto b = features.size(0), c = features.size(1), m = index.size(1), k = index.size(2);
  return features.gather(2, index.reshape({b, 1, m * k}).expand({b, c, m * k})).view({b, c, m, k});
}

torch::Tensor ball_query(const torch::Tensor& centres, const torch::Tensor& xyz, double radius, std::int64_t k) {
  torch::NoGradGuard no_grad;
  k = std::min(k, xyz.size(1));
  const auto d = torch::cdist(centres.detach(), xyz.detach());  // B x M x N
  auto [dist, idx] = d.topk(k, /*dim=*/2, /*largest=*/false, /*sorted=*/true);
  const auto nearest = idx.select(2, 0).unsqueeze(2).expand_as(idx);
  return torch::where(dist > radius, nearest, idx);
}

}  // namespace pcdist::upsampler

#include "pcdist/upsampler/network.hpp"
#include "pcdist/upsampler/pointwise.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "pcdist/upsampler/fps.hpp"
#include "pcdist/upsampler/interpolation.hpp"
#include "pcdist/upsampler/model_input.hpp"

namespace pcdist::upsampler {
namespace {
std::vector<std::int64_t> shape(const torch::Tensor& t) { return t.sizes().vec(); }
}  // namespace

UpsamplerNetImpl::UpsamplerNetImpl(const UpsamplerConfig& c) : PatchModel(c) {
  if (c.channels < 1 || c.global_channels < 1 || c.k < 1 || c.ratio < 1 || c.rec_hidden < 1)
    throw std::invalid_argument(fmt::format("upsampler config '{}': widths, k and ratio must be >= 1", c.name));
  const auto C = c.channels, G = c.global_channels, H = c.rec_hidden;
  if (c.base == "interp" && !c.residual)
    throw std::invalid_argument(fmt::format("upsampler config '{}': base interp needs residual offsets", c.name));
  conv0 = register_module("conv0", pointwise(input_channels(c), C));
  ec1 = register_module("ec1", EdgeConv(C, C, c.k));
  conv2 = register_module("conv2", pointwise(C, C));
  ec2 = register_module("ec2", EdgeConv(C, C, c.k));
  glob = register_module("glob", pointwise(C, G));
  fp2 = register_module("fp2", pointwise(G + C, C));
  fp1 = register_module("fp1", pointwise(2 * C, C));
  exp = register_module("exp", EdgeConv(C, 2 * C, c.k));
  rec1 = register_module("rec1", pointwise(C, H));
  rec2 = register_module("rec2", pointwise(H, H));
  rec3 = register_module("rec3", pointwise(H, 3));
  if (c.residual) {
    torch::NoGradGuard no_grad;
    rec3->weight.mul_(0.1);  // offsets start small
    rec3->bias.zero_();
  }
  start_at_base(c, rec3);  // interp: the untrained network is the baseline exactly
}

torch::Tensor UpsamplerNetImpl::forward(const torch::Tensor& input, ShapeTrace* trace) {
  const auto in = split_model_input(config, input, "UpsamplerNet");
  const auto& xyz = in.xyz;
  const auto B = xyz.size(0), N = xyz.size(1), C = config.channels;
  const auto M = std::max<std::int64_t>(1, N / config.ratio);
  auto note = [&](const char* name, const torch::Tensor& t) {
    if (trace) (*trace)[name] = shape(t);
  };
  const auto x = channels_first(in);  // B x D x N
  const auto f0 = torch::relu(conv0(x));
  note("f0", f0);
  const auto f1 = ec1(f0);
  note("f1", f1);

  auto sample = torch::empty({B, M}, torch::kLong);
  for (std::int64_t s = 0; s < B; ++s) {
    const auto idx = farthest_point_sampling(xyz[s].data_ptr<float>(), N, M, 0);
    std::copy(idx.begin(), idx.end(), sample[s].data_ptr<std::int64_t>());
  }
  const auto xyz_m = xyz.gather(1, sample.unsqueeze(2).expand({B, M, 3}));  // B x M x 3
  note("xyz_m", xyz_m);
  const auto f1m = f1.gather(2, sample.unsqueeze(1).expand({B, C, M}));
  note("f1_sampled", f1m);
  const auto f2 = ec2(torch::relu(conv2(f1m)));
  note("f2", f2);
  const auto g = std::get<0>(glob(f2).max(2));  // B x G
  note("global", g);
  const auto h2 = torch::relu(fp2(torch::cat({g.unsqueeze(2).expand({B, g.size(1), M}), f2}, 1)));
  note("fp2", h2);
  const auto up = interpolate_features(h2, xyz, xyz_m);
  note("interpolated", up);
  const auto h1 = torch::relu(fp1(torch::cat({up, f1}, 1)));
  note("fp1", h1);

  const auto e = exp(h1);  // B x 2C x N
  note("exp", e);
  const auto e2 = e.view({B, 2, C, N}).permute({0, 2, 3, 1}).reshape({B, C, 2 * N});
  note("exp_reshaped", e2);
  const auto r1 = torch::relu(rec1(e2));
  note("rec1", r1);
  const auto r2 = torch::relu(rec2(r1));
  note("rec2", r2);
  auto out = rec3(r2).transpose(1, 2);  // B x 2N x 3
  if (config.base == "interp") {  // kept rows: the input; new rows: the partner plus the offset
    out = place_on_base(config, in, out);
  } else if (config.residual) {
    out = out + xyz.repeat_interleave(2, 1);
  }
  note("output", out);
  return out;
}

torch::Tensor network_input(const UpsamplerConfig& config, const Cloud& input, const Cloud& partner,
                            const Eigen::Vector3f& sensor) {
  const auto D = input_channels(config), n = static_cast<std::int64_t>(input.rows());
  const bool with_partner = config.base == "interp";
  if (with_partner && (partner.rows() != input.rows() || partner.cols() != 3))
    throw std::invalid_argument(fmt::format("network_input: config '{}' (base interp) needs an interp partner per input point, "
                                            "got {} partners for {} points", config.name, partner.rows(), n));
  auto t = torch::zeros({1, n, D}, torch::kFloat);
  auto a = t.accessor<float, 3>();
  for (std::int64_t i = 0; i < n; ++i) {
    std::int64_t c = 0;
    for (int k = 0; k < 3; ++k) a[0][i][c++] = input(i, k);
    if (with_partner)
      for (int k = 0; k < 3; ++k) a[0][i][c++] = partner(i, k);
    if (config.sensor_features) {
      const Eigen::Vector3f v = sensor - input.row(i).transpose();
      const float d = v.norm();
      if (d >= 1e-6f) {
        for (int k = 0; k < 3; ++k) a[0][i][c + k] = v(k) / d;
        a[0][i][c + 3] = std::log(d);
      }
    }
  }
  return t;
}

torch::Tensor network_input(const UpsamplerConfig& config, const std::vector<PatchPair>& pairs,
                            const std::vector<std::size_t>& index) {
  std::vector<torch::Tensor> rows;
  if (config.model == "fcae") {  // the autoencoder reconstructs the full patch
    for (const auto i : index) {
      const Cloud& t = pairs[i].target;
      rows.push_back(torch::from_blob(const_cast<float*>(t.data()), {1, t.rows(), 3}, torch::kFloat).clone());
    }
    return torch::cat(rows, 0);
  }
  for (const auto i : index) rows.push_back(network_input(config, pairs[i].input, pairs[i].partner, pairs[i].sensor));
  return torch::cat(rows, 0);
}

std::int64_t parameter_count(torch::nn::Module& module) {
  std::int64_t n = 0;
  for (const auto& p : module.parameters()) n += p.numel();
  return n;
}

double parameter_megabytes(torch::nn::Module& module) {
  return static_cast<double>(parameter_count(module)) * 4.0 / 1e6;
}

}  // namespace pcdist::upsampler

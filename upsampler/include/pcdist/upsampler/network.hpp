#pragma once
/// @file network.hpp
/// The reference upsampler network (the paper's, docs/upsampling.md), 2x: N input points -> 2N output points.
///
///   Ext  conv0  Conv1d 3 -> C, ReLU                                   B x C x N      (f0)
///        ec1    EdgeConv C -> C (kNN in feature space)                 B x C x N      (f1, skip of level N)
///        FPS    N -> M = N / r points (on the input coordinates)       B x C x M
///        conv2  Conv1d C -> C, ReLU; ec2 EdgeConv C -> C               B x C x M      (f2, skip of level M)
///        glob   Linear C -> G (pointwise), max-pool over the M points  B x G
///        fp2    global feature replicated to the M points, ++ f2, Conv1d G + C -> C, ReLU   B x C x M
///        fp1    IDW interpolation (3 nearest) M -> N, ++ f1, Conv1d 2C -> C, ReLU           B x C x N
///   Exp  exp    EdgeConv C -> 2C, reshaped to C x 2N (output 2i + s takes the s-th C-block of point i)
///   Rec  rec    Conv1d C -> H, ReLU, Conv1d H -> H, ReLU, Conv1d H -> 3 (pointwise linear layers)  B x 2N x 3
///        residual (config): output 2i + s = input i + rec offset (the last layer starts at 0.1x init)
///        base interp (config): input B x N x 6 = xyz ++ interp partner; conv0 sees xyz ++ (partner - xyz);
///        output 2i = input i, 2i + 1 = partner i + rec offset of row 2i + 1 (the last layer starts at 0:
///        the untrained network is the interp baseline)
///        sensor_features (config): 4 more input channels, the direction and log distance to the sensor
///
/// Output row j comes from input row j / 2 (used by whole-scan inference to merge overlapping patches).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "pcdist/upsampler/config.hpp"
#include "pcdist/upsampler/dataset.hpp"
#include "pcdist/upsampler/edge_conv.hpp"
#include "pcdist/upsampler/patch_model.hpp"

namespace pcdist::upsampler {

/// Shapes of the intermediate tensors of one forward pass, by the names in the table above.
using ShapeTrace = std::map<std::string, std::vector<std::int64_t>>;

struct UpsamplerNetImpl : PatchModel {
  explicit UpsamplerNetImpl(const UpsamplerConfig& config);
  /// @param input B x N x input_channels(config): the normalised patch (xyz) and, for base interp, each
  ///   point's interp partner in the same frame; N >= 1 @return B x 2N x 3
  /// @param trace if not null, receives every intermediate shape
  torch::Tensor forward(const torch::Tensor& input, ShapeTrace* trace);
  torch::Tensor forward(const torch::Tensor& input) override { return forward(input, nullptr); }

  torch::nn::Conv1d conv0{nullptr}, conv2{nullptr}, glob{nullptr}, fp2{nullptr}, fp1{nullptr};
  EdgeConv ec1{nullptr}, ec2{nullptr}, exp{nullptr};
  torch::nn::Conv1d rec1{nullptr}, rec2{nullptr}, rec3{nullptr};
};
TORCH_MODULE(UpsamplerNet);

/// The network's input for patches `pairs[index[0]], pairs[index[1]], ...`: B x n x input_channels(config),
/// each row the pair's normalised input point p followed, for base interp, by its partner and, with
/// sensor_features, by (s - p) / |s - p| and log |s - p| (s: the pair's sensor; 0, 0 when |s - p| < 1e-6).
/// For the autoencoder (config.model fcae): B x 2n x 3, the pairs' targets (the patches to reconstruct).
/// @throws std::invalid_argument naming the patch when base interp and a pair has no partner.
torch::Tensor network_input(const UpsamplerConfig& config, const std::vector<PatchPair>& pairs,
                            const std::vector<std::size_t>& index);
/// One patch: input n by 3, for base interp partner n by 3 (else ignored), the sensor in the same frame
/// -> 1 x n x input_channels.
torch::Tensor network_input(const UpsamplerConfig& config, const Cloud& input, const Cloud& partner,
                            const Eigen::Vector3f& sensor);

/// Number of parameters and their size in MB (float32, 10^6 bytes).
std::int64_t parameter_count(torch::nn::Module& module);
double parameter_megabytes(torch::nn::Module& module);

}  // namespace pcdist::upsampler

#pragma once
/// @file pu3.hpp
/// One 2x unit of 3PU (Yifan, Wu, Öztireli, Sorkine-Hornung, "Patch-based Progressive 3D Point Set
/// Upsampling", CVPR 2019), reduced for 2 CPU cores; N points in (xyz and the extra channels of model_input.hpp), 2N out (model name "3pu").
///   features   dense feature extraction (dense_features.hpp): first layer 24, 2 dense blocks (3PU: 4) of
///              compress 24, 3 layers of growth 12, feature-space kNN k = 8 (3PU: 16)            B x 144 x N
///   expansion  code assignment: the features duplicated, copy s given the code -1 (s = 0) or +1 (s = 1)
///              (3PU: +-0.2 times the patch radius), shared pointwise MLP [64, 32] (3PU: [128, 128]) B x 32 x 2N
///   regression pointwise 32 -> 3 offsets (3PU: [64, 3]), added to the duplicated input (output 2i + s = p_i + offset;
///              base interp: row 2i + 1 = partner i + offset, starting at 0, model_input.hpp)
/// Its published loss is the counter-outlier (truncated) Chamfer distance (objective.hpp).

#include "pcdist/upsampler/dense_features.hpp"
#include "pcdist/upsampler/patch_model.hpp"

namespace pcdist::upsampler {

struct Pu3Impl : PatchModel {
  explicit Pu3Impl(const UpsamplerConfig& config);
  torch::Tensor forward(const torch::Tensor& input) override;

  DenseFeatures features{nullptr};
  torch::nn::Conv1d expand1{nullptr}, expand2{nullptr}, rec{nullptr};
};

}  // namespace pcdist::upsampler

#include "pcdist/upsampler/objective.hpp"

#include "pcdist/upsampler/baseline_losses.hpp"

namespace pcdist::upsampler {

Objective generator_objective(PatchModel& model, const torch::Tensor& prediction, const torch::Tensor& target,
                              const LossOptions& loss) {
  Objective o;
  auto add = [&o](const std::string& name, double weight, const torch::Tensor& term) {
    const auto weighted = weight * term;
    o.terms[name] = weighted.item<double>();
    o.total = o.total.defined() ? o.total + weighted : weighted;
  };
  const auto& m = model.config.model;
  if (m == "3pu") {
    add("truncated_cd", 1.0, truncated_chamfer(prediction, target, kCounterOutlierFactor, /*relative=*/true));
    return o;
  }
  add(loss.metric, 1.0, point_cloud_loss(prediction, target, loss));
  if (m == "punet") add("repulsion", 0.01, repulsion_loss(prediction));
  if (m == "pugan") {
    add("uniform", 0.1, uniform_loss(prediction));
    add("repulsion", 0.01, repulsion_loss(prediction));
    add("gan", 0.005, lsgan_generator_loss(model.discriminate(prediction)));
  }
  return o;
}

torch::Tensor discriminator_objective(PatchModel& model, const torch::Tensor& prediction, const torch::Tensor& target) {
  if (model.discriminator() == nullptr)
    throw std::logic_error("pcdist::upsampler::discriminator_objective: the model has no discriminator");
  return lsgan_discriminator_loss(model.discriminate(target), model.discriminate(prediction.detach()));
}

}  // namespace pcdist::upsampler

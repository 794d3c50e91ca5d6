#pragma once
/// @file baseline_losses.hpp
/// The published training terms of the comparison baselines (PU-Net, 3PU, PU-GAN), as differentiable torch
/// functions on batches of normalised patches (each patch in the unit ball, input_normalizer.hpp). Every
/// function returns a 0-dim float tensor, the mean over the B patches of the per-patch value below, and
/// carries autograd through the point coordinates (neighbour sets and counts are chosen without gradient).
///
/// Yu, Li, Fu, Cohen-Or, Heng, "PU-Net: Point Cloud Upsampling Network", CVPR 2018 (repulsion).
/// Yifan, Wu, Öztireli, Sorkine-Hornung, "Patch-based Progressive 3D Point Set Upsampling", CVPR 2019 (3PU).
/// Li, Li, Fu, Cohen-Or, Heng, "PU-GAN: a Point Cloud Upsampling Adversarial Network", ICCV 2019 (uniform, LSGAN).

#include <cstdint>
#include <vector>

#include <torch/torch.h>

namespace pcdist::upsampler {

/// PU-Net's repulsion term of one patch P (N points):
///   L_rep(P) = (1 / (N k)) sum_i sum_{j in kNN_k(i)} -||p_j - p_i|| * exp(-||p_j - p_i||^2 / h^2)
/// kNN_k(i): the k nearest other points of p_i (itself excluded; ties: lower index). Minimising it pushes
/// close neighbours apart (the term is smallest when neighbours sit at distance h / sqrt(2)).
/// @param points B x N x 3, N > k >= 1, @param h > 0
/// @throws std::invalid_argument naming the function and the parameter on bad shapes or values
torch::Tensor repulsion_loss(const torch::Tensor& points, std::int64_t k = 4, double h = 0.03);

/// 3PU's counter-outlier (truncated) Chamfer distance of one pair (P prediction, Q target):
///   L(P, Q) = (1/|P|) sum_p xi(min_q ||p - q||^2) + (1/|Q|) sum_q xi(min_p ||q - p||^2),
///   xi(d) = d if d <= delta else 0
/// so a far outlier (a prediction further than sqrt(delta) from the target, or a target point no
/// prediction reaches) contributes neither value nor gradient.
/// With `relative`, the threshold of each side of each patch is delta times that side's mean squared nearest
/// distance (3PU's counter-outlier rule: an outlier is far relative to the patch's own spacing).
/// @param prediction B x M x 3, @param target B x K x 3, M, K >= 1, @param delta > 0 (squared distance, or a
///   factor when relative)
torch::Tensor truncated_chamfer(const torch::Tensor& prediction, const torch::Tensor& target, double delta,
                                bool relative = false);

/// PU-GAN's uniform term of one patch P (N points), over the area fractions `fractions` (p), as PU-GAN's
/// released training code computes it (the paper's formula, with an imbalance factor and a sum over each
/// ball, differs in scale: the published weight lambda_uni = 10 belongs to this form):
///   seeds: M points of P by farthest point sampling (first index 0); M = `seeds`, or floor(N / 20) (at least 1)
///     when `seeds` is 0;
///   for each p, n^ = floor(N p) (at least 2, at most N: PU-GAN's patches are large enough never to need the
///     bounds), and each seed j: S_j = the n^ points of P nearest to seed j within
///     r_p = sqrt(p), padded with the nearest one to n^ entries when fewer lie in the ball (a padded entry is
///     a duplicate, at distance 0 from its copy: a sparse ball is penalised through its short distances);
///     d_k = distance of entry k of S_j to its nearest other entry, L = sqrt(pi r_p^2 / n^) (the spacing of n^
///     points on a square grid of the disk), U_j = (mean_k d_k - L)^2 / L;
///   L_uni(P) = mean over the p of (100 p)^2 mean_j U_j.
/// @param points B x N x 3, N >= 2, @param seeds 0 or 1 <= M <= N, @param fractions each in (0, 1)
torch::Tensor uniform_loss(const torch::Tensor& points, std::int64_t seeds = 0,
                           const std::vector<double>& fractions = {0.004, 0.006, 0.008, 0.010, 0.012});

/// The least-squares GAN objectives (Mao et al., ICCV 2017), on discriminator scores (any shape, mean over
/// all entries): generator 0.5 mean (D(G(x)) - 1)^2; discriminator 0.5 mean (D(y) - 1)^2 + 0.5 mean D(G(x))^2.
torch::Tensor lsgan_generator_loss(const torch::Tensor& fake_scores);
torch::Tensor lsgan_discriminator_loss(const torch::Tensor& real_scores, const torch::Tensor& fake_scores);

}  // namespace pcdist::upsampler

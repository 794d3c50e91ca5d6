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
/// @param prediction B x M x 3, @param target B x K x 3, M, K >= 1, @param delta > 0 (squared distance)
torch::Tensor truncated_chamfer(const torch::Tensor& prediction, const torch::Tensor& target, double delta);

/// PU-GAN's uniform term of one patch P (N points), over the area fractions `fractions` (p):
///   seeds: M points of P by farthest point sampling (first index 0);
///   for each p and seed j: S_j = points of P within r_p = sqrt(p) of seed j (the seed included),
///     n^ = N p (expected count), U_imb(S_j) = (|S_j| - n^)^2 / n^,
///     d_k = distance of the k-th point of S_j to its nearest other point of S_j,
///     d^ = sqrt(2 pi r_p^2 / (|S_j| sqrt(3))) (the spacing of |S_j| points on a hexagonal grid of a disk of radius r_p),
///     U_clutter(S_j) = sum_k (d_k - d^)^2 / d^ (0 when |S_j| < 2);
///   L_uni(P) = sum_p (1/M) sum_j U_imb(S_j) U_clutter(S_j) / |fractions|
/// S_j is searched among the K = min(N, ceil(3 n^) + 8) points nearest to seed j (cost O(M (N + K^2)) per
/// patch and fraction), so the cap truncates S_j to its K nearest members when more than K points fall in the ball.
/// @param points B x N x 3, @param seeds 1 <= M <= N, @param fractions each in (0, 1)
torch::Tensor uniform_loss(const torch::Tensor& points, std::int64_t seeds = 32,
                           const std::vector<double>& fractions = {0.004, 0.006, 0.008, 0.010, 0.012});

/// The least-squares GAN objectives (Mao et al., ICCV 2017), on discriminator scores (any shape, mean over
/// all entries): generator 0.5 mean (D(G(x)) - 1)^2; discriminator 0.5 mean (D(y) - 1)^2 + 0.5 mean D(G(x))^2.
torch::Tensor lsgan_generator_loss(const torch::Tensor& fake_scores);
torch::Tensor lsgan_discriminator_loss(const torch::Tensor& real_scores, const torch::Tensor& fake_scores);

}  // namespace pcdist::upsampler

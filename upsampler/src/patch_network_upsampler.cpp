#include "pcdist/upsampler/patch_network_upsampler.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "pcdist/metrics/validation.hpp"
#include "pcdist/upsampler/fps.hpp"
#include "pcdist/upsampler/input_normalizer.hpp"
#include "pcdist/upsampler/losses.hpp"
#include "pcdist/upsampler/network.hpp"

namespace pcdist::upsampler {

PatchNetworkUpsampler::PatchNetworkUpsampler(PatchModelPtr net, CheckpointMeta meta, std::string name)
    : net_(std::move(net)), meta_(std::move(meta)), name_(std::move(name)) {}

UpsamplerInfo PatchNetworkUpsampler::info() const {
  UpsamplerInfo i;
  i.name = name_;
  i.loss = meta_.loss;
  i.config = meta_.config.name;
  i.epochs = meta_.epoch;
  i.patch_points = meta_.config.patch_points;
  i.val_patches_per_scan = meta_.config.val_patches_per_scan;
  i.upsamples_pairs = true;
  return i;
}

Cloud PatchNetworkUpsampler::upsample_pair(const std::vector<PatchPair>& pairs, std::size_t index) const {
  torch::NoGradGuard no_grad;
  return to_cloud(net_->forward(network_input(meta_.config, pairs, {index})), 0);
}

Cloud PatchNetworkUpsampler::checked_partners(const Cloud& scan, const std::vector<int>& ring, const char* fn) const {
  if (meta_.config.model == "fcae")
    throw std::invalid_argument(fmt::format("{}: {} is an autoencoder (fcae), not an upsampler", fn, name_));
  const Eigen::Index N = scan.rows(), n = meta_.config.patch_points;
  if (N < n)
    throw std::runtime_error(fmt::format("scan has {} points, the model ({}) needs at least {}", N, name_, n));
  metrics::require_valid_cloud(scan, fn, "scan");
  const bool with_partner = meta_.config.base == "interp";
  if (with_partner && ring.size() != static_cast<std::size_t>(N))
    throw std::invalid_argument(fmt::format("{}: the model ({}, base interp) needs a ring id per point, got {} for {} points", fn,
                                            name_, ring.size(), N));
  return with_partner ? interp_partners(scan, ring) : Cloud();
}

std::vector<Cloud> PatchNetworkUpsampler::run_patches(const Cloud& scan, const Cloud& partner,
                                                      const std::vector<std::vector<Eigen::Index>>& patches) const {
  const Eigen::Index n = meta_.config.patch_points;
  const bool with_partner = partner.rows() > 0;
  std::vector<Cloud> out;
  out.reserve(patches.size());
  torch::NoGradGuard no_grad;
  const std::size_t batch = 8;
  for (std::size_t p0 = 0; p0 < patches.size(); p0 += batch) {
    const std::size_t p1 = std::min(patches.size(), p0 + batch);
    std::vector<torch::Tensor> rows;
    std::vector<InputNormalizer> normalizers;
    for (std::size_t p = p0; p < p1; ++p) {
      if (static_cast<Eigen::Index>(patches[p].size()) != n)
        throw std::invalid_argument(fmt::format("pcdist::upsampler::PatchNetworkUpsampler: a patch of {} points, the model ({}) takes {}",
                                                patches[p].size(), name_, n));
      Cloud c(n, 3), c_partner(with_partner ? n : 0, 3);
      for (Eigen::Index j = 0; j < n; ++j) {
        const Eigen::Index m = patches[p][static_cast<std::size_t>(j)];
        c.row(j) = scan.row(m);
        if (with_partner) c_partner.row(j) = partner.row(m);
      }
      normalizers.push_back(normalizer_of(c));
      const Eigen::Vector3f sensor = (-normalizers.back().centre / normalizers.back().scale).cast<float>();
      rows.push_back(network_input(meta_.config, normalizers.back().apply(c), normalizers.back().apply(c_partner), sensor));
    }
    const auto pred = net_->forward(torch::cat(rows, 0));
    for (std::size_t p = p0; p < p1; ++p)
      out.push_back(normalizers[p - p0].invert(to_cloud(pred, static_cast<std::int64_t>(p - p0))));
  }
  return out;
}

std::vector<Cloud> PatchNetworkUpsampler::upsample_tiles(const Cloud& scan, const std::vector<int>& ring,
                                                         const std::vector<std::vector<Eigen::Index>>& tiles) const {
  const Cloud partner = checked_partners(scan, ring, "pcdist::upsampler::PatchNetworkUpsampler::upsample_tiles");
  for (const auto& tile : tiles)
    for (const auto r : tile)
      if (r < 0 || r >= scan.rows())
        throw std::invalid_argument(fmt::format("pcdist::upsampler::PatchNetworkUpsampler::upsample_tiles: row {} of a scan of {} points", r,
                                                scan.rows()));
  return run_patches(scan, partner, tiles);
}

Cloud PatchNetworkUpsampler::upsample(const Cloud& scan, const std::vector<int>& ring, UpsampleStats* stats) const {
  const auto t0 = std::chrono::steady_clock::now();
  const CheckpointMeta& meta = meta_;
  const Cloud partner = checked_partners(scan, ring, "pcdist::upsampler::ScanUpsampler::upsample");
  const Eigen::Index N = scan.rows(), n = meta.config.patch_points;
  // cover the scan with overlapping n-point patches
  std::vector<Eigen::Index> order(static_cast<std::size_t>(N));
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(0);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<char> covered(static_cast<std::size_t>(N), 0);
  std::vector<int> owner(static_cast<std::size_t>(N), -1);
  std::vector<float> owner_d(static_cast<std::size_t>(N), std::numeric_limits<float>::infinity());
  std::vector<std::vector<Eigen::Index>> patches;
  std::vector<float> d(static_cast<std::size_t>(N));
  std::vector<Eigen::Index> idx(static_cast<std::size_t>(N));
  for (Eigen::Index c : order) {
    if (covered[static_cast<std::size_t>(c)]) continue;
    for (Eigen::Index i = 0; i < N; ++i) d[static_cast<std::size_t>(i)] = (scan.row(i) - scan.row(c)).squaredNorm();
    std::iota(idx.begin(), idx.end(), 0);
    std::nth_element(idx.begin(), idx.begin() + n - 1, idx.end(), [&](Eigen::Index a, Eigen::Index b) {
      return d[static_cast<std::size_t>(a)] < d[static_cast<std::size_t>(b)] || (d[static_cast<std::size_t>(a)] == d[static_cast<std::size_t>(b)] && a < b);
    });
    std::vector<Eigen::Index> members(idx.begin(), idx.begin() + n);
    std::sort(members.begin(), members.end());
    const int id = static_cast<int>(patches.size());
    for (Eigen::Index m : members) {
      covered[static_cast<std::size_t>(m)] = 1;
      if (d[static_cast<std::size_t>(m)] < owner_d[static_cast<std::size_t>(m)]) owner_d[static_cast<std::size_t>(m)] = d[static_cast<std::size_t>(m)], owner[static_cast<std::size_t>(m)] = id;
    }
    patches.push_back(std::move(members));
  }
  // Which patch's output a point of the result comes from. Row-tied models (output row 2j + s derived from
  // input point j: points, 3pu) keep rows 2j, 2j + 1 of the patch that owns input point j. PU-Net and PU-GAN
  // regress absolute coordinates under EMD, which ignores row order: an output row is kept by the patch that
  // owns the input point nearest to it, so overlapping patches neither leave holes nor double points.
  const bool row_tied = meta.config.model == "points" || meta.config.model == "3pu";
  Cloud out(2 * N, 3);
  std::vector<Eigen::Vector3f> merged;
  const std::vector<Cloud> predictions = run_patches(scan, partner, patches);
  for (std::size_t p = 0; p < patches.size(); ++p) {
    const Cloud& metres = predictions[p];
    if (!row_tied) {
      for (Eigen::Index r = 0; r < metres.rows(); ++r) {
        Eigen::Index nearest = 0;
        float best = std::numeric_limits<float>::infinity();
        for (Eigen::Index j = 0; j < n; ++j) {
          const float dj = (scan.row(patches[p][static_cast<std::size_t>(j)]) - metres.row(r)).squaredNorm();
          if (dj < best) best = dj, nearest = j;
        }
        if (owner[static_cast<std::size_t>(patches[p][static_cast<std::size_t>(nearest)])] == static_cast<int>(p))
          merged.emplace_back(metres.row(r).transpose());
      }
      continue;
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      const Eigen::Index m = patches[p][static_cast<std::size_t>(j)];
      if (owner[static_cast<std::size_t>(m)] != static_cast<int>(p)) continue;
      out.row(2 * m) = metres.row(2 * j);
      out.row(2 * m + 1) = metres.row(2 * j + 1);
    }
  }
  if (!row_tied) {  // more than 2 N kept (a patch's points crowd its owned centre): farthest point sampling to 2 N
    Cloud all(static_cast<Eigen::Index>(merged.size()), 3);
    for (std::size_t r = 0; r < merged.size(); ++r) all.row(static_cast<Eigen::Index>(r)) = merged[r].transpose();
    if (all.rows() <= 2 * N) {
      out = std::move(all);
    } else {
      const auto keep = farthest_point_sampling(all, 2 * N, 0);
      out.resize(2 * N, 3);
      for (Eigen::Index r = 0; r < 2 * N; ++r) out.row(r) = all.row(keep[static_cast<std::size_t>(r)]);
    }
  }
  if (stats) {
    stats->patches = static_cast<int>(patches.size());
    stats->input_points = N;
    stats->output_points = out.rows();
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return out;
}

}  // namespace pcdist::upsampler

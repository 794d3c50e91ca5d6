#pragma once
/// @file inference.hpp
/// Whole-scan upsampling with a trained model file, export, and the forward-pass benchmark. Torch-free
/// interface.

#include <cstdint>
#include <string>
#include <vector>

#include "pcdist/cloud.hpp"
#include "pcdist/upsampler/config.hpp"
#include "pcdist/upsampler/scan_upsampler.hpp"

namespace pcdist::upsampler {

/// Upsamples a whole low-resolution scan 2x with the model file `model`: set_threads(threads), then
/// open_upsampler(model)->upsample(scan, ring, stats) (open_upsampler.hpp). A patch network
/// (PatchNetworkUpsampler) tiles the scan as follows. The scan is covered by patches of the model's n points (centre:
/// the next uncovered point in a seeded order, members: its n nearest points, in scan order), so patches
/// overlap. Each patch is normalised by its own centroid and radius (normalizer_of, input_normalizer.hpp: the
/// normalisation training and evaluation give the network) and run through the network, whose output is
/// mapped back to metres with the same normaliser; every input point is owned by the patch whose centre is
/// nearest to it, and its two outputs (network rows 2j, 2j+1 of its position j) are taken from that patch
/// only. Output rows 2i, 2i+1 come from input row i: exactly 2 N points. For N = n the one patch is the
/// whole scan in its order, so the output is what `eval` predicts for a pair with these input points.
/// PU-Net and PU-GAN (absolute coordinates, rows not tied to input points): each output point is kept by the
/// patch that owns its nearest input point, and when more than 2 N are kept, farthest point sampling keeps
/// 2 N of them (PU-GAN's own way of fixing the count); at most 2 N points.
/// An autoencoder (fcae) is refused. A ring-refiner checkpoint (ring_refiner.hpp) upsamples as refine_scan
/// does: N + new points, not 2N.
/// A model of base interp gets each point's interp partner (interp_partners, dataset.hpp) computed on the
/// whole scan, as in training.
/// @param scan N by 3, metres, N >= n
/// @param ring N ring ids (e.g. lidar::assign_rings), needed by base-interp models; may be empty otherwise
/// @param stats if not null, receives patch and point counts and the wall time of the upsampling (the
///   model's loading excluded)
/// @param threads torch / OpenMP threads (set_threads); 0: all cores
/// @return 2N by 3, metres
/// @throws std::runtime_error for a scan with fewer points than the model's patch size, or a model that
///   cannot be loaded (checkpoint.hpp); std::invalid_argument naming ScanUpsampler::upsample for a
///   non-finite scan
Cloud upsample_scan(const std::string& model, const Cloud& scan, const std::vector<int>& ring, UpsampleStats* stats = nullptr,
                    int threads = 0);

/// The native patch protocol (lidar/patch_partition.hpp): the scan is partitioned into non-overlapping patches
/// of `patch_points` points (the paper's 4096), each patch into tiles of the model's n points, and the network
/// is run on every tile alone, as in training (PatchNetworkUpsampler::upsample_tiles): no overlap, no merge
/// rule. Returns per patch (partition_patches' order) the outputs of its tiles stacked in tile order:
/// 2 patch_points by 3, metres (PU-Net and PU-GAN: their 2n points per tile, not tied to input rows).
/// @param upsampler open_upsampler's model; @param scan N by 3, N >= patch_points; @param ring as upsample_scan
/// @throws std::invalid_argument naming pcdist::upsampler::upsample_native_patches for a model that takes
///   whole scans (a ring refiner, a baseline) or an autoencoder, or a patch size that is not a multiple of n;
///   what partition_patches and upsample_tiles throw.
std::vector<Cloud> upsample_native_patches(const ScanUpsampler& upsampler, const Cloud& scan, const std::vector<int>& ring,
                                           std::int64_t patch_points);

struct ForwardBenchmark {
  std::string config;
  std::int64_t points = 0;       ///< input points per patch
  double seconds = 0.0;          ///< median forward time of one patch (no gradient)
  std::int64_t parameters = 0;   ///< those inference uses (PatchModel::generator_parameters: a GAN's discriminator excluded)
  double megabytes = 0.0;        ///< float32 parameters, 10^6 bytes
  int threads = 0;
};

/// Copies a trained patch-model checkpoint without its optimiser state (what inference needs; a third of the
/// size for Adam): the same header and parameters. @throws std::runtime_error naming the file when it is not
/// a patch-model checkpoint (a ring refiner has no optimiser state to drop) or cannot be written.
void export_model(const std::string& checkpoint, const std::string& out);

/// Times the forward pass of a freshly initialised network of `config` on one `points`-point patch
/// (median of `repeats` after one warm-up).
ForwardBenchmark benchmark_forward(const UpsamplerConfig& config, std::int64_t points, int repeats = 5, int threads = 0);

}  // namespace pcdist::upsampler

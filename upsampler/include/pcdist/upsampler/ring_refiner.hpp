#pragma once
/// @file ring_refiner.hpp
/// The ring refiner: the interp baseline (lidar::upsample_rings) plus a learned correction of every new
/// point, computed from range-image quantities of the point and the kept point above it. A pointwise MLP
/// (a range-image branch), trained by direct supervision: each new point's target is the
/// nearest point of the dropped rings of the full scan.
///
/// Why: interp is exact on vertical surfaces but not on the ground, where a ring's range grows as
/// 1 / tan(elevation) (linear range interpolation overshoots by about (r_u - r_l)^2 / (2 (r_u + r_l))), and
/// the dropped beam's elevation is not the mean of its neighbours' (the HDL-64E's beams are unevenly spaced);
/// both are functions of the quantities below, which a patch network that sees centred patches cannot see.
///
/// Features of a new point n made from the upper kept point u (metres, sensor frame; r = hypot(x, y),
/// e = atan2(z, r); r_l = (r_n - (1 - t) r_u) / t is the ring below's range, exact for interp without a beam
/// table, where the new range is (1 - t) r_u + t r_l with t = j / factor the new ring's place between the kept
/// rings (2x: t = 1/2, r_l = 2 r_n - r_u); r_l = r_u at a depth jump):
///   [log r_n, log r_u, (r_u - r_l) / r_n, 10 e_n, 100 (e_u - e_n), z_u - z_n, z_n]   (r clamped to >= 0.1 m),
/// standardised with the training set's mean and standard deviation (stored in the checkpoint).
/// Output: the offset in the point's local frame (radial, tangential, vertical), metres:
///   n' = n + o_0 (cos a, sin a, 0) + o_1 (-sin a, cos a, 0) + o_2 (0, 0, 1),   a = atan2(y_n, x_n).
/// Network: Linear(7, H) ReLU Linear(H, H) ReLU Linear(H, 3), the last layer zero-initialised, so the untrained
/// refiner is exactly interp.
/// Losses (RingRefinerOptions::loss):
///   huber (default, direct supervision): Huber (smooth L1, beta huber_m) between the predicted and the target
///     offset, over new points whose target lies within max_match_m;
///   a set loss, any metric of metric_specs() (cd, emd, swd, sinkhorn, hd, ...): the metric between the refined
///     new points of a patch and the dropped-ring points of the same patch, unordered (no target per point), the
///     mean over patches_per_step patches per step. A patch is one block of patch_rings consecutive dropped
///     rings times one azimuth sector of 360 / patch_sectors degrees; new points belong to it by their ring id
///     and interp's azimuth. Metrics that need equal sizes (emd) get a random subset of the larger side each step.
/// The k x task (factor 2, 4, 8): one ring in k kept, k - 1 new rings between kept rings (interp's, t = j / k); a
/// refiner is trained for one factor, which its checkpoint records ("factor"; absent: 2) and applies.
/// Every epoch is scored on the validation scans by the same rule whatever the loss: F-score at 0.1 m of the
/// refined new points against the dropped-ring points (precision: new points within 0.1 m of one; recall:
/// dropped points within 0.1 m of a new point). The checkpoint keeps the best epoch (epoch 0: interp), and
/// training stops after `patience` epochs without a better one. Torch-free interface.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pcdist/cloud.hpp"
#include "pcdist/lidar/ring_upsampling.hpp"
#include "pcdist/metrics/metric_spec.hpp"
#include "pcdist/upsampler/dataset.hpp"
#include "pcdist/upsampler/scan_upsampler.hpp"

namespace pcdist::upsampler {

inline constexpr int kRingRefinerFeatures = 7;
/// The "format" of a ring-refiner checkpoint's header.
inline constexpr const char* kRingRefinerFormat = "pcdist-ring-refiner-1";

struct CheckpointFile;  // checkpoint.hpp
using RefinerFeatures = Eigen::Matrix<float, Eigen::Dynamic, kRingRefinerFeatures, Eigen::RowMajor>;

/// The features (file comment) of the new points of `up`, an interp upsampling of `low`: up.new_points rows,
/// in the order of up.points' rows N, N + 1, ...; t from up.fraction (empty: 1/2, the 2x task).
RefinerFeatures refiner_features(const Cloud& low, const lidar::RingUpsampling& up);

/// One scan's training samples: the interp upsampling of its kept rings (ring id mod factor = 0), and for each
/// new point its target offset in the local frame (the nearest point of the dropped rings minus the new point)
/// and whether that target is within max_match_m.
struct RefinerSamples {
  RefinerFeatures features;
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> target;  ///< local-frame offsets, metres
  std::vector<char> matched;
  Cloud made;                   ///< the new points (interp), in the order of features' rows
  std::vector<int> made_ring;   ///< their ring ids (the dropped ring each lies on)
  Cloud dropped;                ///< the points of the dropped rings (the truth)
  std::vector<int> dropped_ring;
};
/// @throws std::invalid_argument naming the scan when it has no point on a kept or on a dropped ring or interp
///   makes no point, and for a factor other than 2, 4, 8.
RefinerSamples refiner_samples(const ScanData& scan, double max_match_m, int factor = 2);

struct RingRefinerOptions {
  DataSpec data;
  std::string loss = "huber";  ///< huber, or a metric_specs() name (a set loss per patch; file comment)
  std::map<std::string, metrics::OptionValue> loss_options;  ///< the set loss's options over its defaults
  int patch_rings = 4;         ///< set loss: a patch spans 2 patch_rings ring ids (2x: patch_rings dropped rings)
  int patch_sectors = 32;      ///< set loss: azimuth sectors per turn
  int patches_per_step = 8;    ///< set loss: patches per optimiser step
  int patience = 0;            ///< stop after this many epochs without a better validation F-score (0: never)
  int factor = 2;              ///< the k x task it is trained for (2, 4, 8; file comment)
  std::string out;         ///< MODEL.pt (written atomically after every epoch)
  std::string log;         ///< JSON lines; empty: out + ".jsonl"
  std::uint64_t seed = 0;  ///< weights and sample order
  int epochs = 40;
  int batch = 256;
  double learning_rate = 1e-3;  ///< Adam, cosine decay to 5 % over the run
  int hidden = 64;
  double huber_m = 0.05;
  double max_match_m = 1.0;
  int threads = 1;
  std::function<void(const std::string&)> progress;
};

struct RingRefinerSummary {
  int epochs = 0;
  std::int64_t steps = 0, train_samples = 0, val_samples = 0;
  double val_within_interp = 0.0;   ///< held-out new points within 0.1 m of their target, interp (epoch 0)
  double val_within = 0.0;          ///< the same, the last epoch
  double val_f_interp = 0.0;        ///< validation F-score at 0.1 m of the new points (file comment), interp
  double val_f = 0.0;               ///< the same, the best epoch (the one saved)
  int best_epoch = 0;               ///< 0: no epoch beat interp on validation (the saved refiner is interp)
  double last_loss = 0.0, seconds = 0.0;
};

/// Trains a refiner on the training scans of options.data, validating on its held-out scans every epoch.
/// Log: a "start" line (model "ring_refiner", revision, data, splits, seed, loss, options, sample and patch
/// counts), an epoch-0 line (interp: val_loss, val_within_0.1, val_precision, val_recall, val_f), then per epoch
/// {epoch, step, loss, lr, val_loss, val_within_0.1, val_precision, val_recall, val_f, best, seconds,
/// steps_per_second}, and a "stop" line {best_epoch, val_f, reason}.
/// @throws std::invalid_argument for options out of range (naming the option) or an unknown loss; what
///   load_scans, refiner_samples and the metric's option validation throw.
RingRefinerSummary train_ring_refiner(const RingRefinerOptions& options);

/// True when `path` is a ring-refiner checkpoint (false for anything else, including unreadable files).
bool is_ring_refiner(const std::string& path);

/// The refiner of an opened checkpoint (checkpoint.hpp; what open_upsampler returns for one) as a
/// ScanUpsampler: interp at the checkpoint's factor on the scan with its rings, then the refiner's correction of every new point:
/// N + new points by 3 (the input first, as lidar::upsample_rings orders them); it takes whole scans only.
/// @throws std::runtime_error naming the file when it is not a ring-refiner checkpoint or its header or
///   parameters are bad.
std::unique_ptr<ScanUpsampler> load_ring_refiner(CheckpointFile& file);

/// set_threads(threads), then the refiner in file `model` (load_ring_refiner) on `low`.
/// @throws std::runtime_error naming the file when it is not a ring-refiner checkpoint; what upsample_rings
///   throws for bad scans.
Cloud refine_scan(const std::string& model, const Cloud& low, const std::vector<int>& ring, UpsampleStats* stats = nullptr,
                  int threads = 1);

}  // namespace pcdist::upsampler

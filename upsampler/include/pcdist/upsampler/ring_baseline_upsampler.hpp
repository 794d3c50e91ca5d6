#pragma once
/// @file ring_baseline_upsampler.hpp
/// The non-learned rows of every upsampling table as a ScanUpsampler: lidar::upsample_rings (duplicate,
/// interp, midpoint) with fixed options. Torch-free (the core `pcdist` runs it in `upsample baseline`).

#include <vector>

#include "pcdist/lidar/ring_upsampling.hpp"
#include "pcdist/upsampler/scan_upsampler.hpp"

namespace pcdist::upsampler {

class RingBaselineUpsampler final : public ScanUpsampler {
 public:
  /// @param options what upsample_rings is run with (a beam table it points to must outlive this)
  explicit RingBaselineUpsampler(const lidar::RingUpsampleOptions& options = {});

  /// upsample_rings(scan, ring, options) with its bookkeeping (per output point: ring id and source point).
  [[nodiscard]] lidar::RingUpsampling upsample_rings(const Cloud& scan, const std::vector<int>& ring) const;

  /// upsample_rings(scan, ring).points: N + new points by 3, the input first.
  Cloud upsample(const Cloud& scan, const std::vector<int>& ring, UpsampleStats* stats = nullptr) const override;

  /// name "baseline: input duplicated" (duplicate) or "baseline: interp" / "baseline: midpoint"; any n;
  /// pairs only for duplicate.
  [[nodiscard]] UpsamplerInfo info() const override;

  /// duplicate: each input point twice, rows 2j and 2j + 1 = input row j. The others need the scan's rings,
  /// which a pair has not: the default's refusal.
  [[nodiscard]] Cloud upsample_pair(const std::vector<PatchPair>& pairs, std::size_t index) const override;

 private:
  lidar::RingUpsampleOptions options_;
};

}  // namespace pcdist::upsampler

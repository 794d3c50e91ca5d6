// THE list of metrics (metric_spec.hpp). Adding a metric: its files and one line here.

#include "pcdist/metrics/auction_emd.hpp"
#include "pcdist/metrics/chamfer.hpp"
#include "pcdist/metrics/emd_exact.hpp"
#include "pcdist/metrics/hausdorff.hpp"
#include "pcdist/metrics/metric_spec.hpp"
#include "pcdist/metrics/sinkhorn.hpp"
#include "pcdist/metrics/sliced_gromov_wasserstein.hpp"
#include "pcdist/metrics/sliced_wasserstein.hpp"

namespace pcdist::metrics {

const std::vector<MetricSpec>& metric_specs() {
  static const std::vector<MetricSpec> specs = {
      chamfer_spec(), hausdorff_spec(), auction_emd_spec(), emd_exact_spec(),
      sinkhorn_spec(), sliced_wasserstein_spec(), sliced_gromov_wasserstein_spec(),
  };
  return specs;
}

}  // namespace pcdist::metrics

// Every metric of pcdist between two point files, through the metric specs (one loop serves every metric,
// present and future). The clouds are cut to the same size so that the metrics of a bijection apply.
//   pcdist_example A B      A, B: point files (.bin .ply .pcd .xyz .txt .npy)

#include <algorithm>
#include <cstdio>
#include <exception>

#include <pcdist/lidar/point_file.hpp>
#include <pcdist/metrics/metric_spec.hpp>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: pcdist_example A B\n");
    return 2;
  }
  try {
    pcdist::Cloud x = pcdist::lidar::read_cloud(argv[1]);
    pcdist::Cloud y = pcdist::lidar::read_cloud(argv[2]);
    const Eigen::Index n = std::min<Eigen::Index>({x.rows(), y.rows(), 4096});
    x.conservativeResize(n, 3);  // the first n points of each: enough for an example
    y.conservativeResize(n, 3);
    for (const auto& spec : pcdist::metrics::metric_specs()) {
      if (!spec.in_default_set) continue;  // emd_exact is O(n^3), a validation tool
      const auto out = spec.evaluate(x, y);
      std::printf("%-10s %.6g (%s)\n", spec.name.c_str(), out.value, std::string(pcdist::metrics::to_string(out.status)).c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pcdist_example: %s\n", e.what());
    return 2;
  }
  return 0;
}

#include "example_clouds.hpp"

#include <cmath>
#include <numbers>
#include <random>

namespace pcdist::cli {
namespace {

constexpr int kRings = 16;
constexpr int kPointsPerRing = 128;

}  // namespace

Cloud example_patch() {
  Cloud cloud(kRings * kPointsPerRing, 3);
  for (int ring = 0; ring < kRings; ++ring) {
    // beams fanning down from a 1.73 m mount hit the road at growing distances
    const double elevation = -(8.0 + 0.5 * ring) * std::numbers::pi / 180.0;
    for (int c = 0; c < kPointsPerRing; ++c) {
      const double azimuth = (-20.0 + 40.0 * c / (kPointsPerRing - 1)) * std::numbers::pi / 180.0;
      double range = 1.73 / std::sin(-elevation);
      double x = range * std::cos(elevation) * std::cos(azimuth);
      double y = range * std::cos(elevation) * std::sin(azimuth);
      double z = -1.73 + 0.01 * y;  // slight camber
      if (x > 7.0 && x < 9.0 && y > -1.0 && y < 1.0) {  // a box: the beam stops at its front face
        range = 7.0 / (std::cos(elevation) * std::cos(azimuth));
        x = 7.0;
        y = range * std::cos(elevation) * std::sin(azimuth);
        z = range * std::sin(elevation);
      }
      const int i = ring * kPointsPerRing + c;
      cloud(i, 0) = static_cast<float>(x);
      cloud(i, 1) = static_cast<float>(y);
      cloud(i, 2) = static_cast<float>(z);
    }
  }
  return cloud;
}

Cloud example_patch_jittered() {
  Cloud cloud = example_patch();
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0.0, 0.02);
  for (Eigen::Index i = 0; i < cloud.rows(); ++i)
    for (int k = 0; k < 3; ++k) cloud(i, k) = static_cast<float>(cloud(i, k) + noise(rng));
  return cloud;
}

}  // namespace pcdist::cli

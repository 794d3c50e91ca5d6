// A downstream program of the installed pcdist package: Chamfer distance of two 3-point clouds
// against its hand-computed value, a .ply written and read back through pcdist::lidar, and a
// rotation through pcdist::perturb. Built with examples/cpp without -march (tests/package/test_install.sh),
// so it also checks that Eigen objects allocated on one side are freed on the other (the library's alignment).
//   pcdist_consumer SCRATCH_DIR     exit 0: every check passed; 1: a check failed (named on stderr)

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>

#include <pcdist/cloud.hpp>
#include <pcdist/lidar/point_file.hpp>
#include <pcdist/metrics/chamfer.hpp>
#include <pcdist/perturb/rotation.hpp>

namespace {

int failures = 0;

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "pcdist_consumer: FAIL: %s\n", what);
    ++failures;
  }
}

bool near(double a, double b) { return std::abs(a - b) <= 1e-12; }

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: pcdist_consumer SCRATCH_DIR\n");
    return 2;
  }
  try {
    pcdist::Cloud x(3, 3), y(3, 3);
    x << 0, 0, 0,  //
        1, 0, 0,   //
        0, 2, 0;
    y << 0, 0, 2,  //
        1, 0, 0,   //
        0, 3, 0;
    // squared nearest distances by hand: x -> y: 1 (to (1,0,0)), 0, 1 (to (0,3,0)): forward 2/3;
    // y -> x: 4 (to the origin), 0, 1 (to (0,2,0)): backward 5/3; CD = 7/3
    const auto cd = pcdist::metrics::chamfer(x, y);
    check(near(cd.forward, 2.0 / 3.0), "chamfer forward = 2/3");
    check(near(cd.backward, 5.0 / 3.0), "chamfer backward = 5/3");
    check(near(cd.value, 7.0 / 3.0), "chamfer value = 7/3");

    // written here, read back by the library (its allocation, freed here): the same floats
    const std::filesystem::path ply = std::filesystem::path(argv[1]) / "consumer_cloud.ply";
    pcdist::lidar::PointFile file;
    file.points = y;
    pcdist::lidar::write_point_file(ply, file);
    pcdist::Cloud back = pcdist::lidar::read_cloud(ply);
    check(back.rows() == 3 && (back.array() == y.array()).all(), "ply round trip keeps the points");
    back.resize(1000, 3);  // reallocates the library's buffer here
    back.setZero();

    // 90 degrees counter-clockwise about the z axis through the origin: (x, y, z) -> (-y, x, z)
    const pcdist::Cloud turned = pcdist::perturb::rotate(x, {.degrees = 90.0, .pivot = pcdist::perturb::Pivot::origin});
    pcdist::Cloud expected(3, 3);
    expected << 0, 0, 0,  //
        0, 1, 0,          //
        -2, 0, 0;
    check(turned.rows() == 3 && (turned - expected).cwiseAbs().maxCoeff() <= 1e-6f, "rotate 90 degrees about z");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pcdist_consumer: FAIL: %s\n", e.what());
    return 1;
  }
  if (failures == 0) std::printf("pcdist_consumer: ok (chamfer 7/3, ply round trip, rotation)\n");
  return failures == 0 ? 0 : 1;
}

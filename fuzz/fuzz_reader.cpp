// libFuzzer target for one point-file reader: feeds the input to pcdist::lidar::read_point_buffer.
// Built once per format by fuzz/build.sh with -DPCDIST_FUZZ_FORMAT=<bin|ply|pcd|xyz|npy>.
// Expected outcomes: a PointFile, or std::runtime_error / std::invalid_argument. Anything else
// (a crash, a sanitizer report, another exception such as std::bad_alloc, a hang) is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string_view>

#include "pcdist/lidar/point_file.hpp"

#define PCDIST_STR2(x) #x
#define PCDIST_STR(x) PCDIST_STR2(x)

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pcdist::lidar;
  static const FileFormat format = parse_file_format(PCDIST_STR(PCDIST_FUZZ_FORMAT));
  std::string_view bytes(reinterpret_cast<const char*>(data), size);
  ReadOptions options{.format = format};
  if (format == FileFormat::bin) {
    // the first byte picks the record size (3..10 floats), the rest is the file
    if (bytes.empty()) return 0;
    options.bin_fields = 3 + static_cast<unsigned char>(bytes[0]) % 8;
    bytes.remove_prefix(1);
  }
  try {
    const PointFile f = read_point_buffer(bytes, options, "fuzz." PCDIST_STR(PCDIST_FUZZ_FORMAT));
    // invariants of a successful read
    if (f.points.rows() == 0 || f.extras.rows() != f.points.rows() ||
        static_cast<std::size_t>(f.extras.cols()) != f.extra_names.size()) {
      std::abort();
    }
    for (Eigen::Index i = 0; i < f.points.rows(); ++i)
      for (int k = 0; k < 3; ++k)
        if (!std::isfinite(f.points(i, k))) std::abort();
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}

#include "point_read_flags.hpp"

#include <memory>

#include <fmt/format.h>

#include "pcdist/lidar/range_projection.hpp"
#include "usage_error.hpp"

namespace pcdist::cli {

void add_point_read_flags(CLI::App* command, PointReadFlags& flags, bool add_fields) {
  if (add_fields)
    command->add_option("--fields", flags.fields, "Floats per point in .bin files (KITTI 4, nuScenes 5); a file of another size is refused")
        ->capture_default_str();
  command->add_option("--ring-field", flags.ring_field,
                      "Column of the point records holding ring ids (0-based, x y z = 0 1 2; e.g. 4 for nuScenes' x y z intensity ring)");
  command->add_option("--range-image", flags.range_image,
                      "Read .npy inputs as H x W range images of this projection: kitti (64 x 1024), hdl64, waymo64, hdl32, or a "
                      "JSON beam table (docs/lidar.md)");
}

lidar::ReadOptions read_options(const PointReadFlags& flags, std::string_view command) {
  if (flags.fields < 3 || flags.fields > 4096)
    throw UsageError(fmt::format("--fields must be between 3 and 4096 (x y z first), got {}", flags.fields));
  if (flags.ring_field != -1 && flags.ring_field < 3)
    throw UsageError(fmt::format("--ring-field must be >= 3 (columns 0 1 2 are x y z), got {}", flags.ring_field));
  lidar::ReadOptions o;
  o.bin_fields = flags.fields;
  o.ring_field = flags.ring_field;
  if (!flags.range_image.empty())
    o.range_image = std::make_shared<const lidar::RangeProjection>(lidar::range_projection(flags.range_image));
  o.warn = [who = std::string(command)](const std::string& message) { fmt::print(stderr, "pcdist {}: warning: {}\n", who, message); };
  return o;
}

}  // namespace pcdist::cli

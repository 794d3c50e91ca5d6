// .pcd — reader arrives in the next step.
#include "point_file_internal.hpp"

namespace pcdist::lidar::detail {

PointFile read_pcd(std::string_view, std::string_view name) { fail(name, "byte 0", ".pcd files are not supported yet"); }

}  // namespace pcdist::lidar::detail

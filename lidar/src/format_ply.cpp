// .ply — reader arrives in the next step.
#include "point_file_internal.hpp"

namespace pcdist::lidar::detail {

PointFile read_ply(std::string_view, std::string_view name) { fail(name, "byte 0", ".ply files are not supported yet"); }
std::string encode_ply(const PointFile&) { throw std::runtime_error("writing .ply is not supported yet"); }
}  // namespace pcdist::lidar::detail

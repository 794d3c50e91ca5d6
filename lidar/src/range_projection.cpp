// Points <-> H x W range images (range_projection.hpp): presets, JSON beam tables, the projection, .npy I/O.
#include "pcdist/lidar/range_projection.hpp"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "point_file_internal.hpp"

namespace pcdist::lidar {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

/// Half the spacing of the beams next to row `row` outward (the top's upper / the bottom's lower margin).
double half_spacing(const BeamTable& t, int row) {
  const int n = t.beams();
  if (n == 1) return std::numbers::pi / 2;
  const int other = row == 0 ? 1 : n - 2;
  return 0.5 * std::abs(t.elevation_rad[static_cast<std::size_t>(row)] - t.elevation_rad[static_cast<std::size_t>(other)]);
}

}  // namespace

RangeProjection range_projection_by_name(std::string_view name) {
  if (name == "kitti") {
    BeamTable t{.name = "kitti", .elevation_rad = {}, .columns = 1024, .mount_height_m = 1.73, .max_range_m = 120.0};
    for (int r = 0; r < 64; ++r) t.elevation_rad.push_back((2.0 - r * 26.8 / 63.0) * kDeg);
    return {std::move(t), AzimuthDirection::counterclockwise};
  }
  if (name == "hdl64" || name == "waymo64" || name == "hdl32") return {beam_table_by_name(name), AzimuthDirection::counterclockwise};
  throw std::invalid_argument(
      fmt::format("range projection: unknown name '{}' (known: kitti, hdl64, waymo64, hdl32, or a .json file)", name));
}

RangeProjection range_projection_from_json(std::string_view text, std::string_view name) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(fmt::format("{}: not JSON: {}", name, e.what()));
  }
  if (!j.is_object()) throw std::invalid_argument(fmt::format("{}: expected a JSON object", name));
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& key = it.key();
    if (key != "elevations_deg" && key != "width" && key != "azimuth" && key != "max_range_m" && key != "name")
      throw std::invalid_argument(fmt::format(
          "{}: unknown key '{}' (known: elevations_deg, width, azimuth, max_range_m, name)", name, key));
  }
  if (!j.contains("elevations_deg") || !j["elevations_deg"].is_array())
    throw std::invalid_argument(fmt::format("{}: needs \"elevations_deg\": an array of degrees, top beam first", name));
  RangeProjection p;
  p.beams.name = std::string(name);  // validate_beam_table's messages name the file
  p.beams.columns = 1024;
  p.beams.max_range_m = 120.0;
  for (const auto& e : j["elevations_deg"]) {
    if (!e.is_number()) throw std::invalid_argument(fmt::format("{}: elevations_deg holds a non-number {}", name, e.dump()));
    p.beams.elevation_rad.push_back(e.get<double>() * kDeg);
  }
  if (j.contains("width")) {
    if (!j["width"].is_number_integer()) throw std::invalid_argument(fmt::format("{}: width must be an integer", name));
    p.beams.columns = j["width"].get<int>();
  }
  if (j.contains("max_range_m")) {
    if (!j["max_range_m"].is_number()) throw std::invalid_argument(fmt::format("{}: max_range_m must be a number", name));
    p.beams.max_range_m = j["max_range_m"].get<double>();
  }
  if (j.contains("azimuth")) {
    const auto a = j["azimuth"].is_string() ? j["azimuth"].get<std::string>() : j["azimuth"].dump();
    if (a == "counterclockwise") p.azimuth = AzimuthDirection::counterclockwise;
    else if (a == "clockwise") p.azimuth = AzimuthDirection::clockwise;
    else throw std::invalid_argument(fmt::format("{}: azimuth must be \"counterclockwise\" or \"clockwise\", got {}", name, a));
  }
  validate_beam_table(p.beams);
  if (j.contains("name")) {
    if (!j["name"].is_string()) throw std::invalid_argument(fmt::format("{}: name must be a string", name));
    p.beams.name = j["name"].get<std::string>();
  }
  return p;
}

RangeProjection range_projection(std::string_view spec) {
  if (!ends_with(spec, ".json")) return range_projection_by_name(spec);
  const std::string path(spec);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open: {}", path, std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  return range_projection_from_json(text.str(), path);
}

int projection_column(const RangeProjection& p, double azimuth_rad) {
  const int w = p.width();
  const double s = p.azimuth == AzimuthDirection::counterclockwise ? 1.0 : -1.0;
  const double u = 0.5 * w + s * azimuth_rad * w / (2.0 * std::numbers::pi);
  int c = static_cast<int>(std::floor(u)) % w;
  if (c < 0) c += w;
  return c;
}

double column_azimuth(const RangeProjection& p, int column) {
  const int w = p.width();
  const double s = p.azimuth == AzimuthDirection::counterclockwise ? 1.0 : -1.0;
  return s * (column + 0.5 - 0.5 * w) * 2.0 * std::numbers::pi / w;
}

Eigen::Index ProjectedImage::hits() const {
  Eigen::Index n = 0;
  for (const float r : range) n += r > 0.0f;
  return n;
}

ProjectedImage project_to_range_image(const Cloud& points, const RangeProjection& p) {
  constexpr const char* fn = "pcdist::lidar::project_to_range_image";
  try {
    validate_beam_table(p.beams);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: {}", fn, e.what()));
  }
  const int h = p.height(), w = p.width();
  const auto& e = p.beams.elevation_rad;
  ProjectedImage img;
  img.height = h;
  img.width = w;
  img.points = points.rows();
  img.range.assign(static_cast<std::size_t>(h) * static_cast<std::size_t>(w), 0.0f);
  const double top = e.front() + half_spacing(p.beams, 0), bottom = e.back() - half_spacing(p.beams, h - 1);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const double x = points(i, 0), y = points(i, 1), z = points(i, 2);
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
      throw std::invalid_argument(fmt::format("{}: point {} is not finite", fn, i));
    const double range = std::sqrt(x * x + y * y + z * z);
    if (!(range > 0.0) || range > p.beams.max_range_m) { ++img.beyond_range; continue; }
    const double elevation = std::atan2(z, std::hypot(x, y));
    if (elevation > top || elevation < bottom) { ++img.outside; continue; }
    const int row = nearest_beam(p.beams, elevation);
    const std::size_t cell = static_cast<std::size_t>(row) * static_cast<std::size_t>(w) +
                             static_cast<std::size_t>(projection_column(p, std::atan2(y, x)));
    const auto r = static_cast<float>(range);
    if (img.range[cell] > 0.0f) {
      ++img.collisions;
      if (!(r < img.range[cell])) continue;
    }
    img.range[cell] = r;
  }
  return img;
}

PointFile points_from_range_image(const std::vector<float>& range, int height, int width, const RangeProjection& p,
                                  std::string_view name) {
  if (height != p.height() || width != p.width())
    throw std::invalid_argument(fmt::format("{}: range image is {} x {} but the projection {} is {} x {}", name, height, width,
                                            p.beams.name, p.height(), p.width()));
  if (range.size() != static_cast<std::size_t>(height) * static_cast<std::size_t>(width))
    throw std::invalid_argument(fmt::format("{}: {} values for a {} x {} image", name, range.size(), height, width));
  std::vector<std::array<float, 4>> out;
  for (int row = 0; row < height; ++row) {
    const double e = p.beams.elevation_rad[static_cast<std::size_t>(row)];
    for (int c = 0; c < width; ++c) {
      const float r = range[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(c)];
      if (!(r > 0.0f) || !std::isfinite(r)) continue;
      const double a = column_azimuth(p, c);
      out.push_back({static_cast<float>(r * std::cos(e) * std::cos(a)), static_cast<float>(r * std::cos(e) * std::sin(a)),
                     static_cast<float>(r * std::sin(e)), static_cast<float>(row)});
    }
  }
  if (out.empty()) throw std::runtime_error(fmt::format("{}: range image has no return (no pixel > 0)", name));
  PointFile f;
  const auto n = static_cast<Eigen::Index>(out.size());
  f.points.resize(n, 3);
  f.extras.resize(n, 1);
  f.extra_names = {"ring"};
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& v = out[static_cast<std::size_t>(i)];
    f.points.row(i) << v[0], v[1], v[2];
    f.extras(i, 0) = v[3];
  }
  return f;
}

void write_range_image(const std::filesystem::path& path, const ProjectedImage& image) {
  const std::string name = path.string();
  const std::string bytes = detail::encode_npy_f4(static_cast<std::size_t>(image.height), static_cast<std::size_t>(image.width), image.range);
  std::FILE* f = std::fopen(name.c_str(), "wb");
  if (!f) throw std::runtime_error(fmt::format("{}: cannot open for writing: {}", name, std::strerror(errno)));
  const std::size_t written = std::fwrite(bytes.data(), 1, bytes.size(), f);
  const bool closed = std::fclose(f) == 0;
  if (written != bytes.size() || !closed) throw std::runtime_error(fmt::format("{}: cannot write: {}", name, std::strerror(errno)));
}

namespace detail {

PointFile read_npy_range_image(std::string_view data, std::string_view name, const RangeProjection& projection) {
  const NpyMatrix m = parse_npy_matrix(data, name, [&](const NpyMatrix& h) {
    if (!h.valid || h.rows != static_cast<std::uint64_t>(projection.height()) || h.cols != static_cast<std::uint64_t>(projection.width()))
      fail(name, byte_pos(h.header_start),
           fmt::format("shape {} is not the range image of {} ({}, {}): H = beams, W = columns", h.shape, projection.beams.name,
                       projection.height(), projection.width()));
  });
  return points_from_range_image(m.values, projection.height(), projection.width(), projection, name);
}

}  // namespace detail
}  // namespace pcdist::lidar

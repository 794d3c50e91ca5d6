#include "pcdist/lidar/render.hpp"
#include "pcdist/lidar/rings.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>
#include <png.h>

namespace pcdist::lidar {

RenderView parse_render_view(std::string_view name) {
  if (name == "bev") return RenderView::bev;
  if (name == "range") return RenderView::range;
  if (name == "both") return RenderView::both;
  throw std::invalid_argument(fmt::format("unknown view '{}' (bev, range, both)", name));
}

RenderColor parse_render_color(std::string_view name) {
  if (name == "height") return RenderColor::height;
  if (name == "ring") return RenderColor::ring;
  if (name == "range") return RenderColor::range;
  throw std::invalid_argument(fmt::format("unknown colour '{}' (height, ring, range)", name));
}

std::vector<int> display_rings(const PointFile& file) {
  // one ring definition for the whole suite: the ring column, else firing order (lidar/rings.hpp)
  return assign_rings(file, RingSource::automatic).ring;
}

namespace {

using Rgb = std::array<std::uint8_t, 3>;

/// Google's turbo colour map, polynomial approximation; t in [0, 1].
Rgb turbo(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const double r = 0.13572138 + t * (4.61539260 + t * (-42.66032258 + t * (132.13108234 + t * (-152.94239396 + t * 59.28637943))));
  const double g = 0.09140261 + t * (2.19418839 + t * (4.84296658 + t * (-14.18503333 + t * (4.27729857 + t * 2.82956604))));
  const double b = 0.10667330 + t * (12.64194608 + t * (-60.58204836 + t * (110.36276771 + t * (-89.90310912 + t * 27.34824973))));
  const auto u = [](double v) { return static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(v, 0.0, 1.0))); };
  return {u(r), u(g), u(b)};
}

Rgb ring_colour(int ring) {
  static constexpr std::array<Rgb, 8> palette{{{230, 25, 75}, {60, 180, 75}, {255, 225, 25}, {0, 130, 200},
                                               {245, 130, 48}, {145, 30, 180}, {70, 240, 240}, {240, 50, 230}}};
  return palette[static_cast<std::size_t>(((ring % 8) + 8) % 8)];
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

struct Canvas {
  Image& img;
  int x0, y0, w, h;  // sub-rectangle
  void fill(int x, int y, int dx, int dy, const Rgb& c) const {
    for (int yy = std::max(0, y); yy < std::min(h, y + dy); ++yy)
      for (int xx = std::max(0, x); xx < std::min(w, x + dx); ++xx) {
        const auto p = (static_cast<std::size_t>(y0 + yy) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x0 + xx)) * 3;
        img.rgb[p] = c[0];
        img.rgb[p + 1] = c[1];
        img.rgb[p + 2] = c[2];
      }
  }
};

std::vector<Rgb> point_colours(const PointFile& f, const std::vector<int>& ring, RenderColor mode) {
  const Eigen::Index n = f.points.rows();
  std::vector<Rgb> out(static_cast<std::size_t>(n));
  if (mode == RenderColor::ring) {
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = ring_colour(ring[i]);
    return out;
  }
  std::vector<double> v(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
    v[static_cast<std::size_t>(i)] = mode == RenderColor::height ? f.points(i, 2) : f.points.row(i).cast<double>().norm();
  double lo = mode == RenderColor::height ? quantile(v, 0.02) : 0.0;
  double hi = mode == RenderColor::height ? quantile(v, 0.98) : *std::max_element(v.begin(), v.end());
  if (!(hi > lo)) hi = lo + 1.0;
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = turbo((v[i] - lo) / (hi - lo));
  return out;
}

void draw_bev(const PointFile& f, const std::vector<Rgb>& col, const Canvas& cv) {
  const Eigen::Index n = f.points.rows();
  std::vector<double> xs(static_cast<std::size_t>(n)), ys(xs.size());
  for (Eigen::Index i = 0; i < n; ++i) {
    xs[static_cast<std::size_t>(i)] = f.points(i, 0);
    ys[static_cast<std::size_t>(i)] = f.points(i, 1);
  }
  const double xlo = quantile(xs, 0.005), xhi = quantile(xs, 0.995), ylo = quantile(ys, 0.005), yhi = quantile(ys, 0.995);
  const double dx = std::max(xhi - xlo, 1e-3), dy = std::max(yhi - ylo, 1e-3);
  const double scale = 0.96 * std::min(cv.w / dy, cv.h / dx);
  const double cx = 0.5 * (xlo + xhi), cy = 0.5 * (ylo + yhi);
  const int dot = n < 20000 && cv.w >= 512 ? 2 : 1;
  // low points first so tall structure stays visible
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
  std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return f.points(a, 2) < f.points(b, 2); });
  for (const Eigen::Index i : order) {
    const int px = static_cast<int>(std::floor(cv.w / 2.0 - (f.points(i, 1) - cy) * scale));
    const int py = static_cast<int>(std::floor(cv.h / 2.0 - (f.points(i, 0) - cx) * scale));
    cv.fill(px, py, dot, dot, col[static_cast<std::size_t>(i)]);
  }
}

void draw_range(const PointFile& f, const std::vector<int>& ring, const std::vector<Rgb>& col, const Canvas& cv) {
  const Eigen::Index n = f.points.rows();
  std::vector<double> az(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) az[static_cast<std::size_t>(i)] = std::atan2(f.points(i, 1), f.points(i, 0));
  double lo = *std::min_element(az.begin(), az.end()), hi = *std::max_element(az.begin(), az.end());
  if (hi - lo > 1.7 * std::numbers::pi) {
    lo = -std::numbers::pi;
    hi = std::numbers::pi;
  }
  if (!(hi > lo)) hi = lo + 1e-3;
  const int r0 = *std::min_element(ring.begin(), ring.end()), r1 = *std::max_element(ring.begin(), ring.end());
  const int rows = r1 - r0 + 1;
  const double row_h = static_cast<double>(cv.h) / rows;
  // horizontal cell: about one azimuth step of a 2048-column sensor
  const double step = 2.0 * std::numbers::pi / 2048.0;
  const int cell_w = std::max(1, static_cast<int>(std::ceil(cv.w * step / (hi - lo))));
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const int px = static_cast<int>(std::floor((hi - az[k]) / (hi - lo) * (cv.w - cell_w)));  // +y (left) on the left
    const int py = static_cast<int>(std::floor((ring[k] - r0) * row_h));
    cv.fill(px, py, cell_w, std::max(1, static_cast<int>(std::ceil(row_h))), col[k]);
  }
}

}  // namespace

Image render_scan(const PointFile& file, const RenderOptions& o) {
  if (file.points.rows() == 0) throw std::invalid_argument("render_scan: empty cloud");
  const int w = o.width;
  int h = o.height;
  if (h == 0) h = o.view == RenderView::bev ? w : o.view == RenderView::range ? std::max(16, w / 4) : w + w / 4;
  if (w < 16 || w > 8192 || h < 16 || h > 8192)
    throw std::invalid_argument(fmt::format("render_scan: image size {}x{} outside 16..8192", w, h));
  Image img{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3, 0)};
  const std::vector<int> ring = display_rings(file);
  const std::vector<Rgb> col = point_colours(file, ring, o.color);
  switch (o.view) {
    case RenderView::bev: draw_bev(file, col, Canvas{img, 0, 0, w, h}); break;
    case RenderView::range: draw_range(file, ring, col, Canvas{img, 0, 0, w, h}); break;
    case RenderView::both: {
      const int range_h = std::max(8, h / 5);
      draw_bev(file, col, Canvas{img, 0, 0, w, h - range_h - 2});
      Canvas{img, 0, h - range_h - 2, w, 2}.fill(0, 0, w, 2, Rgb{90, 90, 90});
      draw_range(file, ring, col, Canvas{img, 0, h - range_h, w, range_h});
      break;
    }
  }
  return img;
}

void write_png(const std::filesystem::path& path, const Image& image) {
  png_image pi{};
  pi.version = PNG_IMAGE_VERSION;
  pi.width = static_cast<png_uint_32>(image.width);
  pi.height = static_cast<png_uint_32>(image.height);
  pi.format = PNG_FORMAT_RGB;
  if (!png_image_write_to_file(&pi, path.c_str(), 0, image.rgb.data(), image.width * 3, nullptr)) {
    const std::string why = pi.message[0] ? pi.message : "write failed";
    png_image_free(&pi);
    throw std::runtime_error(fmt::format("{}: cannot write PNG: {}", path.string(), why));
  }
}

}  // namespace pcdist::lidar

// Dispatcher: format names, reading a file into memory, the per-format readers, checks, writing.
#include "pcdist/lidar/point_file.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include "point_file_internal.hpp"

namespace pcdist::lidar {

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

/// FileFormat for an extension without the dot; automatic if unknown.
FileFormat format_for_extension(std::string_view ext) {
  const std::string e = lower(ext);
  if (e == "bin") return FileFormat::bin;
  if (e == "ply") return FileFormat::ply;
  if (e == "pcd") return FileFormat::pcd;
  if (e == "xyz" || e == "txt") return FileFormat::xyz;
  if (e == "npy") return FileFormat::npy;
  return FileFormat::automatic;
}

FileFormat format_for_name(std::string_view name) {
  const auto slash = name.find_last_of('/');
  const std::string_view base = slash == std::string_view::npos ? name : name.substr(slash + 1);
  const auto dot = base.find_last_of('.');
  const FileFormat f = dot == std::string_view::npos ? FileFormat::automatic : format_for_extension(base.substr(dot + 1));
  if (f == FileFormat::automatic) {
    throw std::invalid_argument(fmt::format(
        "{}: unknown point-file extension '{}' (expected .bin .ply .pcd .xyz .txt .npy, or give the format)", name,
        dot == std::string_view::npos ? std::string_view{} : base.substr(dot)));
  }
  return f;
}

/// The whole content of a file; "<path>: cannot open: <strerror>" / "cannot read" on failure.
std::string slurp(const std::filesystem::path& path) {
  const std::string name = path.string();
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(fmt::format("{}: cannot open: {}", name, std::strerror(errno)));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw std::runtime_error(fmt::format("{}: cannot open: {}", name, std::strerror(errno)));
  if (S_ISDIR(st.st_mode)) throw std::runtime_error(fmt::format("{}: cannot open: {}", name, std::strerror(EISDIR)));
  std::string data;
  if (S_ISREG(st.st_mode) && st.st_size > 0) data.reserve(static_cast<std::size_t>(st.st_size));
  char chunk[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, chunk, sizeof chunk);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(fmt::format("{}: cannot read: {}", name, std::strerror(errno)));
    }
    if (got == 0) break;
    data.append(chunk, static_cast<std::size_t>(got));
  }
  return data;
}

/// Empty clouds and NaN/Inf coordinates are errors for every format.
void check_points(const PointFile& file, std::string_view name) {
  if (file.points.rows() == 0) detail::fail(name, "empty cloud", "the file holds no points");
  static constexpr char axis[3] = {'x', 'y', 'z'};
  for (Eigen::Index i = 0; i < file.points.rows(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(file.points(i, k))) {
        detail::fail(name, fmt::format("point {}", i),
                     fmt::format("non-finite coordinate {} = {}", axis[k], file.points(i, k)));
      }
    }
  }
}

/// bin_fields must be in [3, 4096]: x y z first.
void check_bin_fields(int bin_fields, std::string_view name) {
  if (bin_fields < 3 || bin_fields > 4096) {
    throw std::invalid_argument(
        fmt::format("{}: bin_fields must be between 3 and 4096 (x y z first), got {}", name, bin_fields));
  }
}

/// The extras' shape must match their names: N by names, or no extras at all.
void check_extras(const PointFile& file, std::string_view name) {
  const std::size_t n_extra = file.extra_names.size();
  if (static_cast<std::size_t>(file.extras.cols()) != n_extra && !(n_extra == 0 && file.extras.size() == 0)) {
    throw std::invalid_argument(fmt::format("{}: extras have {} columns but {} names", name, file.extras.cols(),
                                            n_extra));
  }
  if (n_extra > 0 && file.extras.rows() != file.points.rows()) {
    throw std::invalid_argument(fmt::format("{}: extras have {} rows but there are {} points", name,
                                            file.extras.rows(), file.points.rows()));
  }
}

/// Writes `bytes` to `name`, replacing the file; "<name>: cannot open for writing / cannot write: ...".
void write_bytes(const std::string& name, const std::string& bytes) {
  std::FILE* f = std::fopen(name.c_str(), "wb");
  if (!f) throw std::runtime_error(fmt::format("{}: cannot open for writing: {}", name, std::strerror(errno)));
  const std::size_t written = std::fwrite(bytes.data(), 1, bytes.size(), f);
  const int write_errno = errno;
  const bool closed = std::fclose(f) == 0;
  if (written != bytes.size() || !closed) {
    throw std::runtime_error(fmt::format("{}: cannot write: {}", name, std::strerror(written != bytes.size() ? write_errno : errno)));
  }
}

}  // namespace

namespace detail {

PointFile from_rows(const std::vector<float>& values, std::size_t rows, std::size_t columns,
                    std::vector<std::string> extra_names) {
  PointFile file;
  const auto n = static_cast<Eigen::Index>(rows);
  const auto extra = static_cast<Eigen::Index>(columns - 3);
  file.points.resize(n, 3);
  file.extras.resize(n, extra);
  const float* v = values.data();
  for (Eigen::Index i = 0; i < n; ++i, v += columns) {
    file.points(i, 0) = v[0];
    file.points(i, 1) = v[1];
    file.points(i, 2) = v[2];
    for (Eigen::Index k = 0; k < extra; ++k) file.extras(i, k) = v[3 + k];
  }
  file.extra_names = std::move(extra_names);
  return file;
}

void append_float_records(std::string& out, const PointFile& file) {
  const Eigen::Index n_extra = static_cast<Eigen::Index>(file.extra_names.size());
  out.reserve(out.size() + static_cast<std::size_t>(file.points.rows() * (3 + n_extra) * 4));
  for (Eigen::Index i = 0; i < file.points.rows(); ++i) {
    for (int k = 0; k < 3; ++k) store_le<float>(out, file.points(i, k));
    for (Eigen::Index k = 0; k < n_extra; ++k) store_le<float>(out, file.extras(i, k));
  }
}

}  // namespace detail

FileFormat parse_file_format(std::string_view name) {
  const std::string n = lower(name);
  if (n == "auto" || n == "automatic") return FileFormat::automatic;
  const FileFormat f = format_for_extension(n.size() > 0 && n[0] == '.' ? std::string_view(n).substr(1) : n);
  if (f == FileFormat::automatic) {
    throw std::invalid_argument(
        fmt::format("unknown point-file format '{}' (expected auto, bin, ply, pcd, xyz, txt or npy)", name));
  }
  return f;
}

std::string_view to_string(FileFormat format) {
  switch (format) {
    case FileFormat::automatic: return "auto";
    case FileFormat::bin: return "bin";
    case FileFormat::ply: return "ply";
    case FileFormat::pcd: return "pcd";
    case FileFormat::xyz: return "xyz";
    case FileFormat::npy: return "npy";
  }
  return "unknown";
}

FileFormat format_from_path(const std::filesystem::path& path) { return format_for_name(path.string()); }

std::vector<std::string> point_layout_warnings(const PointFile& file, std::string_view name) {
  std::vector<std::string> out;
  for (std::size_t c = 0; c < file.extra_names.size(); ++c) {
    const auto& label = file.extra_names[c];
    if (label != "reflectance" && label != "intensity") continue;
    const auto col = file.extras.col(static_cast<Eigen::Index>(c));
    if (col.size() == 0) continue;
    const float lo = col.minCoeff(), hi = col.maxCoeff();
    if (lo < -1.0f || hi > 1000.0f)
      out.push_back(fmt::format("{}: column '{}' ranges over [{}, {}], far outside [0, 255]: is the field count right "
                                "(e.g. --fields 5 for nuScenes)?", name, label, lo, hi));
  }
  static constexpr char axis[3] = {'x', 'y', 'z'};
  const Eigen::Index n = file.points.rows();
  for (int k = 0; k < 3 && n > 0; ++k) {
    Eigen::Index small = 0, nonzero = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const float v = file.points(i, k);
      if (v >= 0.0f && v < 256.0f && v == std::floor(v)) ++small, nonzero += v != 0.0f;
    }
    if (nonzero > 0 && 10 * small >= n)
      out.push_back(fmt::format("{}: {} of {} values of coordinate {} are small integers (ring ids?): is the field count "
                                "or order right?", name, small, n, axis[k]));
  }
  return out;
}

PointFile read_point_buffer(std::string_view bytes, const ReadOptions& options, std::string_view name) {
  check_bin_fields(options.bin_fields, name);
  const FileFormat format = options.format == FileFormat::automatic ? format_for_name(name) : options.format;
  PointFile file;
  if (format == FileFormat::npy && options.range_image) {
    file = detail::read_npy_range_image(bytes, name, *options.range_image);
    check_points(file, name);
    return file;
  }
  switch (format) {
    case FileFormat::bin: file = detail::read_bin(bytes, name, options.bin_fields); break;
    case FileFormat::xyz: file = detail::read_xyz(bytes, name); break;
    case FileFormat::ply: file = detail::read_ply(bytes, name); break;
    case FileFormat::pcd: file = detail::read_pcd(bytes, name); break;
    case FileFormat::npy: file = detail::read_npy(bytes, name); break;
    case FileFormat::automatic: break;
  }
  check_points(file, name);
  if (options.ring_field >= 0) {
    const auto extra = static_cast<std::size_t>(options.ring_field) - 3;
    if (options.ring_field < 3 || extra >= file.extra_names.size())
      throw std::invalid_argument(fmt::format("{}: ring field {} is not an extra column (the file has x y z and {} extras: "
                                              "fields 3..{})", name, options.ring_field, file.extra_names.size(),
                                              file.extra_names.size() + 2));
    for (std::size_t c = 0; c < file.extra_names.size(); ++c)
      if (c != extra && file.extra_names[c] == "ring") file.extra_names[c] = fmt::format("col{}", c + 3);
    file.extra_names[extra] = "ring";
  }
  if (options.warn && format == FileFormat::bin)  // headerless records: the layout is the reader's guess
    for (const auto& w : point_layout_warnings(file, name)) options.warn(w);
  return file;
}

PointFile read_point_file(const std::filesystem::path& path, const ReadOptions& options) {
  const std::string name = path.string();
  if (options.format == FileFormat::automatic) (void)format_for_name(name);  // before touching the disk
  return read_point_buffer(slurp(path), options, name);
}

Cloud read_cloud(const std::filesystem::path& path, const ReadOptions& options) {
  return read_point_file(path, options).points;
}

void write_point_file(const std::filesystem::path& path, const PointFile& file, const WriteOptions& options) {
  const std::string name = path.string();
  const FileFormat format = options.format == FileFormat::automatic ? format_for_name(name) : options.format;
  check_bin_fields(options.bin_fields, name);
  check_extras(file, name);
  std::string bytes;
  switch (format) {
    case FileFormat::bin: bytes = detail::encode_bin(file, options.bin_fields, name); break;
    case FileFormat::xyz: bytes = detail::encode_xyz(file); break;
    case FileFormat::ply: bytes = detail::encode_ply(file); break;
    case FileFormat::pcd: bytes = detail::encode_pcd(file); break;
    default:
      throw std::runtime_error(fmt::format("{}: writing {} files is not supported (write .bin, .ply, .pcd or .xyz)", name,
                                           to_string(format)));
  }
  write_bytes(name, bytes);
}

void write_point_file(const std::filesystem::path& path, const PointFile& file, FileFormat format) {
  write_point_file(path, file, WriteOptions{.format = format});
}

}  // namespace pcdist::lidar

#pragma once
/// @file point_file_internal.hpp
/// Private helpers shared by the per-format readers and writers (lidar/src/format_*.cpp).

#include <bit>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

#include <fmt/format.h>

#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/range_projection.hpp"

namespace pcdist::lidar::detail {

/// Throws std::runtime_error "<name>: <position>: <reason>".
[[noreturn]] inline void fail(std::string_view name, std::string_view position, std::string_view reason) {
  throw std::runtime_error(fmt::format("{}: {}: {}", name, position, reason));
}
inline std::string line_pos(std::size_t line) { return fmt::format("line {}", line); }
inline std::string byte_pos(std::size_t byte) { return fmt::format("byte {}", byte); }

/// Quotes a piece of file content for an error message: at most 40 characters, non-printables as '?'.
inline std::string quote(std::string_view s) {
  std::string out = "'";
  const std::size_t n = s.size() < 40 ? s.size() : 40;
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (s.size() > n) out += "...";
  out += "'";
  return out;
}

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

/// Splits a text buffer into lines ('\n', with a trailing '\r' kept for the tokenizer to skip);
/// counts lines from 1 and remembers where the next line starts.
class LineCursor {
 public:
  explicit LineCursor(std::string_view data, std::size_t start = 0) : data_(data), pos_(start) {}
  /// The next line (without '\n'); false at the end of the buffer.
  bool next(std::string_view& line) {
    if (pos_ >= data_.size()) return false;
    const std::size_t end = data_.find('\n', pos_);
    if (end == std::string_view::npos) {
      line = data_.substr(pos_);
      pos_ = data_.size();
    } else {
      line = data_.substr(pos_, end - pos_);
      pos_ = end + 1;
    }
    ++line_;
    return true;
  }
  std::size_t line_number() const { return line_; }  ///< of the line last returned
  std::size_t offset() const { return pos_; }         ///< byte where the next line starts

 private:
  std::string_view data_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;
};

/// Splits `line` on whitespace into `tokens` (cleared first).
inline void split_tokens(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

/// Parses a whole token as a number of type T (a leading '+' allowed); false if it is not one.
/// A float token out of float range is parsed as double and converted (overflow gives +-inf,
/// which the coordinate check reports; underflow gives 0 or a denormal).
template <typename T>
bool parse_number(std::string_view token, T& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ptr != end) return false;
  if (ec == std::errc{}) return true;
  if constexpr (std::is_same_v<T, float>) {
    double wide = 0.0;
    const auto [ptr2, ec2] = std::from_chars(token.data(), end, wide);
    if (ptr2 != end || ec2 != std::errc{}) return false;
    value = static_cast<float>(wide);
    return true;
  } else {
    return false;
  }
}

/// Reads a little-endian value of type T from unaligned memory.
template <typename T>
T load_le(const char* p) {
  static_assert(std::is_trivially_copyable_v<T>);
  T value;
  if constexpr (std::endian::native == std::endian::little || sizeof(T) == 1) {
    std::memcpy(&value, p, sizeof(T));
  } else {
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, p, sizeof(T));
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
    std::memcpy(&value, bytes, sizeof(T));
  }
  return value;
}

/// Appends a little-endian value to `out`.
template <typename T>
void store_le(std::string& out, T value) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if constexpr (std::endian::native != std::endian::little && sizeof(T) > 1) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  }
  out.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

/// The scalar types of PLY properties and PCD fields.
enum class Scalar { i8, u8, i16, u16, i32, u32, i64, u64, f32, f64 };

inline std::size_t scalar_size(Scalar s) {
  switch (s) {
    case Scalar::i8: case Scalar::u8: return 1;
    case Scalar::i16: case Scalar::u16: return 2;
    case Scalar::i32: case Scalar::u32: case Scalar::f32: return 4;
    case Scalar::i64: case Scalar::u64: case Scalar::f64: return 8;
  }
  return 0;
}
inline bool is_float(Scalar s) { return s == Scalar::f32 || s == Scalar::f64; }

/// A little-endian binary value of type `s` at `p`, converted to float.
inline float load_scalar(const char* p, Scalar s) {
  switch (s) {
    case Scalar::i8: return static_cast<float>(load_le<std::int8_t>(p));
    case Scalar::u8: return static_cast<float>(load_le<std::uint8_t>(p));
    case Scalar::i16: return static_cast<float>(load_le<std::int16_t>(p));
    case Scalar::u16: return static_cast<float>(load_le<std::uint16_t>(p));
    case Scalar::i32: return static_cast<float>(load_le<std::int32_t>(p));
    case Scalar::u32: return static_cast<float>(load_le<std::uint32_t>(p));
    case Scalar::i64: return static_cast<float>(load_le<std::int64_t>(p));
    case Scalar::u64: return static_cast<float>(load_le<std::uint64_t>(p));
    case Scalar::f32: return load_le<float>(p);
    case Scalar::f64: return static_cast<float>(load_le<double>(p));
  }
  return 0.0f;
}

/// load_scalar of a value stored in `big_endian` or little-endian byte order.
inline float load_scalar(const char* p, Scalar s, bool big_endian) {
  if (!big_endian) return load_scalar(p, s);
  char bytes[8];
  const std::size_t n = scalar_size(s);
  for (std::size_t i = 0; i < n; ++i) bytes[i] = p[n - 1 - i];
  return load_scalar(bytes, s);
}

/// An ascii value of type `s` (integers must be integers in range), converted to float.
inline bool parse_scalar(std::string_view token, Scalar s, float& value) {
  if (s == Scalar::f32) return parse_number(token, value);
  if (s == Scalar::f64) {
    double d = 0.0;
    if (!parse_number(token, d)) return false;
    value = static_cast<float>(d);
    return true;
  }
  if (s == Scalar::u64) {
    std::uint64_t u = 0;
    if (!parse_number(token, u)) return false;
    value = static_cast<float>(u);
    return true;
  }
  std::int64_t i = 0;
  if (!parse_number(token, i)) return false;
  const unsigned bits = static_cast<unsigned>(8 * scalar_size(s));
  const bool is_signed = s == Scalar::i8 || s == Scalar::i16 || s == Scalar::i32 || s == Scalar::i64;
  if (bits < 64) {
    const std::int64_t lo = is_signed ? -(std::int64_t{1} << (bits - 1)) : 0;
    const std::int64_t hi = is_signed ? (std::int64_t{1} << (bits - 1)) - 1 : (std::int64_t{1} << bits) - 1;
    if (i < lo || i > hi) return false;
  }
  value = static_cast<float>(i);
  return true;
}

/// Names "col3", "col4", ... for extra columns 3 .. columns-1.
inline std::vector<std::string> column_names(std::size_t first, std::size_t columns) {
  std::vector<std::string> names;
  for (std::size_t c = first; c < columns; ++c) names.push_back(fmt::format("col{}", c));
  return names;
}

/// An extra's name as writers store it, readable by every reader: whitespace and '#' become '_';
/// an empty name becomes "col<column>" (column = 3 + the extra's index).
inline std::string writable_name(std::string_view name, std::size_t column) {
  std::string out;
  for (const char c : name) out += (is_space(c) || c == '\n' || c == '#') ? '_' : c;
  return out.empty() ? fmt::format("col{}", column) : out;
}

/// Moves row-major values (rows x columns, x y z first) into a PointFile.
PointFile from_rows(const std::vector<float>& values, std::size_t rows, std::size_t columns,
                    std::vector<std::string> extra_names);

/// Appends every point as little-endian float32 x y z and then each extra (the .ply and .pcd records).
void append_float_records(std::string& out, const PointFile& file);

// Readers: parse a whole file held in memory; `name` is used in error messages. They do not
// check for NaN or emptiness — the dispatcher does that for every format.
PointFile read_xyz(std::string_view data, std::string_view name);
PointFile read_bin(std::string_view data, std::string_view name, int fields);
PointFile read_ply(std::string_view data, std::string_view name);
PointFile read_pcd(std::string_view data, std::string_view name);
PointFile read_npy(std::string_view data, std::string_view name);

/// A 2-D .npy array as float32, row-major. valid is false (rows = cols = 0) for an array that is not 2-D.
struct NpyMatrix {
  std::uint64_t rows = 0, cols = 0;
  std::vector<float> values;    ///< rows * cols
  std::string shape;            ///< as numpy prints it, "(64, 1024)"
  std::size_t header_start = 0; ///< byte of the header dictionary (error positions)
  bool valid = false;
};
/// Parses a .npy file ('<f4' or '<f8', C order); `check_shape` sees the header (values still empty) and
/// throws to refuse it. @throws std::runtime_error "<name>: byte B: <reason>".
NpyMatrix parse_npy_matrix(std::string_view data, std::string_view name,
                           const std::function<void(const NpyMatrix&)>& check_shape);
/// A .npy file of dtype '<f4', shape (rows, cols), C order.
std::string encode_npy_f4(std::size_t rows, std::size_t cols, const std::vector<float>& values);
/// Reads a range image (.npy, shape (H, W)) as points (range_projection.cpp).
PointFile read_npy_range_image(std::string_view data, std::string_view name, const RangeProjection& projection);

// Writers: encode a whole file into bytes (write_point_file has checked the extras' shape).
std::string encode_xyz(const PointFile& file);
std::string encode_bin(const PointFile& file, int fields, std::string_view name);
std::string encode_ply(const PointFile& file);
std::string encode_pcd(const PointFile& file);

}  // namespace pcdist::lidar::detail

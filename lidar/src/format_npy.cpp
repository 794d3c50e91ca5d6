// .npy (NumPy): format version 1.0 or 2.0, dtype '<f4' or '<f8', C order; points are shape (N, K) with 3 <= K <= 16,
// range images (range_projection.cpp) shape (H, W).
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "point_file_internal.hpp"

namespace pcdist::lidar::detail {

/// The most columns a point array may have (x y z and up to 13 extras); wider arrays are range images.
constexpr std::uint64_t kMaxNpyColumns = 16;

namespace {

/// The header dictionary, e.g. "{'descr': '<f4', 'fortran_order': False, 'shape': (100, 4), }".
struct NpyHeader {
  std::optional<std::string> descr;
  std::optional<bool> fortran_order;
  std::optional<std::vector<std::uint64_t>> shape;
};

/// A tiny parser for the Python literal dict numpy writes (strings, True/False, tuples of ints).
class DictParser {
 public:
  DictParser(std::string_view text, std::size_t base, std::string_view name) : s_(text), base_(base), name_(name) {}

  NpyHeader parse() {
    NpyHeader h;
    expect('{');
    for (;;) {
      skip_space();
      if (peek() == '}') break;
      const std::size_t key_at = i_;
      const std::string key = string_literal();
      expect(':');
      skip_space();
      if (key == "descr") {
        h.descr = string_literal();
      } else if (key == "fortran_order") {
        h.fortran_order = boolean();
      } else if (key == "shape") {
        h.shape = tuple();
      } else {
        error(key_at, fmt::format("unexpected key '{}' in the header", key));
      }
      skip_space();
      if (peek() == ',') {
        ++i_;
        continue;
      }
      if (peek() == '}') break;
      error(i_, "expected ',' or '}' in the header dictionary");
    }
    return h;
  }

 private:
  [[noreturn]] void error(std::size_t at, std::string_view reason) const { fail(name_, byte_pos(base_ + at), reason); }
  char peek() const { return i_ < s_.size() ? s_[i_] : '\0'; }
  void skip_space() {
    while (i_ < s_.size() && (is_space(s_[i_]) || s_[i_] == '\n')) ++i_;
  }
  void expect(char c) {
    skip_space();
    if (peek() != c) error(i_, fmt::format("expected '{}' in the header dictionary", c));
    ++i_;
  }
  std::string string_literal() {
    skip_space();
    const char q = peek();
    if (q != '\'' && q != '"') error(i_, "expected a quoted string in the header dictionary");
    const std::size_t start = ++i_;
    while (i_ < s_.size() && s_[i_] != q) ++i_;
    if (i_ >= s_.size()) error(start - 1, "unterminated string in the header dictionary");
    return std::string(s_.substr(start, i_++ - start));
  }
  bool boolean() {
    if (s_.substr(i_, 4) == "True") {
      i_ += 4;
      return true;
    }
    if (s_.substr(i_, 5) == "False") {
      i_ += 5;
      return false;
    }
    error(i_, "expected True or False for fortran_order");
  }
  std::vector<std::uint64_t> tuple() {
    std::vector<std::uint64_t> dims;
    expect('(');
    for (;;) {
      skip_space();
      if (peek() == ')') {
        ++i_;
        return dims;
      }
      const std::size_t start = i_;
      while (i_ < s_.size() && s_[i_] >= '0' && s_[i_] <= '9') ++i_;
      std::uint64_t d = 0;
      if (i_ == start || !parse_number(s_.substr(start, i_ - start), d)) {
        error(start, "expected a non-negative integer in the shape");
      }
      if (dims.size() >= 32) error(start, "shape has too many dimensions");
      dims.push_back(d);
      skip_space();
      if (peek() == ',') {
        ++i_;
      } else if (peek() != ')') {
        error(i_, "expected ',' or ')' in the shape");
      }
    }
  }

  std::string_view s_;
  std::size_t base_;
  std::string_view name_;
  std::size_t i_ = 0;
};

std::string shape_string(const std::vector<std::uint64_t>& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  if (shape.size() == 1) s += ",";
  return s + ")";
}

}  // namespace

NpyMatrix parse_npy_matrix(std::string_view data, std::string_view name,
                           const std::function<void(const NpyMatrix&)>& check_shape) {
  static constexpr std::string_view magic = "\x93NUMPY";
  if (data.size() < 10 || data.substr(0, 6) != magic) fail(name, byte_pos(0), "not a .npy file (no \\x93NUMPY magic)");
  const auto major = static_cast<unsigned char>(data[6]);
  const auto minor = static_cast<unsigned char>(data[7]);
  std::size_t header_len = 0, start = 0;
  if (major == 1) {
    header_len = load_le<std::uint16_t>(data.data() + 8);
    start = 10;
  } else if (major == 2) {
    if (data.size() < 12) fail(name, byte_pos(8), "end of file in the header length");
    header_len = load_le<std::uint32_t>(data.data() + 8);
    start = 12;
  } else {
    fail(name, byte_pos(6), fmt::format("npy format version {}.{} is not supported (only 1.0 and 2.0)", major, minor));
  }
  if (header_len > data.size() - start) {
    fail(name, byte_pos(8),
         fmt::format("header length {} runs past the end of the file ({} bytes)", header_len, data.size()));
  }
  const NpyHeader h = DictParser(data.substr(start, header_len), start, name).parse();
  if (!h.descr) fail(name, byte_pos(start), "header has no 'descr'");
  if (!h.shape) fail(name, byte_pos(start), "header has no 'shape'");
  std::size_t item = 0;
  if (*h.descr == "<f4") {
    item = 4;
  } else if (*h.descr == "<f8") {
    item = 8;
  } else {
    fail(name, byte_pos(start),
         fmt::format("dtype '{}' is not supported (only '<f4' float32 and '<f8' float64)", *h.descr));
  }
  if (h.fortran_order.value_or(false)) {
    fail(name, byte_pos(start), "fortran_order True is not supported (save a C-ordered array)");
  }
  NpyMatrix m;
  m.shape = shape_string(*h.shape);
  m.header_start = start;
  const auto& shape = *h.shape;
  if (shape.size() == 2) m.rows = shape[0], m.cols = shape[1];
  m.valid = shape.size() == 2;
  check_shape(m);
  if (!m.valid || m.cols == 0) fail(name, byte_pos(start), fmt::format("shape {} is not a 2-D array", m.shape));
  const std::size_t data_start = start + header_len;
  const std::size_t left = data.size() - data_start;
  const std::size_t record = static_cast<std::size_t>(m.cols) * item;
  if (m.rows > left / record) {
    fail(name, byte_pos(data_start),
         fmt::format("shape {} of {} needs more than the {} bytes of data that follow the header", m.shape, *h.descr, left));
  }
  const auto count = static_cast<std::size_t>(m.rows) * static_cast<std::size_t>(m.cols);
  m.values.resize(count);
  const char* p = data.data() + data_start;
  if (item == 4) {
    for (std::size_t i = 0; i < count; ++i) m.values[i] = load_le<float>(p + 4 * i);
  } else {
    for (std::size_t i = 0; i < count; ++i) m.values[i] = static_cast<float>(load_le<double>(p + 8 * i));
  }
  return m;
}

PointFile read_npy(std::string_view data, std::string_view name) {
  const NpyMatrix m = parse_npy_matrix(data, name, [name](const NpyMatrix& h) {
    if (!h.valid || h.cols < 3) {
      fail(name, byte_pos(h.header_start), fmt::format("shape {} is not (N, K) with K >= 3", h.shape));
    }
    // A wide 2-D array is a range image (H x W, e.g. TULIP's 64 x 1024), not points: read as points it would
    // give H "points" from its first three columns, with a distance and exit 0.
    if (h.cols > kMaxNpyColumns) {
      fail(name, byte_pos(h.header_start),
           fmt::format("shape {} has {} columns: point arrays are (N, K) with 3 <= K <= {} (x y z and extras); a "
                       "wider array looks like a range image (H x W): declare it one (--range-image SENSOR_OR_JSON)",
                       h.shape, h.cols, kMaxNpyColumns));
    }
  });
  const auto n = static_cast<std::size_t>(m.rows);
  const auto k = static_cast<std::size_t>(m.cols);
  return from_rows(m.values, n, k, column_names(3, k));
}

std::string encode_npy_f4(std::size_t rows, std::size_t cols, const std::vector<float>& values) {
  std::string header = fmt::format("{{'descr': '<f4', 'fortran_order': False, 'shape': ({}, {}), }}", rows, cols);
  // magic (6) + version (2) + length (2) + header + '\n', padded with spaces to a multiple of 64
  const std::size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  store_le<std::uint16_t>(out, static_cast<std::uint16_t>(header.size()));
  out += header;
  out.reserve(out.size() + 4 * values.size());
  for (const float v : values) store_le<float>(out, v);
  return out;
}

}  // namespace pcdist::lidar::detail

// .pcd (Point Cloud Library): DATA ascii, binary and binary_compressed (PCL's LZF-compressed, field-major
// layout, as ROS exports write it; decompressed by liblzf).
// x y z must be F fields of COUNT 1; further fields become extras ("name", or "name_i" for COUNT > 1;
// PCL's "_" padding fields are skipped). The writer writes DATA binary (exact and compact): x y z and
// every extra as F 4 COUNT 1 fields, an unorganised cloud (WIDTH N, HEIGHT 1).
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <lzf.h>

#include "point_file_internal.hpp"

namespace pcdist::lidar::detail {

namespace {

struct Field {
  std::string name;
  std::size_t size = 4;
  char type = 'F';
  std::size_t count = 1;
  Scalar scalar = Scalar::f32;
};

std::optional<Scalar> pcd_scalar(char type, std::size_t size) {
  if (type == 'F') {
    if (size == 4) return Scalar::f32;
    if (size == 8) return Scalar::f64;
  } else if (type == 'I') {
    if (size == 1) return Scalar::i8;
    if (size == 2) return Scalar::i16;
    if (size == 4) return Scalar::i32;
    if (size == 8) return Scalar::i64;
  } else if (type == 'U') {
    if (size == 1) return Scalar::u8;
    if (size == 2) return Scalar::u16;
    if (size == 4) return Scalar::u32;
    if (size == 8) return Scalar::u64;
  }
  return std::nullopt;
}

}  // namespace

PointFile read_pcd(std::string_view data, std::string_view name) {
  LineCursor lines(data);
  std::string_view line;
  std::vector<std::string_view> tok;
  std::vector<Field> fields;
  std::optional<std::uint64_t> width, height, points;
  std::size_t fields_line = 0, sizes = 0, types = 0, counts = 0;
  std::string mode;
  std::size_t data_line = 0;
  const auto number = [&](std::string_view t, std::size_t ln, std::string_view key) {
    std::uint64_t n = 0;
    if (!parse_number(t, n)) fail(name, line_pos(ln), fmt::format("{}: bad number {}", key, quote(t)));
    return n;
  };
  while (mode.empty()) {
    if (!lines.next(line)) fail(name, line_pos(lines.line_number() + 1), "end of file before the DATA line");
    const std::size_t ln = lines.line_number();
    const std::size_t hash = line.find('#');
    split_tokens(hash == std::string_view::npos ? line : line.substr(0, hash), tok);
    if (tok.empty()) continue;
    const std::string_view key = tok[0];
    const std::size_t nv = tok.size() - 1;
    if (key == "VERSION" || key == "VIEWPOINT") {
      continue;
    } else if (key == "FIELDS") {
      if (nv == 0) fail(name, line_pos(ln), "FIELDS lists no fields");
      fields.assign(nv, Field{});
      for (std::size_t i = 0; i < nv; ++i) fields[i].name = std::string(tok[i + 1]);
      fields_line = ln;
    } else if (key == "SIZE" || key == "TYPE" || key == "COUNT") {
      if (fields.empty()) fail(name, line_pos(ln), fmt::format("{} before FIELDS", key));
      if (nv != fields.size()) {
        fail(name, line_pos(ln),
             fmt::format("{} has {} values but FIELDS (line {}) has {}", key, nv, fields_line, fields.size()));
      }
      for (std::size_t i = 0; i < nv; ++i) {
        if (key == "TYPE") {
          if (tok[i + 1].size() != 1) fail(name, line_pos(ln), fmt::format("bad TYPE {}", quote(tok[i + 1])));
          fields[i].type = tok[i + 1][0];
        } else {
          const auto n = number(tok[i + 1], ln, key);
          if (key == "SIZE") {
            if (n == 0 || n > 8) fail(name, line_pos(ln), fmt::format("bad SIZE {}", n));
            fields[i].size = static_cast<std::size_t>(n);
          } else {
            if (n == 0 || n > (1u << 20)) fail(name, line_pos(ln), fmt::format("bad COUNT {}", n));
            fields[i].count = static_cast<std::size_t>(n);
          }
        }
      }
      (key == "SIZE" ? sizes : key == "TYPE" ? types : counts) = ln;
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      if (nv != 1) fail(name, line_pos(ln), fmt::format("{} needs one value", key));
      (key == "WIDTH" ? width : key == "HEIGHT" ? height : points) = number(tok[1], ln, key);
    } else if (key == "DATA") {
      if (nv != 1) fail(name, line_pos(ln), "DATA needs one value");
      if (tok[1] != "ascii" && tok[1] != "binary" && tok[1] != "binary_compressed")
        fail(name, line_pos(ln), fmt::format("unknown DATA {}", quote(tok[1])));
      mode = std::string(tok[1]);
      data_line = ln;
    } else {
      fail(name, line_pos(ln), fmt::format("unknown PCD header keyword {}", quote(key)));
    }
  }
  if (fields.empty()) fail(name, line_pos(data_line), "no FIELDS line before DATA");
  if (!sizes) fail(name, line_pos(data_line), "no SIZE line before DATA");
  if (!types) fail(name, line_pos(data_line), "no TYPE line before DATA");
  if (!width) fail(name, line_pos(data_line), "no WIDTH line before DATA");
  const std::uint64_t h = height.value_or(1);
  if (h != 0 && *width > std::numeric_limits<std::uint64_t>::max() / h) {
    fail(name, line_pos(data_line), "WIDTH x HEIGHT overflows");
  }
  const std::uint64_t n = points.value_or(*width * h);
  if (n != *width * h) {
    fail(name, line_pos(data_line), fmt::format("POINTS {} differs from WIDTH x HEIGHT = {} x {}", n, *width, h));
  }
  int xyz[3] = {-1, -1, -1};
  std::vector<std::string> extra_names;
  std::size_t stride = 0, values_per_point = 0;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    Field& f = fields[i];
    const auto s = pcd_scalar(f.type, f.size);
    if (!s) fail(name, line_pos(types), fmt::format("field '{}': unsupported TYPE {} with SIZE {}", f.name, f.type, f.size));
    f.scalar = *s;
    stride += f.size * f.count;
    values_per_point += f.count;
    if (values_per_point > 65536) {
      fail(name, line_pos(counts ? counts : fields_line), "more than 65536 values per point (COUNT too large)");
    }
    const int axis = f.name == "x" ? 0 : f.name == "y" ? 1 : f.name == "z" ? 2 : -1;
    if (axis >= 0 && xyz[axis] < 0) {
      if (f.type != 'F' || f.count != 1) {
        fail(name, line_pos(fields_line), fmt::format("field '{}' must be TYPE F with COUNT 1", f.name));
      }
      xyz[axis] = static_cast<int>(i);
    } else if (f.name != "_") {
      if (f.count == 1) {
        extra_names.push_back(f.name);
      } else {
        for (std::size_t c = 0; c < f.count; ++c) extra_names.push_back(fmt::format("{}_{}", f.name, c));
      }
    }
  }
  for (int a = 0; a < 3; ++a) {
    if (xyz[a] < 0) fail(name, line_pos(fields_line), fmt::format("no '{}' field", "xyz"[a]));
  }
  // output column of every value in a point record (SIZE_MAX: skipped)
  constexpr std::size_t skip = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> column;
  std::vector<std::size_t> offset;
  std::vector<Scalar> scalar;
  std::size_t next_extra = 3, off = 0;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const Field& f = fields[i];
    for (std::size_t c = 0; c < f.count; ++c) {
      const bool is_axis = static_cast<int>(i) == xyz[0] || static_cast<int>(i) == xyz[1] || static_cast<int>(i) == xyz[2];
      column.push_back(is_axis ? (static_cast<int>(i) == xyz[0] ? 0 : static_cast<int>(i) == xyz[1] ? 1 : 2)
                               : (f.name == "_" ? skip : next_extra++));
      offset.push_back(off);
      scalar.push_back(f.scalar);
      off += f.size;
    }
  }
  const std::size_t columns = 3 + extra_names.size();
  std::vector<float> values;
  const std::size_t start = lines.offset();
  if (mode == "binary_compressed") {
    // uint32 compressed size, uint32 uncompressed size, then LZF data; uncompressed, field after field:
    // all n values of field 0 (size x count bytes each), then all of field 1, ...
    const std::size_t left = data.size() - start;
    if (left < 8) fail(name, byte_pos(start), "binary_compressed data needs its two 4-byte sizes");
    const auto u32 = [&](std::size_t at) {
      std::uint32_t v = 0;
      for (int b = 3; b >= 0; --b) v = (v << 8) | static_cast<unsigned char>(data[at + static_cast<std::size_t>(b)]);
      return v;
    };
    const std::uint32_t packed = u32(start), unpacked = u32(start + 4);
    if (packed > left - 8) {
      fail(name, byte_pos(start), fmt::format("compressed size {} is more than the {} bytes that follow", packed, left - 8));
    }
    if (n > std::numeric_limits<std::uint32_t>::max() / stride || unpacked != n * stride) {
      fail(name, byte_pos(start + 4),
           fmt::format("uncompressed size {} is not POINTS {} x {} bytes per point", unpacked, n, stride));
    }
    const auto rows = static_cast<std::size_t>(n);
    std::string raw(unpacked, '\0');
    if (unpacked > 0 && lzf_decompress(data.data() + start + 8, packed, raw.data(), unpacked) != unpacked) {
      fail(name, byte_pos(start + 8), "the LZF data does not decompress to the announced size (corrupt or truncated)");
    }
    std::vector<std::size_t> field_start(fields.size());  // byte where each field's block begins
    for (std::size_t i = 0, at = 0; i < fields.size(); ++i) {
      field_start[i] = at;
      at += rows * fields[i].size * fields[i].count;
    }
    values.resize(rows * columns);
    std::size_t v = 0;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const std::size_t record = fields[i].size * fields[i].count;
      for (std::size_t c = 0; c < fields[i].count; ++c, ++v) {
        if (column[v] == skip) continue;
        const char* p = raw.data() + field_start[i] + c * fields[i].size;
        for (std::size_t r = 0; r < rows; ++r) values[r * columns + column[v]] = load_scalar(p + r * record, scalar[v]);
      }
    }
    return from_rows(values, rows, columns, std::move(extra_names));
  }
  if (mode == "binary") {
    const std::size_t left = data.size() - start;
    if (n > left / stride) {
      fail(name, byte_pos(start),
           fmt::format("POINTS {} of {} bytes need more than the {} bytes of data that follow", n, stride, left));
    }
    const auto rows = static_cast<std::size_t>(n);
    values.resize(rows * columns);
    const char* p = data.data() + start;
    float* out = values.data();
    for (std::size_t r = 0; r < rows; ++r, p += stride, out += columns) {
      for (std::size_t v = 0; v < column.size(); ++v) {
        if (column[v] != skip) out[column[v]] = load_scalar(p + offset[v], scalar[v]);
      }
    }
    return from_rows(values, rows, columns, std::move(extra_names));
  }
  values.reserve(std::min<std::uint64_t>(n, (data.size() - start) / (2 * values_per_point) + 1) * columns);
  std::vector<float> row(columns);
  for (std::uint64_t r = 0; r < n; ++r) {
    do {
      if (!lines.next(line)) {
        fail(name, line_pos(lines.line_number() + 1),
             fmt::format("end of file after {} of the {} POINTS the header announces", r, n));
      }
      split_tokens(line, tok);
    } while (tok.empty());
    const std::size_t ln = lines.line_number();
    if (tok.size() != values_per_point) {
      fail(name, line_pos(ln), fmt::format("point {}: expected {} values, got {}", r, values_per_point, tok.size()));
    }
    for (std::size_t v = 0; v < column.size(); ++v) {
      float value = 0.0f;
      if (!parse_scalar(tok[v], scalar[v], value)) {
        fail(name, line_pos(ln), fmt::format("point {}: value {}: not a valid number {}", r, v + 1, quote(tok[v])));
      }
      if (column[v] != skip) row[column[v]] = value;
    }
    values.insert(values.end(), row.begin(), row.end());
  }
  return from_rows(values, static_cast<std::size_t>(n), columns, std::move(extra_names));
}

std::string encode_pcd(const PointFile& file) {
  const std::size_t n_extra = file.extra_names.size();
  std::string fields = "x y z";
  for (std::size_t k = 0; k < n_extra; ++k) {
    const std::string field = writable_name(file.extra_names[k], k + 3);
    fields += ' ' + (field == "_" ? fmt::format("col{}", k + 3) : field);  // "_" is PCL's padding
  }
  std::string sizes = "4 4 4", types = "F F F", counts = "1 1 1";
  for (std::size_t k = 0; k < n_extra; ++k) {
    sizes += " 4";
    types += " F";
    counts += " 1";
  }
  const Eigen::Index n = file.points.rows();
  std::string out = fmt::format(
      "# .PCD v0.7 - Point Cloud Data file format, written by pcdist\nVERSION 0.7\nFIELDS {}\nSIZE {}\nTYPE {}\n"
      "COUNT {}\nWIDTH {}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {}\nDATA binary\n",
      fields, sizes, types, counts, n, n);
  append_float_records(out, file);
  return out;
}

}  // namespace pcdist::lidar::detail

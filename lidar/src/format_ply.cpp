// .ply: ascii, binary_little_endian and binary_big_endian; the "vertex" element's x y z (float/double) and further
// scalar properties (kept as extras). Elements before the vertices are skipped, those after ignored.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "point_file_internal.hpp"

namespace pcdist::lidar::detail {

namespace {

std::optional<Scalar> ply_type(std::string_view t) {
  if (t == "char" || t == "int8") return Scalar::i8;
  if (t == "uchar" || t == "uint8") return Scalar::u8;
  if (t == "short" || t == "int16") return Scalar::i16;
  if (t == "ushort" || t == "uint16") return Scalar::u16;
  if (t == "int" || t == "int32") return Scalar::i32;
  if (t == "uint" || t == "uint32") return Scalar::u32;
  if (t == "float" || t == "float32") return Scalar::f32;
  if (t == "double" || t == "float64") return Scalar::f64;
  return std::nullopt;
}

struct Property {
  std::string name;
  Scalar type = Scalar::f32;
  bool list = false;
  Scalar count_type = Scalar::u8;  // lists only
  std::size_t line = 0;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
  std::size_t line = 0;
};

struct Header {
  bool ascii = false;
  bool big_endian = false;  // binary_big_endian
  std::vector<Element> elements;
  std::size_t data_start = 0;  // byte after "end_header\n"
  std::size_t lines = 0;       // header lines, for ascii line numbers
};

std::string_view trim_cr(std::string_view line) {
  while (!line.empty() && (line.back() == '\r' || is_space(line.back()))) line.remove_suffix(1);
  return line;
}

Header parse_header(std::string_view data, std::string_view name) {
  Header h;
  LineCursor lines(data);
  std::string_view line;
  std::vector<std::string_view> tok;
  if (!lines.next(line) || trim_cr(line) != "ply") {
    fail(name, line_pos(1), fmt::format("not a PLY file (first line {}, expected 'ply')", quote(trim_cr(line))));
  }
  bool have_format = false;
  for (;;) {
    if (!lines.next(line)) fail(name, line_pos(lines.line_number() + 1), "end of file before 'end_header'");
    const std::size_t ln = lines.line_number();
    split_tokens(line, tok);
    if (tok.empty()) continue;
    const std::string_view key = tok[0];
    if (key == "end_header") break;
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      if (tok.size() != 3) {
        fail(name, line_pos(ln), "expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
      }
      if (tok[1] == "ascii") {
        h.ascii = true;
      } else if (tok[1] == "binary_little_endian") {
        h.ascii = false;
      } else if (tok[1] == "binary_big_endian") {
        h.ascii = false;
        h.big_endian = true;
      } else {
        fail(name, line_pos(ln), fmt::format("unknown PLY format {}", quote(tok[1])));
      }
      if (tok[2] != "1.0") fail(name, line_pos(ln), fmt::format("unsupported PLY version {}", quote(tok[2])));
      have_format = true;
    } else if (key == "element") {
      if (tok.size() != 3) fail(name, line_pos(ln), "expected 'element <name> <count>'");
      Element e;
      e.name = std::string(tok[1]);
      e.line = ln;
      if (!parse_number(tok[2], e.count)) fail(name, line_pos(ln), fmt::format("bad element count {}", quote(tok[2])));
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty()) fail(name, line_pos(ln), "property before any element");
      Property p;
      p.line = ln;
      if (tok.size() >= 2 && tok[1] == "list") {
        if (tok.size() != 5) fail(name, line_pos(ln), "expected 'property list <count type> <item type> <name>'");
        const auto ct = ply_type(tok[2]);
        const auto it = ply_type(tok[3]);
        if (!ct || is_float(*ct)) fail(name, line_pos(ln), fmt::format("bad list count type {}", quote(tok[2])));
        if (!it) fail(name, line_pos(ln), fmt::format("unknown property type {}", quote(tok[3])));
        p.list = true;
        p.count_type = *ct;
        p.type = *it;
        p.name = std::string(tok[4]);
      } else {
        if (tok.size() != 3) fail(name, line_pos(ln), "expected 'property <type> <name>'");
        const auto t = ply_type(tok[1]);
        if (!t) fail(name, line_pos(ln), fmt::format("unknown property type {}", quote(tok[1])));
        p.type = *t;
        p.name = std::string(tok[2]);
      }
      h.elements.back().properties.push_back(std::move(p));
    } else {
      fail(name, line_pos(ln), fmt::format("unknown PLY header keyword {}", quote(key)));
    }
  }
  if (!have_format) fail(name, line_pos(lines.line_number()), "no 'format' line in the header");
  h.data_start = lines.offset();
  h.lines = lines.line_number();
  return h;
}

/// Skips `e` in binary data starting at `pos`; returns the byte after it.
std::size_t skip_binary(std::string_view data, std::size_t pos, const Element& e, bool big_endian,
                        std::string_view name) {
  std::size_t fixed = 0;
  bool lists = false;
  for (const auto& p : e.properties) {
    if (p.list) lists = true;
    else fixed += scalar_size(p.type);
  }
  const std::size_t left = data.size() - pos;
  if (!lists) {
    if (fixed != 0 && e.count > left / fixed) {
      fail(name, byte_pos(pos),
           fmt::format("element '{}' of {} items x {} bytes does not fit in the {} bytes left", e.name, e.count,
                       fixed, left));
    }
    return pos + static_cast<std::size_t>(e.count) * fixed;
  }
  for (std::uint64_t i = 0; i < e.count; ++i) {  // every item takes >= 1 byte: bounded by the data
    for (const auto& p : e.properties) {
      const std::size_t need = p.list ? scalar_size(p.count_type) : scalar_size(p.type);
      if (data.size() - pos < need) {
        fail(name, byte_pos(pos), fmt::format("end of data in element '{}' item {} of {}", e.name, i, e.count));
      }
      if (!p.list) {
        pos += need;
        continue;
      }
      const float n = load_scalar(data.data() + pos, p.count_type, big_endian);
      pos += need;
      if (n < 0.0f) fail(name, byte_pos(pos - need), fmt::format("negative list length in element '{}'", e.name));
      const auto items = static_cast<std::uint64_t>(n);
      const std::size_t isize = scalar_size(p.type);
      if (items > (data.size() - pos) / isize) {
        fail(name, byte_pos(pos), fmt::format("end of data in element '{}' item {} of {}", e.name, i, e.count));
      }
      pos += static_cast<std::size_t>(items) * isize;
    }
  }
  return pos;
}

}  // namespace

PointFile read_ply(std::string_view data, std::string_view name) {
  const Header h = parse_header(data, name);
  std::size_t v = h.elements.size();
  for (std::size_t i = 0; i < h.elements.size(); ++i) {
    if (h.elements[i].name == "vertex") {
      v = i;
      break;
    }
  }
  if (v == h.elements.size()) fail(name, line_pos(h.lines), "no 'vertex' element in the header");
  const Element& ve = h.elements[v];
  int xyz[3] = {-1, -1, -1};
  std::vector<std::size_t> extra_props;
  std::vector<std::string> extra_names;
  for (std::size_t k = 0; k < ve.properties.size(); ++k) {
    const Property& p = ve.properties[k];
    if (p.list) {
      fail(name, line_pos(p.line),
           fmt::format("list property '{}' on the vertex element is not supported", p.name));
    }
    const int axis = p.name == "x" ? 0 : p.name == "y" ? 1 : p.name == "z" ? 2 : -1;
    if (axis >= 0 && xyz[axis] < 0) {
      if (!is_float(p.type)) {
        fail(name, line_pos(p.line), fmt::format("vertex property '{}' must be float or double", p.name));
      }
      xyz[axis] = static_cast<int>(k);
    } else {
      extra_props.push_back(k);
      extra_names.push_back(p.name);
    }
  }
  for (int a = 0; a < 3; ++a) {
    if (xyz[a] < 0) fail(name, line_pos(ve.line), fmt::format("vertex element has no '{}' property", "xyz"[a]));
  }
  const std::size_t props = ve.properties.size();
  const std::size_t columns = 3 + extra_props.size();
  // column of each property in the output row
  std::vector<std::size_t> column(props);
  for (int a = 0; a < 3; ++a) column[static_cast<std::size_t>(xyz[a])] = static_cast<std::size_t>(a);
  for (std::size_t e = 0; e < extra_props.size(); ++e) column[extra_props[e]] = 3 + e;

  std::vector<float> values;
  std::size_t rows = 0;
  if (!h.ascii) {
    std::size_t pos = h.data_start;
    for (std::size_t i = 0; i < v; ++i) pos = skip_binary(data, pos, h.elements[i], h.big_endian, name);
    std::vector<std::size_t> offset(props);
    std::size_t stride = 0;
    for (std::size_t k = 0; k < props; ++k) {
      offset[k] = stride;
      stride += scalar_size(ve.properties[k].type);
    }
    const std::size_t left = data.size() - pos;
    if (ve.count > left / stride) {
      fail(name, byte_pos(pos),
           fmt::format("header says {} vertices of {} bytes ({} bytes) but only {} bytes of data follow", ve.count,
                       stride, ve.count <= std::numeric_limits<std::uint64_t>::max() / stride
                                   ? fmt::format("{}", ve.count * stride)
                                   : std::string("too many"),
                       left));
    }
    rows = static_cast<std::size_t>(ve.count);
    values.resize(rows * columns);
    const char* p = data.data() + pos;
    float* out = values.data();
    for (std::size_t i = 0; i < rows; ++i, p += stride, out += columns) {
      for (std::size_t k = 0; k < props; ++k)
        out[column[k]] = load_scalar(p + offset[k], ve.properties[k].type, h.big_endian);
    }
  } else {
    LineCursor lines(data, h.data_start);
    std::string_view line;
    std::vector<std::string_view> tok;
    const auto next_item = [&](const Element& e, std::uint64_t i) {
      for (;;) {
        if (!lines.next(line)) {
          fail(name, line_pos(h.lines + lines.line_number() + 1),
               fmt::format("end of file after {} of {} '{}' items the header announces", i, e.count, e.name));
        }
        split_tokens(line, tok);
        if (!tok.empty()) return;
      }
    };
    for (std::size_t i = 0; i < v; ++i) {
      for (std::uint64_t j = 0; j < h.elements[i].count; ++j) next_item(h.elements[i], j);
    }
    values.reserve(std::min<std::uint64_t>(ve.count, (data.size() - h.data_start) / (2 * props) + 1) * columns);
    std::vector<float> row(columns);
    for (std::uint64_t i = 0; i < ve.count; ++i) {
      next_item(ve, i);
      const std::size_t ln = h.lines + lines.line_number();
      if (tok.size() != props) {
        fail(name, line_pos(ln), fmt::format("vertex {}: expected {} values, got {}", i, props, tok.size()));
      }
      for (std::size_t k = 0; k < props; ++k) {
        if (!parse_scalar(tok[k], ve.properties[k].type, row[column[k]])) {
          fail(name, line_pos(ln),
               fmt::format("vertex {}: property '{}': not a valid value {}", i, ve.properties[k].name, quote(tok[k])));
        }
      }
      values.insert(values.end(), row.begin(), row.end());
    }
    rows = static_cast<std::size_t>(ve.count);
  }
  return from_rows(values, rows, columns, std::move(extra_names));
}

std::string encode_ply(const PointFile& file) {
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment written by pcdist\n";
  out += fmt::format("element vertex {}\nproperty float x\nproperty float y\nproperty float z\n", file.points.rows());
  for (std::size_t k = 0; k < file.extra_names.size(); ++k)
    out += fmt::format("property float {}\n", writable_name(file.extra_names[k], k + 3));
  out += "end_header\n";
  append_float_records(out, file);
  return out;
}

}  // namespace pcdist::lidar::detail

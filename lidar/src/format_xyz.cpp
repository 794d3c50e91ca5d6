// .xyz / .txt: whitespace-separated x y z [extras...] per line; '#' starts a comment.
#include <algorithm>
#include <charconv>
#include <string>
#include <vector>

#include "point_file_internal.hpp"

namespace pcdist::lidar::detail {

namespace {

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char p, char q) {
           return (p | 0x20) == (q | 0x20);
         });
}

}  // namespace

PointFile read_xyz(std::string_view data, std::string_view name) {
  LineCursor lines(data);
  std::string_view line;
  std::vector<std::string_view> tokens;
  std::vector<std::string_view> header;  // tokens of a "# x y z a b" comment before the data
  std::vector<float> values;
  std::size_t columns = 0, first_line = 0, rows = 0;
  while (lines.next(line)) {
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) {
      if (columns == 0) {
        split_tokens(line.substr(hash + 1), tokens);
        if (tokens.size() >= 3 && iequals(tokens[0], "x") && iequals(tokens[1], "y") && iequals(tokens[2], "z"))
          header = tokens;
      }
      line = line.substr(0, hash);
    }
    split_tokens(line, tokens);
    if (tokens.empty()) continue;
    if (columns == 0) {
      if (tokens.size() < 3) {
        fail(name, line_pos(lines.line_number()),
             fmt::format("expected at least 3 columns (x y z), got {}", tokens.size()));
      }
      columns = tokens.size();
      first_line = lines.line_number();
      values.reserve(std::min<std::size_t>(data.size() / (2 * columns) + 1, std::size_t{1} << 24) * columns);
    } else if (tokens.size() != columns) {
      fail(name, line_pos(lines.line_number()),
           fmt::format("expected {} columns as on line {}, got {}", columns, first_line, tokens.size()));
    }
    for (std::size_t c = 0; c < columns; ++c) {
      float v = 0.0f;
      if (!parse_number(tokens[c], v)) {
        fail(name, line_pos(lines.line_number()), fmt::format("column {}: not a number: {}", c + 1, quote(tokens[c])));
      }
      values.push_back(v);
    }
    ++rows;
  }
  if (columns == 0) columns = 3;
  std::vector<std::string> names;
  if (header.size() == columns) {
    for (std::size_t c = 3; c < columns; ++c) names.emplace_back(header[c]);
  } else {
    names = column_names(3, columns);
  }
  return from_rows(values, rows, columns, std::move(names));
}

std::string encode_xyz(const PointFile& file) {
  const std::size_t n_extra = file.extra_names.size();
  std::string out = "# x y z";
  for (std::size_t k = 0; k < n_extra; ++k) {
    out += ' ';
    out += writable_name(file.extra_names[k], k + 3);
  }
  out += '\n';
  out.reserve(out.size() + static_cast<std::size_t>(file.points.rows()) * (3 + n_extra) * 12);
  char buf[64];
  const auto put = [&](float v, char sep) {
    // shortest representation that reads back as the same float32 (at most 9 significant digits)
    const auto res = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, res.ptr);
    out += sep;
  };
  for (Eigen::Index i = 0; i < file.points.rows(); ++i) {
    put(file.points(i, 0), ' ');
    put(file.points(i, 1), ' ');
    put(file.points(i, 2), n_extra ? ' ' : '\n');
    for (std::size_t k = 0; k < n_extra; ++k)
      put(file.extras(i, static_cast<Eigen::Index>(k)), k + 1 < n_extra ? ' ' : '\n');
  }
  return out;
}

}  // namespace pcdist::lidar::detail

#include "shard_flag.hpp"

#include <charconv>

#include <fmt/format.h>

#include "usage_error.hpp"

namespace pcdist::cli {
namespace {

bool parse_int(const std::string& text, int& value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end && !text.empty();
}

}  // namespace

evaluate::Shard parse_shard_flag(const std::string& text) {
  const auto slash = text.find('/');
  evaluate::Shard s;
  if (slash == std::string::npos || !parse_int(text.substr(0, slash), s.index) || !parse_int(text.substr(slash + 1), s.count) ||
      s.count < 1 || s.index < 1 || s.index > s.count) {
    throw UsageError(fmt::format("--shard: '{}' is not I/N with 1 <= I <= N (e.g. 2/8: the second of 8 shards)", text));
  }
  return s;
}

}  // namespace pcdist::cli

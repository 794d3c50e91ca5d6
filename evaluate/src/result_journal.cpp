#include "pcdist/evaluate/result_journal.hpp"

#include <filesystem>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

namespace pcdist::evaluate {
namespace {

using nlohmann::json;

constexpr const char* kClass = "pcdist::evaluate::ResultJournal";

/// The top-level keys in which two headers differ, for the message.
std::vector<std::string> differing_keys(const json& a, const json& b) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : a.items())
    if (!b.contains(key) || b[key] != value) keys.push_back(key);
  for (const auto& [key, value] : b.items())
    if (!a.contains(key)) keys.push_back(key);
  return keys;
}

}  // namespace

ResultJournal::ResultJournal(const std::string& out, const json& header) : path_(out + ".partial") {
  std::vector<std::string> kept_lines;
  if (std::ifstream in(path_); in) {
    std::string line;
    std::getline(in, line);
    const json earlier = json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (earlier.is_discarded() || earlier != header) {
      const auto keys = earlier.is_discarded() ? std::vector<std::string>{"(unreadable header)"} : differing_keys(earlier, header);
      throw std::runtime_error(fmt::format("{}: {}: an unfinished run with other settings (differs in: {}); delete it to "
                                           "start over, or write the output elsewhere", kClass, path_, fmt::join(keys, ", ")));
    }
    while (std::getline(in, line)) {
      json item = json::parse(line, nullptr, false);
      if (item.is_discarded() || !item.is_object() || !item.contains("name") || !item["name"].is_string()) break;  // torn tail
      if (in.eof()) break;  // the last line has no newline: the write was cut off
      auto name = item["name"].get<std::string>();  // before the move: json's operator= takes its argument by value
      finished_[std::move(name)] = std::move(item);
      kept_lines.push_back(line);
    }
  }
  // rewrite: the header, then the complete items only, so that new lines follow a clean end
  file_.open(path_, std::ios::trunc);
  if (!file_) throw std::runtime_error(fmt::format("{}: {}: cannot open for writing (the resume journal of {})", kClass, path_, out));
  file_ << header.dump() << '\n';
  for (const auto& l : kept_lines) file_ << l << '\n';
  file_.flush();
  if (!file_) throw std::runtime_error(fmt::format("{}: {}: write failed", kClass, path_));
}

void ResultJournal::append(const json& item) {
  file_ << item.dump() << '\n';
  file_.flush();
  if (!file_) throw std::runtime_error(fmt::format("{}: {}: write failed", kClass, path_));
}

void ResultJournal::remove() {
  file_.close();
  std::error_code ec;
  std::filesystem::remove(path_, ec);
}

}  // namespace pcdist::evaluate

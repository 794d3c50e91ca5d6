#pragma once
/// @file result_journal.hpp
/// Resumable long runs: the finished items of a run are journalled next to its output file, so a run
/// that is killed (a time limit, a pre-empted node) and started again recomputes only what is missing.

#include <fstream>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

namespace pcdist::evaluate {

/// OUT.partial, JSON lines: the first line is the run's header (everything that decides the results:
/// options, inputs, shard), each further line one finished item, an object with a string "name".
class ResultJournal {
 public:
  /// Opens the journal of `out`, loading the items of an earlier run with an identical header (a torn
  /// last line, from a run killed while writing it, is dropped), or starts a new one.
  /// @throws std::runtime_error "pcdist::evaluate::ResultJournal: OUT.partial: ..." when the journal holds a run
  ///   with another header (naming the keys that differ) or cannot be written
  ResultJournal(const std::string& out, const nlohmann::json& header);

  /// The items loaded from an earlier run, by name.
  [[nodiscard]] const std::map<std::string, nlohmann::json>& finished() const { return finished_; }
  [[nodiscard]] const std::string& path() const { return path_; }

  /// Appends one finished item (one line, flushed). @throws std::runtime_error when the write fails
  void append(const nlohmann::json& item);

  /// Removes the journal: call once the output file is written.
  void remove();

 private:
  std::string path_;
  std::ofstream file_;
  std::map<std::string, nlohmann::json> finished_;
};

}  // namespace pcdist::evaluate

#pragma once
/// @file
/// A batch's results: one JSON object a line (JSONL), each appended whole, so that a batch
/// killed at any instant leaves every finished row intact and at most a torn last line,
/// which the next open drops.

#include <cstddef>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace librarian::batch {

/// The rows of a results file, and the appending of more.
class ResultsFile {
 public:
  /// Opens `path` for appending (creating it and its folder). With `resume`, the rows already
  /// there are read (a torn last line, from a killed run, is cut off with a warning);
  /// without, an existing non-empty file is an error (nothing is overwritten).
  /// @throws InputError naming the file and line of a row that is not a JSON object with a
  /// string "key", or when the file cannot be opened.
  ResultsFile(std::filesystem::path path, bool resume);
  ~ResultsFile();
  ResultsFile(const ResultsFile&) = delete;
  ResultsFile& operator=(const ResultsFile&) = delete;

  /// The rows read at opening and appended since, in file order.
  const std::vector<nlohmann::json>& rows() const { return rows_; }
  /// Whether a row with this "key" is in the file.
  bool contains(const std::string& key) const { return keys_.count(key) != 0; }
  /// Appends `row` (an object with a string "key" not yet in the file) as one line in one
  /// write, flushed to the disk before it returns. @throws InputError for a row without a key
  /// or a key already there, RuntimeError when the write fails.
  void append(const nlohmann::json& row);
  /// How many bytes of a torn last line opening cut off (0: none).
  std::size_t torn_bytes() const { return torn_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::vector<nlohmann::json> rows_;
  std::set<std::string> keys_;
  std::size_t torn_ = 0;
};

/// Every row of a finished results file (no torn line allowed). @throws InputError naming
/// the file and line.
std::vector<nlohmann::json> read_results(const std::filesystem::path& path);

}  // namespace librarian::batch

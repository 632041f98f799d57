#include "librarian/batch/results_file.h"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "librarian/common/error.h"

namespace librarian::batch {
namespace {

std::string file_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// the rows of `text`; a last line without its newline is torn when `allow_torn`, else bad
std::vector<nlohmann::json> parse_rows(const std::string& text, const std::filesystem::path& path, bool allow_torn,
                                       std::size_t& complete_bytes) {
  std::vector<nlohmann::json> rows;
  std::size_t start = 0;
  complete_bytes = 0;
  for (int line = 1; start < text.size(); ++line) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos) {
      if (allow_torn) break;
      throw InputError(path.string() + ":" + std::to_string(line) + ": a last line without its newline (torn)");
    }
    const std::string row_text = text.substr(start, end - start);
    nlohmann::json row = nlohmann::json::parse(row_text, nullptr, false);
    if (!row.is_object() || !row.contains("key") || !row["key"].is_string())
      throw InputError(path.string() + ":" + std::to_string(line) + ": not a results row (a JSON object with a key)");
    rows.push_back(std::move(row));
    start = end + 1;
    complete_bytes = start;
  }
  return rows;
}

}  // namespace

ResultsFile::ResultsFile(std::filesystem::path path, bool resume) : path_(std::move(path)) {
  std::error_code ignored;
  if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path(), ignored);
  const bool exists = std::filesystem::exists(path_);
  if (exists && !resume && std::filesystem::file_size(path_) > 0)
    throw InputError(path_.string() + ": the results file exists; --resume finishes it, or name another");
  if (exists) {
    const std::string text = file_text(path_);
    std::size_t complete = 0;
    rows_ = parse_rows(text, path_, true, complete);
    torn_ = text.size() - complete;
    if (torn_ > 0) {
      spdlog::warn("{}: a torn last line ({} bytes, from a run killed mid-write) is cut off", path_.string(), torn_);
      std::filesystem::resize_file(path_, complete);
    }
    for (const nlohmann::json& row : rows_) {
      if (!keys_.insert(row["key"].get<std::string>()).second)
        throw InputError(path_.string() + ": the episode " + row["key"].get<std::string>() + " is in it twice");
    }
  }
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(path_.string() + ": cannot open for appending: " + std::strerror(errno));
}

ResultsFile::~ResultsFile() {
  if (fd_ >= 0) ::close(fd_);
}

void ResultsFile::append(const nlohmann::json& row) {
  if (!row.is_object() || !row.contains("key") || !row["key"].is_string())
    throw InputError("results row without a key");
  const std::string key = row["key"].get<std::string>();
  if (contains(key)) throw InputError("results: the episode " + key + " is already in " + path_.string());
  const std::string line = row.dump() + "\n";
  // one write: a kill leaves the line whole or torn, never two rows interleaved
  std::size_t written = 0;
  while (written < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + written, line.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw RuntimeError(path_.string() + ": cannot append a row: " + std::strerror(errno));
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd_) != 0) throw RuntimeError(path_.string() + ": cannot flush a row: " + std::strerror(errno));
  keys_.insert(key);
  rows_.push_back(row);
}

std::vector<nlohmann::json> read_results(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw InputError(path.string() + ": no such results file");
  std::size_t complete = 0;
  return parse_rows(file_text(path), path, false, complete);
}

}  // namespace librarian::batch

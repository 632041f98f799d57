#include "librarian/common/atomic_file.h"

#include <fstream>
#include <system_error>

#include "librarian/common/error.h"

namespace librarian {

namespace {

std::filesystem::path partial_path(const std::filesystem::path& path) { return path.string() + ".partial"; }

void write_partial(const std::filesystem::path& path, std::string_view contents) {
  std::error_code error;
  if (path.has_parent_path()) {
    std::filesystem::create_directories(path.parent_path(), error);
    if (error) throw RuntimeError(path.parent_path().string() + ": cannot create folder: " + error.message());
  }
  const std::filesystem::path temporary = partial_path(path);
  std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
  if (!out) throw RuntimeError(temporary.string() + ": cannot open for writing");
  out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
  out.flush();
  if (!out) {
    out.close();
    std::filesystem::remove(temporary, error);
    throw RuntimeError(path.string() + ": write failed (disk full?)");
  }
}

void move_into_place(const std::filesystem::path& path) {
  std::error_code error;
  std::filesystem::rename(partial_path(path), path, error);
  if (error) {
    std::filesystem::remove(partial_path(path), error);
    throw RuntimeError(path.string() + ": cannot replace the file: " + error.message());
  }
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  write_partial(path, contents);
  move_into_place(path);
}

void write_files_atomically(const std::vector<std::pair<std::filesystem::path, std::string>>& files) {
  std::size_t written = 0;
  try {
    for (const auto& [path, contents] : files) {
      write_partial(path, contents);
      ++written;
    }
  } catch (...) {
    std::error_code ignored;
    for (std::size_t i = 0; i < written; ++i) std::filesystem::remove(partial_path(files[i].first), ignored);
    throw;
  }
  for (const auto& [path, contents] : files) move_into_place(path);
}

}  // namespace librarian

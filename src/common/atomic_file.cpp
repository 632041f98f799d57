#include "librarian/common/atomic_file.h"

#include <fstream>
#include <system_error>

#include "librarian/common/error.h"

namespace librarian {

void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  std::error_code error;
  if (path.has_parent_path()) {
    std::filesystem::create_directories(path.parent_path(), error);
    if (error) throw RuntimeError(path.parent_path().string() + ": cannot create folder: " + error.message());
  }
  const std::filesystem::path temporary = path.string() + ".partial";
  {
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
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary, error);
    throw RuntimeError(path.string() + ": cannot replace the file: " + error.message());
  }
}

}  // namespace librarian

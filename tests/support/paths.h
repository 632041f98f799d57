#pragma once
// Where the tests find the source tree and the built command line.

#include <filesystem>
#include <string>

namespace librarian::testing {

inline std::filesystem::path source_dir() { return LIBRARIAN_SOURCE_DIR; }
inline std::filesystem::path librarian_binary() { return LIBRARIAN_BINARY; }

/// The whole contents of a file (empty when it cannot be read).
std::string read_file(const std::filesystem::path& path);

/// A fresh, empty folder under the system's temporary folder, removed with the object.
class TempDir {
 public:
  explicit TempDir(const std::string& tag);
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace librarian::testing

#include "librarian/scene/scene_description.h"

namespace librarian::testing {

/// scenes/plain_shelf.yaml: the robot before a plain shelf with a few boxes, no books; for
/// tests of the robot itself, fast to load and to step.
inline scene::SceneDescription plain_scene() {
  return scene::load_scene_file(source_dir() / "scenes/plain_shelf.yaml");
}

}  // namespace librarian::testing

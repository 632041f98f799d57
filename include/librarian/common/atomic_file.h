#pragma once
/// @file
/// Writing output files so that a failure never leaves a half-written one behind.

#include <filesystem>
#include <string_view>

namespace librarian {

/// Writes `contents` to a temporary file beside `path`, then renames it over `path`: readers
/// see the old file or the whole new one, never a part. Creates missing parent folders.
/// @throws RuntimeError naming the file when it cannot be written.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace librarian

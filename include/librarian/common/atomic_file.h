#pragma once
/// @file
/// Writing output files so that a failure never leaves a half-written one behind.

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace librarian {

/// Writes `contents` to a temporary file beside `path`, then renames it over `path`: readers
/// see the old file or the whole new one, never a part. Creates missing parent folders.
/// @throws RuntimeError naming the file when it cannot be written.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

/// Writes a set of files that belong together (an image pair and its calibration): every
/// temporary file is written first, and only when all are complete are they renamed into
/// place, so a failure while writing leaves the earlier set untouched.
/// @throws RuntimeError naming the file that failed.
void write_files_atomically(const std::vector<std::pair<std::filesystem::path, std::string>>& files);

}  // namespace librarian

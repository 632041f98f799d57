#include "librarian/common/atomic_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "librarian/common/error.h"
#include "support/paths.h"

namespace librarian {
namespace {

TEST(AtomicFileTest, WritesAndReplacesWholeFiles) {
  testing::TempDir dir("atomic");
  const auto path = dir.path() / "sub" / "out.txt";
  write_file_atomically(path, "first");
  EXPECT_EQ(testing::read_file(path), "first");
  write_file_atomically(path, "second, longer");
  EXPECT_EQ(testing::read_file(path), "second, longer");
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".partial"));
}

TEST(AtomicFileTest, FailureLeavesTheOldFileIntact) {
  testing::TempDir dir("atomic_fail");
  const auto path = dir.path() / "out.txt";
  write_file_atomically(path, "kept");
  // a folder where the temporary file would go makes the write fail
  std::filesystem::create_directories(path.string() + ".partial");
  EXPECT_THROW(write_file_atomically(path, "lost"), RuntimeError);
  EXPECT_EQ(testing::read_file(path), "kept");
}

TEST(AtomicFileTest, ASetIsReplacedWholeOrNotAtAll) {
  testing::TempDir dir("atomic_set");
  const auto a = dir.path() / "left.png", b = dir.path() / "right.png", c = dir.path() / "calibration.json";
  write_files_atomically({{a, "old a"}, {b, "old b"}, {c, "old c"}});
  // the last file of the new set cannot be written: none of the set changes
  std::filesystem::create_directories(c.string() + ".partial");
  EXPECT_THROW(write_files_atomically({{a, "new a"}, {b, "new b"}, {c, "new c"}}), RuntimeError);
  EXPECT_EQ(testing::read_file(a), "old a");
  EXPECT_EQ(testing::read_file(b), "old b");
  EXPECT_EQ(testing::read_file(c), "old c");
  EXPECT_FALSE(std::filesystem::exists(a.string() + ".partial"));
  std::filesystem::remove(c.string() + ".partial");
  write_files_atomically({{a, "new a"}, {b, "new b"}, {c, "new c"}});
  EXPECT_EQ(testing::read_file(c), "new c");
}

}  // namespace
}  // namespace librarian

#include "librarian/app/fetch_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/paths.h"
#include "support/run_command.h"

namespace librarian::app {
namespace {

using ::testing::HasSubstr;
using testing::run_librarian;

// the command's checks before any episode runs (the episode itself: tests/evaluation)
TEST(FetchCommandTest, BadOptionsAreInputErrorsBeforeTheEpisode) {
  const std::string scene = " --scene " + (testing::source_dir() / "scenes/library.yaml").string();
  auto result = run_librarian("fetch --title \"Vision of Signals, volume 5\" --video out.txt" + scene);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.stderr_text, HasSubstr("out.txt: --video writes an .mp4 or .avi file"));
  // a robot on the wire reads the library's own files: the catalog and the database
  result = run_librarian("fetch --title \"Vision of Signals, volume 5\" --driver lcm" + scene);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.stderr_text, HasSubstr("--driver lcm needs --catalog"));
  result = run_librarian("fetch --title \"Vision of Signals, volume 5\" --driver lcm --catalog c.tsv" + scene);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.stderr_text, HasSubstr("needs --database"));
  result = run_librarian("fetch --title \"Vision of Signals, volume 5\" --catalog c.tsv" + scene);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.stderr_text, HasSubstr("--catalog is for drivers other than sim"));
  result = run_librarian("fetch --book \"QA76 .A1\" --stale-bookcases 21" + scene);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.stderr_text, HasSubstr("--stale-bookcases"));
  result = run_librarian("fetch --title A --book \"QA76 .A1\"" + scene);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.stderr_text, HasSubstr("one of them"));
}

}  // namespace
}  // namespace librarian::app

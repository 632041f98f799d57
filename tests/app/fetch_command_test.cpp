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
  const std::string request = "fetch --title \"Vision of Signals, volume 5\"";
  struct Case {
    std::string arguments;
    const char* says;
  };
  const Case cases[] = {
      {request + " --video out.txt", "out.txt: --video writes an .mp4 or .avi file"},
      // a robot on the wire reads the library's own files: the catalog and the database
      {request + " --driver lcm", "--driver lcm needs --catalog"},
      {request + " --driver lcm --catalog c.tsv", "needs --database"},
      {request + " --catalog c.tsv", "--catalog is for drivers other than sim"},
      {"fetch --book \"QA76 .A1\" --stale-bookcases 21", "--stale-bookcases"},
      {"fetch --title A --book \"QA76 .A1\"", "one of them"},
  };
  for (const Case& c : cases) {
    const auto result = run_librarian(c.arguments + scene);
    EXPECT_EQ(result.exit_code, 2) << c.arguments;
    EXPECT_THAT(result.stderr_text, HasSubstr(c.says)) << c.arguments;
  }
}

}  // namespace
}  // namespace librarian::app

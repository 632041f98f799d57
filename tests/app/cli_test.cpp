#include "librarian/app/cli.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/run_command.h"

namespace librarian::app {
namespace {

using ::testing::HasSubstr;
using testing::run_librarian;

TEST(CliTest, HelpExplainsTheCommands) {
  const auto top = run_librarian("--help");
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_THAT(top.stdout_text, HasSubstr("render"));
  EXPECT_THAT(top.stdout_text, HasSubstr("--log-level"));
  EXPECT_THAT(top.stdout_text, HasSubstr("Exit codes"));
  const auto render = run_librarian("render --help");
  EXPECT_EQ(render.exit_code, 0);
  EXPECT_THAT(render.stdout_text, HasSubstr("--scene"));
  EXPECT_THAT(render.stdout_text, HasSubstr("--gl"));
  EXPECT_THAT(render.stdout_text, HasSubstr("--out"));
}

TEST(CliTest, BadUsageExitsWithTwo) {
  EXPECT_EQ(run_librarian("").exit_code, 2);
  EXPECT_EQ(run_librarian("fly").exit_code, 2);
  EXPECT_EQ(run_librarian("render").exit_code, 2);  // --out is required
  const auto gl = run_librarian("render --out /tmp/x --gl vulkan");
  EXPECT_EQ(gl.exit_code, 2);
  EXPECT_THAT(gl.stderr_text, HasSubstr("--gl"));
  EXPECT_EQ(run_librarian("--log-level loud render --out /tmp/x").exit_code, 2);
}

TEST(CliTest, ProgramOptionsMayFollowTheSubcommand) {
  const auto result = run_librarian("lcc check 'QA 1' --log-level warn");
  EXPECT_EQ(result.exit_code, 0) << result.stderr_text;
  EXPECT_EQ(result.stdout_text, "QA1\n");
}

TEST(CliTest, VersionPrintsAndSucceeds) {
  const auto version = run_librarian("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_THAT(version.stdout_text, HasSubstr("librarian"));
}

TEST(CliTest, InProcessEntryPointReturnsTheSameCodes) {
  const char* help[] = {"librarian", "--help"};
  testing::CommandResult ignored;
  EXPECT_EQ(run_cli(2, help), 0);
  const char* bad[] = {"librarian", "render", "--gl", "glide", "--out", "/tmp/x"};
  EXPECT_EQ(run_cli(6, bad), 2);
}

}  // namespace
}  // namespace librarian::app

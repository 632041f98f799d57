#include "librarian/app/common_options.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "librarian/common/error.h"
#include "librarian/sim/sim_backend.h"
#include "support/paths.h"
#include "support/run_command.h"

namespace librarian::app {
namespace {

using ::testing::HasSubstr;
using testing::run_librarian;

TEST(CommonOptionsTest, TheSharedOptionsParseOnAnyCommand) {
  CLI::App app;
  SceneOptions scene;
  DriverOptions driver;
  add_scene_options(app, scene);
  add_driver_options(app, driver);
  app.parse("--scene s.yaml --seed 7 --gl egl --driver sim", false);
  EXPECT_EQ(scene.scene_file(), std::optional<std::filesystem::path>("s.yaml"));
  EXPECT_EQ(scene.seed, 7u);
  EXPECT_EQ(scene.gl, "egl");
  EXPECT_EQ(driver.driver, "sim");
  EXPECT_EQ(SceneOptions{}.scene_file(), std::nullopt);
  EXPECT_THROW(app.parse("--gl vulkan", false), CLI::ValidationError);
  EXPECT_THROW(app.parse("--seed -1", false), CLI::ParseError);
}

TEST(CommonOptionsTest, AnUnregisteredDriverIsAUsageErrorListingTheRegisteredOnes) {
  EXPECT_EQ(robot_backends().names(), (std::vector<std::string>{"lcm", "sim"}));
  for (const char* command : {"render --out /tmp/x", "grasp --book \"QA76 .A1\"", "eval-vision", "calibrate-grasp",
                              "eval-grasp --scene scenes/default.yaml"}) {
    const auto result = run_librarian(std::string(command) + " --driver ros");
    EXPECT_EQ(result.exit_code, 2) << command;
    EXPECT_THAT(result.stderr_text, HasSubstr("'ros' is not a registered robot backend (registered: lcm, sim)"))
        << command;
  }
}

TEST(CommonOptionsTest, TheRobotConfigurationComesFromItsFileWithTheCommandLinesSceneAndSeed) {
  testing::TempDir dir("robot_config");
  const auto file = dir.path() / "robot.yaml";
  std::ofstream(file) << "gl: osmesa\n";
  DriverOptions driver;
  driver.robot_config = file.string();
  const evaluation::RobotMaker make = robot_maker(driver, "");
  const hal::Robot robot = make(evaluation::RobotRequest{testing::source_dir() / "scenes/plain_shelf.yaml", 3, {}});
  const std::shared_ptr<sim::SimSession> session = sim::find_session(robot);
  ASSERT_NE(session, nullptr);
  EXPECT_EQ(session->options().seed, 3u);
  EXPECT_EQ(session->options().gl, sim::GlBackend::osmesa);
  // the scene and seed are the command line's: the file may not contradict them
  std::ofstream(file) << "physics_centre: [1, 0, 1]\n";
  EXPECT_THAT([&] { robot_maker(driver, ""); }, ::testing::ThrowsMessage<InputError>(::testing::AllOf(
                                                    HasSubstr("robot.yaml:1:"), HasSubstr("physics.centre"))));
  std::ofstream(file) << "seed: 4\n";
  EXPECT_THAT([&] { robot_maker(driver, ""); }, ::testing::ThrowsMessage<InputError>(HasSubstr("robot.yaml:1:")));
  std::ofstream(file) << "gl: osmesa\ncolour: red\n";
  EXPECT_THAT([&] { robot_maker(driver, "")(evaluation::RobotRequest{}); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("unknown key 'colour'")));
  std::ofstream(file) << "- a list\n";
  EXPECT_THROW(robot_maker(driver, ""), InputError);
  // a configuration the backend refuses ends the benchmark before its first grasp, exit 2
  std::ofstream(file) << "colour: red\n";
  const auto benchmark =
      run_librarian("eval-grasp --scene " + (testing::source_dir() / "scenes/default.yaml").string() +
                    " --seeds 1..1 --books 1 --robot-config " + file.string());
  EXPECT_EQ(benchmark.exit_code, 2);
  EXPECT_THAT(benchmark.stderr_text, HasSubstr("unknown key 'colour'"));
  const auto typo = run_librarian("eval-grasp --scene " + (testing::source_dir() / "scenes/default.yaml").string() +
                                  " --scene " + (dir.path() / "no_such_scene.yaml").string() + " --seeds 1..1");
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_THAT(typo.stderr_text, HasSubstr("no_such_scene.yaml"));
  const auto missing = run_librarian("render --out " + (dir.path() / "out").string() + " --robot-config /no/such.yaml");
  EXPECT_EQ(missing.exit_code, 2);
}

}  // namespace
}  // namespace librarian::app

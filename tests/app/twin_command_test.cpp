// `librarian twin` and a client on `--driver lcm`, as a deployment runs them: two processes
// on the loopback multicast link.

#include "librarian/app/twin_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/paths.h"
#include "support/run_command.h"
#include "support/test_provider.h"

namespace librarian::app {
namespace {

using testing::BackgroundCommand;
using ::testing::HasSubstr;
using testing::run_librarian;
using testing::TempDir;

// the grasp command test's book: 1.8 cm, default scene, seed 1
constexpr const char* kBook = "QA791.84 .P641 X3 2013";

// a channel prefix of this process, and a robot configuration file that uses it
struct Link {
  explicit Link(const TempDir& dir, const std::string& extra = "")
      : prefix("TWINTEST" + std::to_string(::getpid()) + "_"), config(dir.path() / "robot.yaml") {
    std::ofstream(config) << "channel_prefix: " << prefix << "\nprovider: \"" << provider << "\"\n" << extra;
  }
  std::string prefix;
  std::string provider = testing::test_provider();
  std::filesystem::path config;
};

std::string twin_arguments(const Link& link, const std::string& extra = "") {
  return std::string("twin --seed 1 --book \"") + kBook + "\" --setup-error 0 --lockstep --channel-prefix " +
         link.prefix + " --provider '" + link.provider + "' " + extra;
}

std::string lcm_grasp_arguments(const Link& link, const TempDir& dir) {
  return std::string("grasp --driver lcm --robot-config ") + link.config.string() + " --catalog " +
         (dir.path() / "scene" / "catalog.tsv").string() + " --book \"" + kBook + "\"";
}

// the library's catalog, as a deployment's client reads it
void write_catalog(const TempDir& dir) {
  const auto scene = run_librarian("scene --seed 1 --out " + (dir.path() / "scene").string());
  ASSERT_EQ(scene.exit_code, 0) << scene.stderr_text;
}

std::vector<std::string> phases(const nlohmann::json& result) {
  std::vector<std::string> p;
  for (const auto& e : result["events"]) p.push_back(e["phase"].get<std::string>());
  return p;
}

TEST(TwinCommandTest, AGraspOnDriverLcmAgainstTheLockstepTwinEndsAsOnDriverSim) {
  TempDir dir("twin_grasp");
  write_catalog(dir);
  const auto sim = run_librarian(std::string("grasp --seed 1 --setup-error 0 --book \"") + kBook + "\"");
  ASSERT_EQ(sim.exit_code, 0) << sim.stderr_text;
  // what is compared is the episode, not how fast a loaded machine answers: a long link timeout
  const Link link(dir, "connect_timeout: 60\nlink_timeout: 20\n");
  BackgroundCommand twin(twin_arguments(link, "--idle-exit 8"));
  const auto lcm = run_librarian(lcm_grasp_arguments(link, dir));
  ASSERT_EQ(lcm.exit_code, 0) << lcm.stdout_text << lcm.stderr_text << twin.stderr_so_far();
  const auto served = twin.wait(30.0);
  ASSERT_TRUE(served) << "the twin did not end after its client";
  ASSERT_EQ(served->exit_code, 0) << served->stderr_text;

  const nlohmann::json s = nlohmann::json::parse(sim.stdout_text);
  const nlohmann::json l = nlohmann::json::parse(lcm.stdout_text);
  EXPECT_TRUE(l["success"].get<bool>());
  for (const char* key : {"success", "failure", "reason", "refused", "seen_width_mm", "book"})
    EXPECT_EQ(l[key], s[key]) << key;
  EXPECT_EQ(phases(l), phases(s));
  // the same physics step for step; the sensors' noise is drawn per sample, and the twin
  // samples once a step where the simulator in-process samples at every read
  EXPECT_NEAR(l["time_s"].get<double>(), s["time_s"].get<double>(), 0.05 * s["time_s"].get<double>());

  const nlohmann::json report = nlohmann::json::parse(served->stdout_text);
  EXPECT_GT(report["steps"].get<int>(), 1000);
  EXPECT_GT(report["frames"].get<int>(), 5);
  for (const char* key : {"refused_commands", "expirations", "dropped_malformed", "dropped_out_of_order"})
    EXPECT_EQ(report[key].get<int>(), 0) << key;
  EXPECT_EQ(report["lost_commands"].get<int>(), 0);
}

TEST(TwinCommandTest, AGraspOnDriverLcmAgainstAPacedTwinRunsToItsEndWithNoFaultOfTheLink) {
  TempDir dir("twin_paced_grasp");
  write_catalog(dir);
  // the twin on the wall clock at a quarter speed, as a slower simulator runs: its renders
  // stop its time, and the client's receiving thread carries the arm's command over the
  // frames it waits for. A deadline of 10 cycles, not 3: a test beside others is no real-time
  // process. The sensors' noise is another draw each run, so the grasp's own outcome may
  // differ from --driver sim's (docs/benchmarks.md, The paced twin); the link's must not.
  const Link link(dir, "connect_timeout: 60\n");
  BackgroundCommand twin(std::string("twin --seed 1 --book \"") + kBook +
                         "\" --setup-error 0 --pace 0.25 --expiry-cycles 10 --idle-exit 3 --channel-prefix " +
                         link.prefix + " --provider '" + link.provider + "'");
  const auto lcm = run_librarian(lcm_grasp_arguments(link, dir));
  ASSERT_TRUE(lcm.exit_code == 0 || lcm.exit_code == 1) << lcm.stdout_text << lcm.stderr_text;
  const auto served = twin.wait(30.0);
  ASSERT_TRUE(served) << "the twin did not end after its client";
  ASSERT_EQ(served->exit_code, 0) << served->stderr_text;

  const nlohmann::json l = nlohmann::json::parse(lcm.stdout_text);
  const std::string failure = l["failure"].get<std::string>();
  EXPECT_NE(failure, "device_error") << l["reason"];
  EXPECT_NE(failure, "approach_move_failed") << l["reason"];
  EXPECT_THAT(phases(l), ::testing::Contains("left_nail")) << l["reason"];  // it reached the book
  const nlohmann::json report = nlohmann::json::parse(served->stdout_text);
  EXPECT_GT(report["frames"].get<int>(), 5);
  EXPECT_GE(report["slips"].get<int>(), 1);  // a render takes longer than a cycle
  EXPECT_EQ(report["refused_commands"].get<int>(), 0);
}

// the fetch tests' request on the library floor, seed 1 (development): on A2 module 0 shelf 3
constexpr const char* kFetchBook = "HC9382.23 .D5 1951 v.5";

TEST(TwinCommandTest, AFetchOnDriverLcmAgainstTheTwinFindsTheBookWhereTheSimulatorDoes) {
  TempDir dir("twin_fetch");
  const std::string library = (testing::source_dir() / "scenes/library.yaml").string();
  const auto scene = run_librarian("scene --scene " + library + " --seed 1 --out " + (dir.path() / "scene").string());
  ASSERT_EQ(scene.exit_code, 0) << scene.stderr_text;
  const Link link(dir, "connect_timeout: 60\nlink_timeout: 20\n");
  BackgroundCommand twin("twin --scene " + library + " --seed 1 --fetch \"" + kFetchBook +
                         "\" --lockstep --idle-exit 8 --channel-prefix " + link.prefix + " --provider '" +
                         link.provider + "'");
  // the robot's own files: the catalog, and the database it reads and updates
  const auto lcm = run_librarian("fetch --driver lcm --robot-config " + link.config.string() + " --scene " + library +
                                 " --catalog " + (dir.path() / "scene" / "catalog.tsv").string() + " --database " +
                                 (dir.path() / "scene" / "library.sqlite").string() + " --book \"" + kFetchBook +
                                 "\" --search-only");
  ASSERT_EQ(lcm.exit_code, 0) << lcm.stdout_text << lcm.stderr_text << twin.stderr_so_far();
  const auto served = twin.wait(30.0);
  ASSERT_TRUE(served) << "the twin did not end after its client";
  ASSERT_EQ(served->exit_code, 0) << served->stderr_text;

  // --driver sim finds this book there, read, in four views (the top shelf, the lowest in
  // sight, the one above, its own; FetchRefereeTest fetches it whole): the same search over
  // the wire, its place the ground truth's
  const nlohmann::json l = nlohmann::json::parse(lcm.stdout_text);
  const nlohmann::json report = nlohmann::json::parse(served->stdout_text);
  ASSERT_TRUE(l["found"].get<bool>()) << lcm.stdout_text << served->stdout_text;
  EXPECT_EQ(l["verdict"], "found");
  const nlohmann::json manifest = nlohmann::json::parse(testing::read_file(dir.path() / "scene" / "manifest.json"));
  for (const nlohmann::json& book : manifest["books"]) {
    if (book["call_number"] != kFetchBook) continue;
    EXPECT_EQ(l["search"]["place"]["bookcase"], book["bookcase"]);
    EXPECT_EQ(l["search"]["place"]["module"], book["module"]);
    EXPECT_EQ(l["search"]["place"]["shelf"], book["shelf"]);
  }
  EXPECT_EQ(l["search"]["views"].get<int>(), 4);
  EXPECT_EQ(l["replans"].get<int>(), 0);
  EXPECT_GT(report["frames"].get<int>(), 5);
  for (const char* key :
       {"refused_commands", "expirations", "dropped_malformed", "dropped_out_of_order", "lost_commands"})
    EXPECT_EQ(report[key].get<int>(), 0) << key;
}

TEST(TwinCommandTest, TheShadowFollowsTheRobotOnTheWireAndRecordsIt) {
  TempDir dir("twin_shadow");
  write_catalog(dir);
  const Link link(dir, "connect_timeout: 60\nlink_timeout: 20\n");
  BackgroundCommand robot(twin_arguments(link, "--idle-exit 8"));
  const auto video = dir.path() / "shadow.mp4";
  BackgroundCommand shadow("twin --shadow --seed 1 --idle-exit 8 --channel-prefix " + link.prefix + " --provider '" +
                           link.provider + "' --video " + video.string());
  const auto lcm = run_librarian(lcm_grasp_arguments(link, dir));
  ASSERT_EQ(lcm.exit_code, 0) << lcm.stderr_text;
  ASSERT_TRUE(robot.wait(30.0));
  const auto followed = shadow.wait(30.0);
  ASSERT_TRUE(followed) << "the shadow did not end after the robot went quiet";
  ASSERT_EQ(followed->exit_code, 0) << followed->stderr_text;
  const nlohmann::json report = nlohmann::json::parse(followed->stdout_text);
  EXPECT_GT(report["followed_states"].get<int>(), 100);
  EXPECT_GT(report["video_frames"].get<int>(), 10);
  EXPECT_TRUE(std::filesystem::exists(video));
  // the grasp's nails on the books are its work, not collisions
  EXPECT_TRUE(report["predicted_collisions"].empty()) << report.dump();
}

TEST(TwinCommandTest, AGraspWhoseTwinGoesAwayEndsWithAClearErrorNotAHang) {
  TempDir dir("twin_lost");
  write_catalog(dir);
  const Link link(dir, "connect_timeout: 60\n");
  // the twin ends on SIGTERM, mid-grasp: its client hears nothing more
  BackgroundCommand twin(twin_arguments(link));
  for (int i = 0; i < 600 && twin.stderr_so_far().find("twin: serving") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  BackgroundCommand client(lcm_grasp_arguments(link, dir));
  std::this_thread::sleep_for(std::chrono::seconds(3));
  twin.terminate();
  ASSERT_TRUE(twin.wait(10.0));
  const auto start = std::chrono::steady_clock::now();
  const auto result = client.wait(10.0);
  ASSERT_TRUE(result) << "the client hangs without its robot";
  const double after = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(after, 3.0);  // the link timeout's 1 s, and the end of the episode
  EXPECT_EQ(result->exit_code, 1) << result->stdout_text << result->stderr_text;
  EXPECT_THAT(result->stderr_text, HasSubstr("the link to the robot is lost"));
  const nlohmann::json j = nlohmann::json::parse(result->stdout_text);
  EXPECT_FALSE(j["success"].get<bool>());
  EXPECT_THAT(j["reason"].get<std::string>(), HasSubstr("the link to the robot was lost"));
}

TEST(TwinCommandTest, WithNoRobotOnTheLinkTheClientSaysWhereItLooked) {
  TempDir dir("twin_none");
  write_catalog(dir);
  const Link link(dir, "connect_timeout: 0.5\n");
  const auto result = run_librarian(lcm_grasp_arguments(link, dir));
  EXPECT_NE(result.exit_code, 0);
  EXPECT_THAT(result.stderr_text, HasSubstr(link.prefix + "LIBRARIAN_"));
  EXPECT_THAT(result.stderr_text, HasSubstr("librarian twin"));
}

TEST(TwinCommandTest, TheRefereedCommandsOnDriverLcmSayTheyNeedTheSimulator) {
  for (const char* command : {"eval-grasp --scene scenes/default.yaml", "calibrate-grasp", "eval-vision"}) {
    const auto result = run_librarian(std::string(command) + " --driver lcm");
    EXPECT_EQ(result.exit_code, 2) << command;
    EXPECT_THAT(result.stderr_text, HasSubstr("needs the simulator")) << command;
  }
}

TEST(TwinCommandTest, BadTwinOptionsAreUsageErrors) {
  EXPECT_EQ(run_librarian("twin --pace 0").exit_code, 2);
  EXPECT_EQ(run_librarian("twin --channel-prefix 'a b' --lockstep").exit_code, 2);
  EXPECT_EQ(run_librarian("twin --video x.mp4").exit_code, 2);  // records only the shadow
  EXPECT_EQ(run_librarian("twin --shadow --lockstep").exit_code, 2);
  EXPECT_EQ(run_librarian("twin --book \"QA76 .A1\" --fetch \"QA76 .A1\"").exit_code, 2);
  const auto help = run_librarian("twin --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.stdout_text, HasSubstr("--lockstep"));
}

}  // namespace
}  // namespace librarian::app

#include "librarian/app/twin_command.h"

#include <csignal>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include <spdlog/spdlog.h>
#include "librarian/app/cli.h"
#include "librarian/app/common_options.h"

#include <array>
#include <chrono>
#include <optional>

#include "librarian/app/video_writer.h"
#include "librarian/bridge/conversions.h"
#include "librarian/bridge/lcm_link.h"
#include "librarian/bridge/robot_server.h"
#include "librarian/common/error.h"
#include "librarian/evaluation/grasp_benchmark.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian/lcc/call_number.h"
#include "librarian/scene/scene_description.h"
#include "librarian/sim/shadow.h"
#include "librarian/sim/sim_backend.h"
#include "librarian/tasks/robot_session.h"
#include "librarian_msgs/arm_status_t.hpp"
#include "librarian_msgs/base_odometry_t.hpp"
#include "librarian_msgs/gripper_status_t.hpp"

namespace librarian::app {
namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_stop_signal(int) { g_stop.store(true); }

// what `librarian twin` was asked
struct TwinOptions {
  SceneOptions scene;
  std::string book;
  std::string fetch;
  double setup_error = 0.01;
  bool lockstep = false;
  bridge::RobotServerOptions server;
  bool shadow = false;
  std::string video;
  double horizon = 0.2;
  double video_rate = 10.0;
};

// the simulator's economy of a fetch of `code`: the books free around where it stands, none
// when the shelves lack it (a refereed fetch's choice, from the ground truth)
std::optional<std::array<double, 3>> fetch_centre(const TwinOptions& o, const std::string& code) {
  const scene::World world = scene::build_world(scene::load_scene_or_default(o.scene.scene_file()), o.scene.seed);
  const std::string canonical = lcc::parse_or_throw(code).canonical();
  for (const scene::GeneratedBook& b : world.library.books) {
    if (b.call_number == canonical) return b.position;
  }
  spdlog::info("twin: {} is not on the shelves: every book stays welded", canonical);
  return std::nullopt;
}

// the robot of the scene, set up before `book` as a refereed grasp is (when one is named), or
// at its dock with the books around `fetch` free
hal::Robot twin_robot(const TwinOptions& o) {
  DriverOptions sim;
  const evaluation::RobotMaker make = robot_maker(sim, o.scene.gl);
  if (!o.fetch.empty())
    return make(evaluation::RobotRequest{o.scene.scene_file(), o.scene.seed, fetch_centre(o, o.fetch)});
  if (o.book.empty()) return make(evaluation::RobotRequest{o.scene.scene_file(), o.scene.seed, std::nullopt});
  const scene::World world = scene::build_world(scene::load_scene_or_default(o.scene.scene_file()), o.scene.seed);
  const scene::GeneratedBook& book = evaluation::find_shelved_book(world.library, o.book);
  hal::Robot robot = make(evaluation::RobotRequest{o.scene.scene_file(), o.scene.seed, book.position});
  evaluation::GraspReferee referee(sim::find_session(robot), book.call_number);
  referee.place_at_reading_view(evaluation::setup_offset(o.scene.seed, o.setup_error),
                                tasks::default_grasp_task_options().reach);
  return robot;
}

nlohmann::json to_json(const bridge::ServeReport& r) {
  return {{"steps", r.steps},
          {"frames", r.frames},
          {"robot_time_s", r.robot_time},
          {"refused_commands", r.refused_commands},
          {"expirations", r.expirations},
          {"emergency_stops", r.emergency_stops},
          {"force_freezes", r.force_freezes},
          {"lost_commands", r.lost_commands},
          {"slips", r.slips},
          {"slipped_time_s", r.slipped_time},
          {"peak_joint_acceleration", r.peak_joint_acceleration},
          {"peak_force_n", r.peak_force},
          {"received", r.received.accepted},
          {"dropped_malformed", r.received.malformed},
          {"dropped_out_of_order", r.received.out_of_order},
          {"failure", r.failure}};
}

// the latest of what the followed robot publishes, and the shadow's bookkeeping
struct Followed {
  std::optional<librarian_msgs::arm_status_t> arm;
  std::optional<librarian_msgs::base_odometry_t> odometry;
  std::optional<librarian_msgs::gripper_status_t> gripper;
  bool fresh = false;  // an arm status not followed yet
};

sim::FollowedState followed_state(const Followed& f) {
  sim::FollowedState s;
  s.time = bridge::from_utime(f.arm->utime).count();
  s.joints = Eigen::Map<const Eigen::VectorXd>(f.arm->position, 7);
  s.joint_velocities = Eigen::Map<const Eigen::VectorXd>(f.arm->velocity, 7);
  if (f.odometry) {
    s.base = {f.odometry->x, f.odometry->y, f.odometry->yaw};
    s.base_twist = {f.odometry->vx, f.odometry->vy, f.odometry->wz};
  }
  if (f.gripper) s.gripper_width = f.gripper->width;
  return s;
}

// follows a robot's published state into the scene, records it, warns of collisions ahead
int run_shadow(const TwinOptions& o) {
  hal::Robot robot =
      robot_maker(DriverOptions{}, o.scene.gl)(evaluation::RobotRequest{o.scene.scene_file(), o.scene.seed, {}});
  sim::Shadow shadow(sim::find_session(robot), o.horizon);
  bridge::LcmLink link(o.server.provider, o.server.channel_prefix);
  Followed f;
  link.subscribe<librarian_msgs::arm_status_t>(messages::kArmStatus, [&](const librarian_msgs::arm_status_t& m) {
    f.arm = m;
    f.fresh = true;
  });
  link.subscribe<librarian_msgs::base_odometry_t>(messages::kBaseOdometry,
                                                  [&](const librarian_msgs::base_odometry_t& m) { f.odometry = m; });
  link.subscribe<librarian_msgs::gripper_status_t>(messages::kGripperStatus,
                                                   [&](const librarian_msgs::gripper_status_t& m) { f.gripper = m; });
  std::optional<VideoFile> video;
  nlohmann::json collisions = nlohmann::json::array();
  std::int64_t followed = 0;
  double next_frame = -1.0;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  std::cerr << "twin: shadowing the robot on " << o.server.provider << std::endl;
  auto last_heard = std::chrono::steady_clock::now();
  while (!g_stop.load()) {
    link.handle(std::chrono::milliseconds(50));
    if (!f.fresh) {
      const bool idle =
          o.server.idle_exit > 0.0 && followed > 0 &&
          std::chrono::steady_clock::now() - last_heard > std::chrono::duration<double>(o.server.idle_exit);
      if (idle) break;
      continue;
    }
    f.fresh = false;
    last_heard = std::chrono::steady_clock::now();
    const sim::FollowedState state = followed_state(f);
    for (const sim::PredictedCollision& c : shadow.follow(state)) {
      spdlog::warn("shadow: at {:.3f} s the robot's {} is heading into {} (within {} s)", c.time, c.robot_geom,
                   c.world_geom, o.horizon);
      collisions.push_back({{"t", c.time}, {"robot_geom", c.robot_geom}, {"world_geom", c.world_geom}});
    }
    ++followed;
    if (!o.video.empty() && state.time >= next_frame) {
      const cv::Mat frame = shadow.frame();
      if (!video) video.emplace(o.video, o.video_rate, frame.size());
      video->add(frame);
      next_frame = state.time + 1.0 / o.video_rate;
    }
  }
  if (video) video->finish();
  const nlohmann::json report = {{"followed_states", followed},
                                 {"video_frames", video ? video->frames() : 0},
                                 {"predicted_collisions", collisions},
                                 {"dropped_malformed", link.totals().malformed},
                                 {"dropped_out_of_order", link.totals().out_of_order}};
  std::cout << report.dump(2) << std::endl;
  return kSuccess;
}

int run_twin(TwinOptions o) {
  if (o.shadow) {
    if (o.lockstep || !o.book.empty() || !o.fetch.empty())
      throw InputError("twin --shadow follows a robot: --lockstep, --book and --fetch are for a simulated one");
    return run_shadow(o);
  }
  if (!o.video.empty()) throw InputError("twin --video records the shadow: add --shadow");
  if (!o.book.empty() && !o.fetch.empty())
    throw InputError("twin: --book sets a grasp up, --fetch a fetch: one of them");
  o.server.stepping = o.lockstep ? bridge::Stepping::lockstep : bridge::Stepping::paced;
  o.server.joint_limits = kinematics::librarian_arm_model().limits();
  tasks::RobotSession robot(twin_robot(o));
  tasks::start_robot(robot.robot());
  bridge::RobotServer server(robot.robot(), o.server);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  std::cerr << "twin: serving " << (o.scene.scene.empty() ? "the default scene" : o.scene.scene) << ", seed "
            << o.scene.seed << ", on " << o.server.provider
            << (o.server.channel_prefix.empty() ? "" : " (channels " + o.server.channel_prefix + "*)") << ", "
            << (o.lockstep ? std::string("in lockstep with its client") : "paced at " + std::to_string(o.server.pace))
            << std::endl;
  const bridge::ServeReport report = server.serve(g_stop);
  std::cout << to_json(report).dump(2) << std::endl;
  return report.failure.empty() ? kSuccess : kRuntimeFailure;
}

}  // namespace

std::function<int()> add_twin_command(CLI::App& app) {
  auto o = std::make_shared<TwinOptions>();
  CLI::App* command = app.add_subcommand(
      "twin",
      "Run the simulator as a stand-in for the real robot on the LCM link: it serves the channels the robot's "
      "hardware-side processes serve (docs/messages.md), with the same safety checks, to clients such as "
      "`librarian grasp --driver lcm`. Paced to the wall clock by default; --lockstep advances only when the "
      "client asks, step for step the same as --driver sim. Ends on Ctrl-C, SIGTERM or --idle-exit, and prints "
      "what it served as JSON.");
  add_scene_options(*command, o->scene);
  command->add_option("--book", o->book,
                      "Set the robot up before this book's label first, as `grasp --driver sim` does (a call number)");
  command->add_option("--fetch", o->fetch,
                      "Serve a fetch of this book (a call number): the robot at its dock, the books around the "
                      "book's place free, as `fetch --driver sim` sets the library up (the simulator's economy: "
                      "the rest are welded to their shelves)");
  command->add_option("--setup-error", o->setup_error, "With --book: the set-up's largest sideways error, m")
      ->check(CLI::Range(0.0, 0.03));
  command->add_flag("--lockstep", o->lockstep, "Advance only on the client's step requests");
  command->add_option("--pace", o->server.pace, "Robot seconds per wall second when paced (default 1)")
      ->check(CLI::Range(0.01, 10.0));
  command->add_option("--provider", o->server.provider, "LCM URL (default: loopback multicast, ttl 0)");
  command->add_option("--channel-prefix", o->server.channel_prefix,
                      "Prefix of every channel (letters, digits, '_'): robots apart on one network");
  command
      ->add_option("--expiry-cycles", o->server.expiry_cycles,
                   "Control periods without a fresh command before the arm and base stop (default 3)")
      ->check(CLI::Range(1, 1000));
  command
      ->add_option("--max-joint-acceleration", o->server.max_joint_acceleration,
                   "rad/s^2: commands that change a joint's velocity faster are refused (default 0: not checked)")
      ->check(CLI::NonNegativeNumber);
  command
      ->add_option("--force-limit", o->server.force_limit,
                   "N: a force on the wrist above this freezes the arm (default 150)")
      ->check(CLI::PositiveNumber);
  command
      ->add_option("--idle-exit", o->server.idle_exit,
                   "End this many wall seconds after the client was last heard (default 0: never)")
      ->check(CLI::NonNegativeNumber);
  command->add_flag("--shadow", o->shadow,
                    "Follow a robot's published state (arm, base, jaws) instead of simulating one: render it, warn "
                    "of collisions its motion heads into");
  command->add_option("--video", o->video, "With --shadow: record the left camera over an outside view (.mp4, .avi)");
  command->add_option("--horizon", o->horizon, "With --shadow: s of motion ahead checked for collisions (default 0.2)")
      ->check(CLI::Range(0.0, 2.0));
  command->add_option("--video-rate", o->video_rate, "With --shadow: frames per second of robot time (default 10)")
      ->check(CLI::Range(1.0, 60.0));
  return [o] { return run_twin(*o); };
}

}  // namespace librarian::app

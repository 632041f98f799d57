#include "librarian/app/render_command.h"

#include <spdlog/spdlog.h>

#include <iostream>
#include <memory>
#include <opencv2/imgcodecs.hpp>

#include "librarian/app/cli.h"
#include "librarian/common/atomic_file.h"
#include "librarian/common/error.h"
#include "librarian/controllers/joint_motion.h"
#include "librarian/hal/calibration_io.h"
#include "librarian/kinematics/inverse_kinematics.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian/scene/scene_description.h"
#include "librarian/sim/gl_context.h"
#include "librarian/tasks/robot_session.h"
#include "librarian/tasks/stereo_capture.h"

namespace librarian::app {
namespace {

std::string encode_png(const cv::Mat& image, const std::string& what) {
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", image, bytes)) throw RuntimeError("cannot encode " + what + " as PNG");
  return std::string(bytes.begin(), bytes.end());
}

// the camera where the scene's robot.view puts it, through the arm's own motion
void move_camera_to_view(hal::Robot& robot, const kinematics::ArmModel& arm, const scene::SceneDescription& scene) {
  const Eigen::Vector3d target(scene.robot.view.target[0], scene.robot.view.target[1], scene.robot.view.target[2]);
  const Eigen::Isometry3d camera_goal =
      controllers::look_at_from_base(target, scene.robot.view.distance, robot.base->odometry().pose);
  const kinematics::IkResult ik =
      kinematics::solve_ik(arm, camera_goal, kinematics::frames::kCamera, robot.arm->joint_state().position);
  if (!ik.converged) {
    throw InputError((scene.source.empty() ? std::string("scene") : scene.source) +
                     ": robot.view: the arm cannot put the camera there (IK left " +
                     std::to_string(ik.position_error * 1000.0) + " mm, " + std::to_string(ik.orientation_error) +
                     " rad)");
  }
  spdlog::info("moving the camera to the view ({} IK iterations)", ik.iterations);
  const controllers::LoopResult move = controllers::move_arm_to(robot, ik.q);
  if (!move.ok()) {
    throw RuntimeError(std::string("arm motion to the view: ") + controllers::to_string(move.outcome) + ": " +
                       move.detail);
  }
}

// where the view was taken, as the robot believed it from its own readings
nlohmann::json capture_json(hal::Robot& robot, const kinematics::ArmModel& arm, double robot_time) {
  const Eigen::Isometry3d base_T_ee = arm.forward(robot.arm->joint_state().position, kinematics::frames::kTcp);
  nlohmann::json pose = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    pose.push_back(
        {base_T_ee.matrix()(r, 0), base_T_ee.matrix()(r, 1), base_T_ee.matrix()(r, 2), base_T_ee.matrix()(r, 3)});
  }
  const hal::Pose2d& base = robot.base->odometry().pose;
  return {{"base_T_ee", pose}, {"base_odometry", {base.x, base.y, base.yaw}}, {"robot_time_s", robot_time}};
}

}  // namespace

RenderReport render_stereo_view(const RenderOptions& options) {
  // read the scene first: bad input fails before anything starts
  const scene::SceneDescription scene = scene::load_scene_or_default(options.scene.scene_file());
  if (!options.scene.gl.empty()) sim::parse_gl_backend(options.scene.gl);
  std::error_code error;
  if (std::filesystem::exists(options.out, error) && !std::filesystem::is_directory(options.out, error)) {
    throw InputError(options.out.string() + ": --out names a file; it must be a folder");
  }
  tasks::RobotSession session(robot_maker(options.driver, options.scene.gl)(
      evaluation::RobotRequest{options.scene.scene_file(), options.scene.seed, std::nullopt}));
  hal::Robot& robot = session.robot();
  tasks::start_robot(robot);
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  move_camera_to_view(robot, arm, scene);
  const tasks::StereoPair pair = tasks::capture_pair(robot);
  // the same view at the full read-out, the arm still
  const tasks::StereoPair stills = options.stills ? tasks::capture_full_pair(robot) : tasks::StereoPair{};

  RenderReport report;
  report.left = options.out / "left.png";
  report.right = options.out / "right.png";
  report.calibration = options.out / "calibration.json";
  report.robot_time = robot.clock->now().count();
  const nlohmann::json capture = capture_json(robot, arm, report.robot_time);
  nlohmann::json calibration = hal::calibration_to_json(robot.camera->calibration());
  calibration["capture"] = capture;
  // encode everything, then write the set as one: a failure leaves the earlier set whole
  std::vector<std::pair<std::filesystem::path, std::string>> files = {
      {report.left, encode_png(pair.left, "the left image")},
      {report.right, encode_png(pair.right, "the right image")},
      {report.calibration, calibration.dump(2) + "\n"}};
  if (options.stills) {
    report.left_still = options.out / "left_still.png";
    report.right_still = options.out / "right_still.png";
    report.still_calibration = options.out / "calibration_still.json";
    nlohmann::json still_calibration = hal::calibration_to_json(robot.camera->calibration(hal::Readout::full));
    still_calibration["capture"] = capture;
    files.emplace_back(*report.left_still, encode_png(stills.left, "the left still"));
    files.emplace_back(*report.right_still, encode_png(stills.right, "the right still"));
    files.emplace_back(*report.still_calibration, still_calibration.dump(2) + "\n");
  }
  write_files_atomically(files);
  return report;
}

std::function<int()> add_render_command(CLI::App& app) {
  auto options = std::make_shared<RenderOptions>();
  CLI::App* command = app.add_subcommand(
      "render", "Render the robot's stereo view of a scene to DIR/left.png, DIR/right.png and DIR/calibration.json.");
  add_scene_options(*command, options->scene);
  add_driver_options(*command, options->driver);
  command->add_option("--out", options->out, "Output folder (created if missing)")->required();
  command->add_flag(
      "--still", options->stills,
      "Also grab the view at the camera's full read-out (the scene's camera.full_readout_factor times the "
      "pixels each way, the same field): DIR/left_still.png, DIR/right_still.png and DIR/calibration_still.json");
  return [options] {
    const RenderReport report = render_stereo_view(*options);
    nlohmann::json summary = {{"left", report.left.string()},
                              {"right", report.right.string()},
                              {"calibration", report.calibration.string()},
                              {"robot_time_s", report.robot_time}};
    if (report.left_still) {
      summary["left_still"] = report.left_still->string();
      summary["right_still"] = report.right_still->string();
      summary["still_calibration"] = report.still_calibration->string();
    }
    std::cout << summary.dump() << std::endl;
    return static_cast<int>(kSuccess);
  };
}

}  // namespace librarian::app

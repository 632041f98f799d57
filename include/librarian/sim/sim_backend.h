#pragma once
/// @file
/// The `sim` backend: the hardware interfaces over the in-process MuJoCo world.

#include <cstdint>
#include <memory>
#include <optional>

#include "librarian/hal/robot.h"
#include "librarian/kinematics/arm_model.h"
#include "librarian/scene/mjcf_writer.h"
#include "librarian/scene/scene_description.h"
#include "librarian/sim/gl_context.h"
#include "librarian/sim/odometry_errors.h"
#include "librarian/sim/renderer.h"
#include "librarian/sim/robot_world.h"

namespace librarian::sim {

/// What the sim backend needs to build its world.
struct SimBackendOptions {
  scene::SceneDescription scene;
  /// Seed of the scene's procedural content (books, labels).
  std::uint64_t seed = 1;
  GlBackend gl = GlBackend::osmesa;
  /// Control period the devices expect between write()s (the PA-10 loop: 2 ms).
  double control_period = 0.002;
  ServoGains gains;
};

/// Loads a generated world with the built-in robot model, from memory.
/// @throws InputError naming `source` when MuJoCo rejects it.
std::shared_ptr<const Model> load_world_model(const scene::World& world, const std::string& source);
/// Builds and loads the world of a scene (scene::build_world with `seed`).
std::shared_ptr<const Model> load_scene_model(const scene::SceneDescription& scene, std::uint64_t seed = 1);

/// The shared state of one simulated robot: the world, and the renderer once a camera asks.
class SimSession final : public hal::BackendState {
 public:
  explicit SimSession(SimBackendOptions options);

  RobotWorld& world() { return world_; }
  const RobotWorld& world() const { return world_; }
  const SimBackendOptions& options() const { return options_; }
  const kinematics::ArmModel& arm_model() const { return arm_model_; }
  /// The generated world's ground truth: for the simulation and evaluation code only.
  const scene::World& ground_truth() const { return world_files_; }
  /// The renderer, made on first use (GL context included). @throws RuntimeError.
  Renderer& renderer();
  /// The renderer if a camera has asked for one yet, else nullptr.
  const Renderer* renderer_if_made() const { return renderer_.get(); }
  /// The stereo camera's calibration at `readout`, computed from the model on first use:
  /// exact, as the simulation renders it. The camera device tells the robot this with the
  /// scene's calibration errors (camera_errors.h); the referee's ground truth is this.
  const hal::StereoCalibration& camera_calibration(hal::Readout readout = hal::Readout::decimated);
  /// Teleports the robot, not yet started: the base truly at `base` (x, y, yaw), its odometry
  /// reading `believed_base` from now on, the arm at `arm` and the jaws open `gripper_width`.
  /// Set-up, not control. @throws InputError as RobotWorld::set_start.
  void set_start(const Eigen::Vector3d& base, const Eigen::VectorXd& arm, double gripper_width,
                 const Eigen::Vector3d& believed_base);
  /// The base's odometry model (its errors), which the base device reads through.
  OdometryModel& odometry() { return odometry_; }

 private:
  hal::CameraIntrinsics camera_intrinsics(int camera_id) const;

  SimBackendOptions options_;
  kinematics::ArmModel arm_model_;
  scene::World world_files_;
  RobotWorld world_;
  OdometryModel odometry_;
  std::unique_ptr<Renderer> renderer_;
  std::optional<hal::StereoCalibration> calibration_;       // the decimated read-out's
  std::optional<hal::StereoCalibration> full_calibration_;  // the full read-out's
};

/// The robot's devices over `session`. The session stays alive as long as the Robot.
hal::Robot make_sim_robot(std::shared_ptr<SimSession> session);

/// The simulated world behind `robot`, or nullptr when its backend is not the simulator. For
/// the referee and the simulation's own tools only: tasks never look behind the interfaces.
std::shared_ptr<SimSession> find_session(const hal::Robot& robot);

/// Registers "sim". Its configuration keys: `scene` (a scene file; omitted: the built-in
/// default scene), `seed` (of the scene's books; default 1) and `gl` (osmesa or egl;
/// omitted: LIBRARIAN_GL, else osmesa).
void register_sim_backend(hal::BackendRegistry& registry);

}  // namespace librarian::sim

#pragma once
/// @file
/// The simulated librarian robot in its world: MuJoCo physics plus the robot's own servo
/// loops (arm, base, gripper), as the real drives run them below the driver interface.
///
/// Only the simulation backend and the evaluation code use this class; everything above the
/// hardware interfaces sees the robot through librarian/hal.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "librarian/sim/book_sleep.h"
#include "librarian/sim/model.h"
#include "librarian/sim/people_walker.h"

namespace librarian::sim {

/// Servo tuning. Each loop is a computed-torque PD (torque = M (kp e + kd de) + bias),
/// clipped to the actuator's ctrlrange, so its bandwidth does not depend on the posture.
struct ServoGains {
  double arm_bandwidth = 40.0;      ///< rad/s
  double base_bandwidth = 15.0;     ///< rad/s
  double gripper_bandwidth = 60.0;  ///< rad/s
  /// The arm brakes (holds its position) when no command came for this long, as the PA-10
  /// does after three missed 2 ms cycles.
  double command_timeout = 0.006;  ///< s
};

/// Names of the robot's joints in the MJCF, in interface order.
struct RobotJointNames {
  std::vector<std::string> arm{"S1", "S2", "S3", "E1", "E2", "W1", "W2"};
  std::array<std::string, 3> base{"base_x", "base_y", "base_yaw"};
  std::array<std::string, 2> fingers{"finger_left", "finger_right"};
};

/// Wrist sensor reading straight from MuJoCo's force and torque sensors (site frame).
struct RawWrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
};

class RobotWorld {
 public:
  /// Binds the robot's joints, actuators and sensors in `model`.
  /// @throws InputError when the model lacks one of them.
  explicit RobotWorld(std::shared_ptr<const Model> model, ServoGains gains = {}, RobotJointNames names = {});

  const Model& model() const { return *model_; }
  std::shared_ptr<const Model> shared_model() const { return model_; }
  Data& data() { return data_; }
  const Data& data() const { return data_; }
  double time() const { return data_->time; }
  double timestep() const { return model_->get()->opt.timestep; }

  /// Puts the robot at a pose with zero velocity, servo references included (the scene's
  /// start; not something a controller can do).
  void set_start(const Eigen::Vector3d& base_pose, const Eigen::VectorXd& arm, double gripper_width);

  /// Arm joint velocities (rad/s); the servo integrates them into its position reference.
  void command_arm_velocity(const Eigen::VectorXd& velocity);
  /// Base velocity in the world frame (vx, vy, wz).
  void command_base_velocity(const Eigen::Vector3d& velocity);
  /// Gripper opening target (m), approach speed (m/s) and force limit (N).
  void command_gripper(double width, double speed, double force);

  /// Holds the jaws where they are now.
  void hold_gripper();

  /// Advances physics by whole timesteps until `duration` has elapsed (at least one step).
  /// Poses (bodies, sites, cameras) are brought up to date with the new state.
  void advance(double duration);
  /// Physics steps taken since the world was made (advance() takes whole timesteps).
  long physics_steps() const { return physics_steps_; }

  Eigen::VectorXd arm_position() const;
  Eigen::VectorXd arm_velocity() const;
  Eigen::VectorXd arm_effort() const;
  Eigen::Vector3d base_pose() const;      ///< x, y, yaw
  Eigen::Vector3d base_velocity() const;  ///< world frame
  double gripper_width() const;
  double gripper_speed() const;
  double gripper_force() const;
  RawWrench wrist_wrench() const;

  /// Pose in the world of a site, a body or a camera's optical frame (x right, y down,
  /// z along the view).
  Eigen::Isometry3d site_pose(int site_id) const;
  Eigen::Isometry3d body_pose(int body_id) const;
  Eigen::Isometry3d camera_optical_pose(int camera_id) const;

  /// Largest ctrl magnitude the gripper may use (N), from the model.
  double gripper_force_range() const;
  /// Total count of MuJoCo warnings so far.
  /// Puts the robot where a real one reports it is, kinematically: the base at `base_pose`
  /// (x, y, yaw), the arm's joints at `arm`, the jaws open `gripper_width`, at rest; positions
  /// are recomputed (mj_forward), nothing is simulated and the rest of the world stays as it
  /// is. For the shadow twin. @throws InputError for a wrong number of joints or a value that
  /// is not finite.
  void pose_robot(const Eigen::Vector3d& base_pose, const Eigen::VectorXd& arm, double gripper_width);
  /// The robot's geoms in contact with the world's (penetrating), by name: (robot's, other's).
  /// The floor (a plane) does not count: the base stands on it.
  std::vector<std::pair<std::string, std::string>> robot_contacts() const;

  /// A contact of the robot that began: when, the robot's geom and the other's.
  struct ContactEvent {
    double time = 0.0;
    std::string robot;
    std::string other;
  };
  /// From now on (true), every physics step notes each robot_contacts() pair that was not in
  /// contact the step before; false stops it. For a referee's count of collisions.
  void record_contacts(bool on);
  const std::vector<ContactEvent>& contact_events() const { return contact_events_; }

  /// Called at the end of every advance(), poses up to date: for a recording of the world
  /// (evaluation::FetchFilm). An empty function removes it.
  void set_after_advance(std::function<void()> hook) { after_advance_ = std::move(hook); }

  /// People that walk as the world advances (their mocap bodies must be in the model); none
  /// replaces them. @throws InputError as PeopleWalker.
  void set_people(std::vector<scene::Person> people);
  /// The people walking, or nullptr when there are none.
  const PeopleWalker* people() const { return people_ ? &*people_ : nullptr; }

  int warning_count() const { return data_.warning_count(); }
  /// Free books asleep (see BookSleep): 0 in a scene whose books do not sleep.
  int asleep_books() const { return sleep_.asleep_count(data_.get()); }
  bool is_asleep(int body_id) const { return sleep_.is_asleep(data_.get(), body_id); }

 private:
  struct JointBinding {
    int joint = -1;
    int qpos = 0;
    int dof = 0;
    int actuator = 0;
    double lower = 0.0;
    double upper = 0.0;
    bool limited = false;
  };
  JointBinding bind(const std::string& name) const;
  void apply_servos();
  void integrate_references(double dt);

  std::shared_ptr<const Model> model_;
  Data data_;
  BookSleep sleep_;
  std::optional<PeopleWalker> people_;
  std::function<void()> after_advance_;
  ServoGains gains_;
  std::vector<JointBinding> arm_;
  std::array<JointBinding, 3> base_;
  std::array<JointBinding, 2> fingers_;
  int force_sensor_adr_ = 0;
  int torque_sensor_adr_ = 0;

  // servo references and commands
  Eigen::VectorXd arm_reference_;
  Eigen::VectorXd arm_command_;
  double arm_command_time_ = -1e9;
  Eigen::Vector3d base_reference_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d base_command_ = Eigen::Vector3d::Zero();
  double base_command_time_ = -1e9;
  double finger_reference_ = 0.0;
  double finger_target_ = 0.0;
  double finger_speed_ = 0.05;
  double finger_force_ = 20.0;
  std::vector<mjtNum> scratch_acceleration_;
  std::vector<mjtNum> scratch_torque_;
  long physics_steps_ = 0;
  bool recording_contacts_ = false;
  std::set<std::pair<std::string, std::string>> touching_;  // the robot's contacts at the last step
  std::vector<ContactEvent> contact_events_;
  void note_contacts();
};

}  // namespace librarian::sim

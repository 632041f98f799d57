#include "librarian/sim/sim_backend.h"

#include <cmath>
#include <random>

#include "librarian/common/embedded_resources.h"
#include "librarian/common/error.h"
#include "librarian/common/seed_streams.h"
#include "librarian/common/units.h"
#include "librarian/common/yaml_fields.h"
#include "librarian/hal/command_checks.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian/scene/mjcf_writer.h"
#include "librarian/sim/camera_errors.h"
#include "librarian/sim/wrench_noise.h"

namespace librarian::sim {
namespace {

// how messages name a scene: its file, or its name when it has none
std::string scene_label(const scene::SceneDescription& scene) {
  return scene.source.empty() ? "scene '" + scene.name + "'" : scene.source;
}

class SimArm final : public hal::Arm {
 public:
  explicit SimArm(std::shared_ptr<SimSession> session) : hal::Arm("sim arm"), session_(std::move(session)) {}

  const std::vector<std::string>& joint_names() const override { return session_->arm_model().joint_names(); }
  const Eigen::VectorXd& velocity_limits() const override { return velocity_limits_; }
  const hal::JointState& joint_state() const override { return state_; }

  hal::ReturnStatus set_velocity_command(const Eigen::VectorXd& velocity) override {
    if (!hal::within_velocity_limits(velocity, velocity_limits_)) return hal::ReturnStatus::error;
    command_ = velocity;
    return hal::ReturnStatus::ok;
  }

 protected:
  void on_configure() override {
    const auto& limits = session_->arm_model().limits();
    velocity_limits_.resize(static_cast<Eigen::Index>(limits.size()));
    for (size_t i = 0; i < limits.size(); ++i) velocity_limits_[static_cast<Eigen::Index>(i)] = limits[i].velocity;
    command_ = Eigen::VectorXd::Zero(velocity_limits_.size());
    read_state();
  }
  // start guard: a command left from before activation is never replayed
  void on_activate() override { command_.setZero(); }
  void on_deactivate() override {
    command_.setZero();
    session_->world().command_arm_velocity(command_);
  }
  hal::ReturnStatus on_read(hal::Time, hal::Duration) override {
    read_state();
    return hal::ReturnStatus::ok;
  }
  hal::ReturnStatus on_write(hal::Time, hal::Duration) override {
    session_->world().command_arm_velocity(command_);
    return hal::ReturnStatus::ok;
  }

 private:
  void read_state() {
    const RobotWorld& world = session_->world();
    state_.stamp = hal::Time(world.time());
    state_.position = world.arm_position();
    state_.velocity = world.arm_velocity();
    state_.effort = world.arm_effort();
  }

  std::shared_ptr<SimSession> session_;
  Eigen::VectorXd velocity_limits_;
  Eigen::VectorXd command_;
  hal::JointState state_;
};

class SimBase final : public hal::MobileBase {
 public:
  explicit SimBase(std::shared_ptr<SimSession> session) : hal::MobileBase("sim base"), session_(std::move(session)) {}

  const hal::Odometry& odometry() const override { return odometry_; }
  hal::Twist2d twist_limits() const override { return {0.6, 0.6, 1.0}; }
  hal::ReturnStatus set_twist_command(const hal::Twist2d& twist) override {
    if (!hal::within_twist_limits(twist, twist_limits())) return hal::ReturnStatus::error;
    command_ = twist;
    return hal::ReturnStatus::ok;
  }

 protected:
  void on_configure() override { read_odometry(); }
  void on_activate() override { command_ = {}; }
  void on_deactivate() override {
    command_ = {};
    session_->world().command_base_velocity(Eigen::Vector3d::Zero());
  }
  hal::ReturnStatus on_read(hal::Time, hal::Duration) override {
    read_odometry();
    return hal::ReturnStatus::ok;
  }
  hal::ReturnStatus on_write(hal::Time, hal::Duration) override {
    // the base's own frame to the world's: the casters drive in body axes
    const double yaw = session_->world().base_pose()[2];
    const double c = std::cos(yaw), s = std::sin(yaw);
    session_->world().command_base_velocity(
        {c * command_.vx - s * command_.vy, s * command_.vx + c * command_.vy, command_.wz});
    return hal::ReturnStatus::ok;
  }

 private:
  void read_odometry() {
    const RobotWorld& world = session_->world();
    const Eigen::Vector3d pose = world.base_pose();
    const Eigen::Vector3d velocity = world.base_velocity();
    const double c = std::cos(pose[2]), s = std::sin(pose[2]);
    const Eigen::Vector3d read = session_->odometry().read(pose);
    const Eigen::Vector3d twist = session_->odometry().twist(
        {c * velocity[0] + s * velocity[1], -s * velocity[0] + c * velocity[1], velocity[2]});
    odometry_.stamp = hal::Time(world.time());
    odometry_.pose = {read[0], read[1], read[2]};
    odometry_.twist = {twist[0], twist[1], twist[2]};
  }

  std::shared_ptr<SimSession> session_;
  hal::Twist2d command_;
  hal::Odometry odometry_;
};

class SimGripper final : public hal::Gripper {
 public:
  explicit SimGripper(std::shared_ptr<SimSession> session)
      : hal::Gripper("sim gripper"), session_(std::move(session)) {}

  const hal::GripperState& gripper_state() const override { return state_; }
  hal::GripperLimits limits() const override { return {0.1, 0.1, session_->world().gripper_force_range()}; }
  hal::ReturnStatus set_command(const hal::GripperCommand& command) override {
    if (!hal::within_gripper_limits(command, limits())) return hal::ReturnStatus::error;
    command_ = command;
    has_command_ = true;
    return hal::ReturnStatus::ok;
  }

 protected:
  void on_configure() override { read_state(); }
  // the jaws hold where they are until told otherwise
  void on_activate() override { has_command_ = false; }
  void on_deactivate() override {
    has_command_ = false;
    session_->world().hold_gripper();
  }
  hal::ReturnStatus on_read(hal::Time, hal::Duration) override {
    read_state();
    return hal::ReturnStatus::ok;
  }
  hal::ReturnStatus on_write(hal::Time, hal::Duration) override {
    if (has_command_) session_->world().command_gripper(command_.width, command_.speed, command_.force);
    return hal::ReturnStatus::ok;
  }

 private:
  void read_state() {
    const RobotWorld& world = session_->world();
    state_ = {hal::Time(world.time()), world.gripper_width(), world.gripper_speed(), world.gripper_force()};
  }

  std::shared_ptr<SimSession> session_;
  hal::GripperCommand command_;
  bool has_command_ = false;
  hal::GripperState state_;
};

class SimWristSensor final : public hal::ForceTorqueSensor {
 public:
  explicit SimWristSensor(std::shared_ptr<SimSession> session)
      : hal::ForceTorqueSensor("sim wrist sensor"),
        session_(std::move(session)),
        noise_(session_->options().scene.sensor, stream_seed(session_->options().seed, streams::kWristSensor)) {}

  const hal::Wrench& wrench() const override { return wrench_; }
  Eigen::Vector2d range() const override { return {noise_.settings().force_range, noise_.settings().torque_range}; }

 protected:
  hal::ReturnStatus on_read(hal::Time, hal::Duration) override {
    const double time = session_->world().time();
    const RawWrench reading = noise_.apply(session_->world().wrist_wrench(), time);
    wrench_ = {hal::Time(time), reading.force, reading.torque};
    return hal::ReturnStatus::ok;
  }
  hal::ReturnStatus on_write(hal::Time, hal::Duration) override { return hal::ReturnStatus::ok; }

 private:
  std::shared_ptr<SimSession> session_;  // before noise_, which is built from it
  WrenchNoise noise_;
  hal::Wrench wrench_;
};

class SimStereoCamera final : public hal::StereoCamera {
 public:
  explicit SimStereoCamera(std::shared_ptr<SimSession> session)
      : hal::StereoCamera("sim stereo camera"),
        session_(std::move(session)),
        image_errors_(session_->options().scene.camera.errors,
                      stream_seed(session_->options().seed, streams::kCameraImages)) {}

  using hal::StereoCamera::calibration;
  const hal::StereoCalibration& calibration(hal::Readout readout) const override {
    return readout == hal::Readout::full ? full_calibration_ : calibration_;
  }
  hal::ReturnStatus set_readout(hal::Readout readout) override {
    if (state() == hal::LifecycleState::unconfigured) return hal::ReturnStatus::error;
    readout_ = readout;
    return hal::ReturnStatus::ok;
  }
  hal::Readout readout() const override { return readout_; }
  hal::ReturnStatus grab() override {
    if (state() != hal::LifecycleState::active) return hal::ReturnStatus::error;
    try {
      Renderer& renderer = session_->renderer();
      const int scale = readout_ == hal::Readout::full ? session_->options().scene.camera.full_readout_factor : 1;
      left_ = renderer.render(session_->world().data(), left_id_, scale);
      right_ = renderer.render(session_->world().data(), right_id_, scale);
      image_errors_.apply(left_, scale);
      image_errors_.apply(right_, scale);
    } catch (const std::exception&) {
      return hal::ReturnStatus::error;
    }
    stamp_ = hal::Time(session_->world().time());
    return hal::ReturnStatus::ok;
  }
  hal::ReturnStatus retrieve(hal::CameraSide side, cv::Mat& image) const override {
    return hal::copy_latched(left_, right_, side, image);
  }
  hal::Time grab_stamp() const override { return stamp_; }

 protected:
  void on_configure() override {
    const Model& model = session_->world().model();
    left_id_ = model.id(mjOBJ_CAMERA, "camera_left");
    right_id_ = model.id(mjOBJ_CAMERA, "camera_right");
    // what the robot is told: the true camera with its calibration's errors
    const scene::CameraSettings& camera = session_->options().scene.camera;
    calibration_ = calibration_with_errors(session_->camera_calibration(hal::Readout::decimated), camera.errors,
                                           stream_seed(session_->options().seed, streams::kCameraCalibration));
    full_calibration_ = hal::finer_calibration(calibration_, camera.full_readout_factor);
    readout_ = hal::Readout::decimated;
    // a still that cannot render is a setup error, not a failed grab in the cycle
    const mjModel* m = model.get();
    if (m->vis.global.offwidth < full_calibration_.left.width ||
        m->vis.global.offheight < full_calibration_.left.height) {
      throw hal::SetupError("sim stereo camera: the model's off-screen buffer is " +
                            std::to_string(m->vis.global.offwidth) + "x" + std::to_string(m->vis.global.offheight) +
                            ", smaller than the full read-out's " + std::to_string(full_calibration_.left.width) + "x" +
                            std::to_string(full_calibration_.left.height) + " (<visual><global offwidth offheight>)");
    }
    session_->renderer();  // start GL now: a missing backend is a setup error, not a cycle error
  }
  hal::ReturnStatus on_read(hal::Time, hal::Duration) override { return hal::ReturnStatus::ok; }
  hal::ReturnStatus on_write(hal::Time, hal::Duration) override { return hal::ReturnStatus::ok; }

 private:
  std::shared_ptr<SimSession> session_;  // before image_errors_, which is built from it
  ImageErrors image_errors_;
  int left_id_ = -1;
  int right_id_ = -1;
  hal::StereoCalibration calibration_;       // the decimated read-out's
  hal::StereoCalibration full_calibration_;  // the full read-out's
  hal::Readout readout_ = hal::Readout::decimated;
  cv::Mat left_;
  cv::Mat right_;
  hal::Time stamp_{0.0};
};

// the base's laser: 271 rays over 270 degrees, 1 degree apart, at 10 Hz, cast on the world's
// geoms (as MuJoCo's rangefinders are) from 0.2 m above the floor, the base's own body
// excluded; 1 cm of range noise, an 8 m range
class SimLaserScanner final : public hal::LaserScanner {
 public:
  explicit SimLaserScanner(std::shared_ptr<SimSession> session)
      : hal::LaserScanner("sim laser"),
        session_(std::move(session)),
        random_(stream_seed(session_->options().seed, streams::kLaser)) {}

  // a scan is cast when it is taken, once per period: an episode that never takes one (a grasp
  // before a shelf) pays nothing for the rays
  bool take_scan(hal::LaserScan& scan) override {
    if (now_.count() + 1e-9 < next_scan_) return false;
    next_scan_ = now_.count() + kPeriod;
    cast(now_);
    scan = std::move(scan_);
    return true;
  }
  hal::Pose2d mount() const override { return {0.25, 0.0, 0.0}; }

 protected:
  void on_configure() override {
    base_body_ = mj_name2id(session_->world().model().get(), mjOBJ_BODY, "base");
    if (base_body_ < 0) throw hal::SetupError("sim laser: the robot model has no body 'base'");
  }
  hal::ReturnStatus on_read(hal::Time now, hal::Duration) override {
    now_ = now;
    return hal::ReturnStatus::ok;
  }
  hal::ReturnStatus on_write(hal::Time, hal::Duration) override { return hal::ReturnStatus::ok; }

 private:
  void cast(hal::Time now) {
    const RobotWorld& world = session_->world();
    const Eigen::Vector3d base = world.base_pose();
    const double c = std::cos(base[2]), s = std::sin(base[2]);
    const hal::Pose2d m = mount();
    const mjtNum origin[3] = {base[0] + c * m.x - s * m.y, base[1] + s * m.x + c * m.y, 0.2};
    scan_ = {};
    scan_.stamp = now;
    scan_.angle_min = -0.75 * M_PI;
    scan_.angle_increment = M_PI / 180.0;
    scan_.range_max = 8.0;
    std::normal_distribution<double> noise(0.0, 0.01);
    // every geom group but the labels' (1): a label is a fifth of a millimetre proud of its spine
    const mjtByte groups[mjNGROUP] = {1, 0, 1, 1, 1, 1};
    for (int i = 0; i <= 270; ++i) {
      const double bearing = base[2] + m.yaw + scan_.bearing(static_cast<std::size_t>(i));
      const mjtNum direction[3] = {std::cos(bearing), std::sin(bearing), 0.0};
      int geom = -1;
      const mjtNum range =
          mj_ray(world.model().get(), world.data().get(), origin, direction, groups, 1, base_body_, &geom);
      scan_.ranges.push_back(range >= 0.0 && range < scan_.range_max ? range + noise(random_) : scan_.range_max);
    }
  }

  static constexpr double kPeriod = 0.1;  // s, 10 Hz
  std::shared_ptr<SimSession> session_;
  std::mt19937_64 random_;
  int base_body_ = -1;
  hal::Time now_{0.0};
  double next_scan_ = 0.0;
  hal::LaserScan scan_;
};

class SimClock final : public hal::Clock {
 public:
  explicit SimClock(std::shared_ptr<SimSession> session) : session_(std::move(session)) {}
  hal::Time now() const override { return hal::Time(session_->world().time()); }
  hal::ReturnStatus wait_until(hal::Time time) override {
    const double remaining = time.count() - session_->world().time();
    // physics advances in whole steps; half a step early counts as arrived
    if (remaining > 0.5 * session_->world().timestep()) session_->world().advance(remaining);
    return hal::ReturnStatus::ok;
  }

 private:
  std::shared_ptr<SimSession> session_;
};

}  // namespace

std::shared_ptr<const Model> load_world_model(const scene::World& world, const std::string& source) {
  std::map<std::string, std::string> files(world.files.begin(), world.files.end());
  files.emplace(scene::kRobotModelFile, std::string(resources::robot_mjcf()));
  return Model::from_xml("world.xml", world.mjcf, files, source);
}

std::shared_ptr<const Model> load_scene_model(const scene::SceneDescription& scene, std::uint64_t seed) {
  return load_world_model(scene::build_world(scene, seed), scene_label(scene));
}

SimSession::SimSession(SimBackendOptions options)
    : options_(std::move(options)),
      arm_model_(kinematics::librarian_arm_model()),
      world_files_(scene::build_world(options_.scene, options_.seed)),
      world_(load_world_model(world_files_, scene_label(options_.scene)), options_.gains),
      odometry_(options_.scene.robot.odometry, stream_seed(options_.seed, streams::kOdometry)) {
  const scene::RobotStart& start = options_.scene.robot;
  const Eigen::Vector3d base(start.base[0], start.base[1], start.base[2]);
  world_.set_people(options_.scene.people);
  try {
    set_start(base, Eigen::Map<const Eigen::VectorXd>(start.arm.data(), static_cast<Eigen::Index>(start.arm.size())),
              start.gripper_width, base);
  } catch (const InputError& e) {
    throw InputError(scene_label(options_.scene) + ": robot.arm: " + e.what());
  }
}

void SimSession::set_start(const Eigen::Vector3d& base, const Eigen::VectorXd& arm, double gripper_width,
                           const Eigen::Vector3d& believed_base) {
  world_.set_start(base, arm, gripper_width);
  odometry_.reset(base, believed_base);
}

hal::CameraIntrinsics SimSession::camera_intrinsics(int camera_id) const {
  const mjModel* m = world_.model().get();
  const scene::CameraSettings& settings = options_.scene.camera;
  // MuJoCo's fovy is vertical and its pixels are square
  const double fovy = units::radians(m->cam_fovy[camera_id]);
  const double f = 0.5 * settings.height / std::tan(0.5 * fovy);
  hal::CameraIntrinsics k;
  k.width = settings.width;
  k.height = settings.height;
  k.K << f, 0.0, 0.5 * (settings.width - 1), 0.0, f, 0.5 * (settings.height - 1), 0.0, 0.0, 1.0;
  return k;
}

const hal::StereoCalibration& SimSession::camera_calibration(hal::Readout readout) {
  if (!calibration_) {
    const Model& model = world_.model();
    const int left = model.id(mjOBJ_CAMERA, "camera_left");
    const int right = model.id(mjOBJ_CAMERA, "camera_right");
    hal::StereoCalibration c;
    c.left = camera_intrinsics(left);
    c.right = camera_intrinsics(right);
    // extrinsics relative to the tcp: a rigid pair, so any posture gives the same answer
    const Eigen::Isometry3d tcp = world_.site_pose(model.id(mjOBJ_SITE, "tcp"));
    c.end_effector_frame = kinematics::frames::kTcp;
    c.ee_T_left = tcp.inverse() * world_.camera_optical_pose(left);
    c.ee_T_right = tcp.inverse() * world_.camera_optical_pose(right);
    full_calibration_ = hal::finer_calibration(c, options_.scene.camera.full_readout_factor);
    calibration_ = std::move(c);
  }
  return readout == hal::Readout::full ? *full_calibration_ : *calibration_;
}

Renderer& SimSession::renderer() {
  if (!renderer_) {
    renderer_ = std::make_unique<Renderer>(world_.shared_model(), options_.gl, options_.scene.camera.width,
                                           options_.scene.camera.height);
  }
  return *renderer_;
}

hal::Robot make_sim_robot(std::shared_ptr<SimSession> session) {
  hal::Robot robot;
  robot.arm = std::make_unique<SimArm>(session);
  robot.base = std::make_unique<SimBase>(session);
  robot.gripper = std::make_unique<SimGripper>(session);
  robot.wrist_sensor = std::make_unique<SimWristSensor>(session);
  robot.camera = std::make_unique<SimStereoCamera>(session);
  robot.laser = std::make_unique<SimLaserScanner>(session);
  robot.clock = std::make_unique<SimClock>(session);
  robot.backend_state = session;
  return robot;
}

std::shared_ptr<SimSession> find_session(const hal::Robot& robot) {
  return std::dynamic_pointer_cast<SimSession>(robot.backend_state);
}

void register_sim_backend(hal::BackendRegistry& registry) {
  registry.add("sim", [](const YAML::Node& config, const std::string& source) {
    const YamlFields fields(config.IsDefined() && !config.IsNull() ? config : YAML::Node(YAML::NodeType::Map),
                            source.empty() ? "sim backend configuration" : source, "");
    fields.allow_only({"scene", "gl", "seed", "physics_centre"});
    SimBackendOptions options;
    const std::string scene_file = fields.text("scene", "");
    options.scene = scene::load_scene_or_default(scene_file.empty() ? std::nullopt
                                                                    : std::optional<std::filesystem::path>(scene_file));
    const int seed = fields.integer("seed", 1);
    fields.check_range("seed", seed, 0, 2147483647);
    options.seed = static_cast<std::uint64_t>(seed);
    const std::string gl = fields.text("gl", "");
    options.gl = gl.empty() ? default_gl_backend() : parse_gl_backend(gl);
    if (fields.has("physics_centre"))
      options.scene.physics.centre = fields.numbers<3>("physics_centre", std::array<double, 3>{});
    return make_sim_robot(std::make_shared<SimSession>(std::move(options)));
  });
}

}  // namespace librarian::sim

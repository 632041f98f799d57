#include "librarian/sim/robot_world.h"

#include <algorithm>
#include <cmath>

#include "librarian/common/error.h"

namespace librarian::sim {
namespace {

Eigen::Isometry3d pose_from(const mjtNum* position, const mjtNum* rotation_row_major) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(position[0], position[1], position[2]);
  pose.linear() = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(rotation_row_major);
  return pose;
}

}  // namespace

RobotWorld::JointBinding RobotWorld::bind(const std::string& name) const {
  const mjModel* m = model_->get();
  const int joint = model_->id(mjOBJ_JOINT, name);
  int actuator = -1;
  for (int i = 0; i < m->nu; ++i) {
    if (m->actuator_trntype[i] == mjTRN_JOINT && m->actuator_trnid[2 * i] == joint) actuator = i;
  }
  if (actuator < 0) throw InputError("MuJoCo model: joint '" + name + "' has no actuator");
  JointBinding binding;
  binding.joint = joint;
  binding.qpos = m->jnt_qposadr[joint];
  binding.dof = m->jnt_dofadr[joint];
  binding.actuator = actuator;
  binding.limited = m->jnt_limited[joint] != 0;
  binding.lower = m->jnt_range[2 * joint];
  binding.upper = m->jnt_range[2 * joint + 1];
  return binding;
}

RobotWorld::RobotWorld(std::shared_ptr<const Model> model, ServoGains gains, RobotJointNames names)
    : model_(std::move(model)), data_(model_), sleep_(model_->get()), gains_(gains) {
  for (const std::string& name : names.arm) arm_.push_back(bind(name));
  for (size_t i = 0; i < 3; ++i) base_[i] = bind(names.base[i]);
  for (size_t i = 0; i < 2; ++i) fingers_[i] = bind(names.fingers[i]);
  const mjModel* m = model_->get();
  force_sensor_adr_ = m->sensor_adr[model_->id(mjOBJ_SENSOR, "ft_force")];
  torque_sensor_adr_ = m->sensor_adr[model_->id(mjOBJ_SENSOR, "ft_torque")];
  arm_reference_ = arm_position();
  arm_command_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(arm_.size()));
  scratch_acceleration_.assign(static_cast<size_t>(m->nv), 0.0);
  scratch_torque_.assign(static_cast<size_t>(m->nv), 0.0);
  sleep_.reset(data_.get());
  mj_forward(m, data_.get());
}

void RobotWorld::pose_robot(const Eigen::Vector3d& base_pose, const Eigen::VectorXd& arm, double gripper_width) {
  if (arm.size() != static_cast<Eigen::Index>(arm_.size()) || !arm.allFinite() || !base_pose.allFinite() ||
      !std::isfinite(gripper_width)) {
    throw InputError("robot pose: " + std::to_string(arm_.size()) +
                     " finite joint positions, a finite base pose and "
                     "opening are needed");
  }
  mjData* d = data_.get();
  const auto set = [&](const JointBinding& j, double q) {
    d->qpos[j.qpos] = q;
    d->qvel[j.dof] = 0.0;
  };
  for (size_t i = 0; i < 3; ++i) set(base_[i], base_pose[static_cast<Eigen::Index>(i)]);
  for (size_t i = 0; i < arm_.size(); ++i) set(arm_[i], arm[static_cast<Eigen::Index>(i)]);
  const double finger = std::clamp(gripper_width / 2.0, fingers_[0].lower, fingers_[0].upper);
  for (const JointBinding& f : fingers_) set(f, finger);
  mj_forward(model_->get(), d);
}

std::vector<std::pair<std::string, std::string>> RobotWorld::robot_contacts() const {
  const mjModel* m = model_->get();
  const mjData* d = data_.get();
  const int robot_root = m->body_rootid[m->jnt_bodyid[base_[0].joint]];
  const auto name = [&](int geom) {
    const char* n = mj_id2name(m, mjOBJ_GEOM, geom);
    return n ? std::string(n) : "geom " + std::to_string(geom);
  };
  std::vector<std::pair<std::string, std::string>> contacts;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (c.dist >= 0.0) continue;
    const bool first = m->body_rootid[m->geom_bodyid[c.geom1]] == robot_root;
    const bool second = m->body_rootid[m->geom_bodyid[c.geom2]] == robot_root;
    if (first == second || m->geom_type[c.geom1] == mjGEOM_PLANE || m->geom_type[c.geom2] == mjGEOM_PLANE) continue;
    contacts.emplace_back(first ? name(c.geom1) : name(c.geom2), first ? name(c.geom2) : name(c.geom1));
  }
  return contacts;
}

void RobotWorld::record_contacts(bool on) {
  recording_contacts_ = on;
  touching_.clear();
}

void RobotWorld::note_contacts() {
  std::set<std::pair<std::string, std::string>> now;
  for (auto& pair : robot_contacts()) {
    if (!touching_.count(pair)) contact_events_.push_back({data_->time, pair.first, pair.second});
    now.insert(std::move(pair));
  }
  touching_ = std::move(now);
}

void RobotWorld::set_start(const Eigen::Vector3d& base_pose, const Eigen::VectorXd& arm, double gripper_width) {
  if (arm.size() != static_cast<Eigen::Index>(arm_.size())) {
    throw InputError("robot start: the arm has " + std::to_string(arm_.size()) + " joints, got " +
                     std::to_string(arm.size()));
  }
  mjData* d = data_.get();
  mj_resetData(model_->get(), d);
  sleep_.reset(d);
  if (people_) people_->place(d);
  for (size_t i = 0; i < 3; ++i) d->qpos[base_[i].qpos] = base_pose[static_cast<Eigen::Index>(i)];
  for (size_t i = 0; i < arm_.size(); ++i) {
    const JointBinding& j = arm_[i];
    const double q = arm[static_cast<Eigen::Index>(i)];
    if (j.limited && (q < j.lower || q > j.upper)) {
      throw InputError("robot start: arm joint " + std::to_string(i + 1) + " at " + std::to_string(q) +
                       " rad is outside its limits");
    }
    d->qpos[j.qpos] = q;
  }
  finger_reference_ = finger_target_ = std::clamp(gripper_width / 2.0, fingers_[0].lower, fingers_[0].upper);
  for (const JointBinding& f : fingers_) d->qpos[f.qpos] = finger_reference_;
  arm_reference_ = arm;
  arm_command_.setZero();
  base_reference_ = base_pose;
  base_command_.setZero();
  mj_forward(model_->get(), d);
}

void RobotWorld::command_arm_velocity(const Eigen::VectorXd& velocity) {
  arm_command_ = velocity;
  arm_command_time_ = time();
}

void RobotWorld::command_base_velocity(const Eigen::Vector3d& velocity) {
  base_command_ = velocity;
  base_command_time_ = time();
}

void RobotWorld::command_gripper(double width, double speed, double force) {
  finger_target_ = std::clamp(width / 2.0, fingers_[0].lower, fingers_[0].upper);
  finger_speed_ = std::max(speed, 0.0) / 2.0;
  finger_force_ = std::max(force, 0.0);
}

void RobotWorld::hold_gripper() { finger_target_ = finger_reference_; }

void RobotWorld::integrate_references(double dt) {
  const mjData* d = data_.get();
  // stop when commands stop coming, as the real drives do
  const bool arm_live = time() - arm_command_time_ <= gains_.command_timeout;
  const bool base_live = time() - base_command_time_ <= gains_.command_timeout;
  // the reference may lead the measured position by this much at most, so a blocked joint
  // does not wind up and jump when it comes free
  constexpr double kMaxLead = 0.05;
  for (size_t i = 0; i < arm_.size(); ++i) {
    const JointBinding& j = arm_[i];
    const auto k = static_cast<Eigen::Index>(i);
    double reference = arm_reference_[k] + (arm_live ? arm_command_[k] : 0.0) * dt;
    reference = std::clamp(reference, d->qpos[j.qpos] - kMaxLead, d->qpos[j.qpos] + kMaxLead);
    if (j.limited) reference = std::clamp(reference, j.lower, j.upper);
    arm_reference_[k] = reference;
  }
  for (size_t i = 0; i < 3; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    base_reference_[k] += (base_live ? base_command_[k] : 0.0) * dt;
    base_reference_[k] =
        std::clamp(base_reference_[k], d->qpos[base_[i].qpos] - kMaxLead, d->qpos[base_[i].qpos] + kMaxLead);
  }
  const double step = finger_speed_ * dt;
  finger_reference_ += std::clamp(finger_target_ - finger_reference_, -step, step);
  // no wind-up: blocked jaws keep their reference a little ahead of them, so a new command
  // (open after squeezing) takes effect at once, as on a real gripper
  const double finger = 0.5 * (d->qpos[fingers_[0].qpos] + d->qpos[fingers_[1].qpos]);
  constexpr double kFingerLead = 0.003;
  finger_reference_ = std::clamp(finger_reference_, finger - kFingerLead, finger + kFingerLead);
}

void RobotWorld::apply_servos() {
  const mjModel* m = model_->get();
  mjData* d = data_.get();
  std::fill(scratch_acceleration_.begin(), scratch_acceleration_.end(), 0.0);
  const auto pd = [&](const JointBinding& j, double reference, double reference_velocity, double bandwidth) {
    const double kp = bandwidth * bandwidth;
    const double kd = 2.0 * bandwidth;
    scratch_acceleration_[static_cast<size_t>(j.dof)] =
        kp * (reference - d->qpos[j.qpos]) + kd * (reference_velocity - d->qvel[j.dof]);
  };
  const bool arm_live = time() - arm_command_time_ <= gains_.command_timeout;
  for (size_t i = 0; i < arm_.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    pd(arm_[i], arm_reference_[k], arm_live ? arm_command_[k] : 0.0, gains_.arm_bandwidth);
  }
  const bool base_live = time() - base_command_time_ <= gains_.command_timeout;
  for (size_t i = 0; i < 3; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    pd(base_[i], base_reference_[k], base_live ? base_command_[k] : 0.0, gains_.base_bandwidth);
  }
  for (const JointBinding& f : fingers_) pd(f, finger_reference_, 0.0, gains_.gripper_bandwidth);

  // computed torque: M a + bias, so the loop bandwidth is the same in every posture
  mj_mulM(m, d, scratch_torque_.data(), scratch_acceleration_.data());
  const auto drive = [&](const JointBinding& j, double limit) {
    const int a = j.actuator;
    double torque = scratch_torque_[static_cast<size_t>(j.dof)] + d->qfrc_bias[j.dof];
    if (m->actuator_ctrllimited[a]) {
      torque = std::clamp(torque, m->actuator_ctrlrange[2 * a], m->actuator_ctrlrange[2 * a + 1]);
    }
    d->ctrl[a] = std::clamp(torque, -limit, limit);
  };
  constexpr double kUnlimited = 1e12;
  for (const JointBinding& j : arm_) drive(j, kUnlimited);
  for (const JointBinding& j : base_) drive(j, kUnlimited);
  // the jaws' drive, as a gripper's firmware runs it: position-controlled in free motion,
  // and once blocked (the reference more than a millimetre ahead) pressing with the
  // commanded force, which a stiff position loop of this small mass could not give
  for (const JointBinding& f : fingers_) {
    const double error = finger_reference_ - d->qpos[f.qpos];
    const double blocked = std::clamp((std::abs(error) - 0.0005) / 0.001, 0.0, 1.0);
    drive(f, finger_force_);
    d->ctrl[f.actuator] =
        std::clamp(d->ctrl[f.actuator] + std::copysign(blocked * finger_force_, error), -finger_force_, finger_force_);
  }
}

void RobotWorld::set_people(std::vector<scene::Person> people) {
  people_.reset();
  if (people.empty()) return;
  people_.emplace(model_->get(), std::move(people));
  people_->place(data_.get());
  mj_kinematics(model_->get(), data_.get());
}

void RobotWorld::advance(double duration) {
  const mjModel* m = model_->get();
  const double dt = timestep();
  const int steps = std::max(1, static_cast<int>(std::lround(duration / dt)));
  for (int i = 0; i < steps; ++i) {
    integrate_references(dt);
    if (people_) people_->step(data_.get(), dt, base_pose().head<2>());
    sleep_.step1(data_.get());
    apply_servos();
    sleep_.step2(data_.get());
    if (recording_contacts_) note_contacts();
  }
  physics_steps_ += steps;
  // mj_step2 integrates after computing poses: refresh them so images and sites match the
  // state the devices report
  mj_kinematics(m, data_.get());
  mj_comPos(m, data_.get());
  mj_camlight(m, data_.get());
  if (after_advance_) after_advance_();
}

Eigen::VectorXd RobotWorld::arm_position() const {
  Eigen::VectorXd q(static_cast<Eigen::Index>(arm_.size()));
  for (size_t i = 0; i < arm_.size(); ++i) q[static_cast<Eigen::Index>(i)] = data_->qpos[arm_[i].qpos];
  return q;
}

Eigen::VectorXd RobotWorld::arm_velocity() const {
  Eigen::VectorXd v(static_cast<Eigen::Index>(arm_.size()));
  for (size_t i = 0; i < arm_.size(); ++i) v[static_cast<Eigen::Index>(i)] = data_->qvel[arm_[i].dof];
  return v;
}

Eigen::VectorXd RobotWorld::arm_effort() const {
  Eigen::VectorXd e(static_cast<Eigen::Index>(arm_.size()));
  for (size_t i = 0; i < arm_.size(); ++i) {
    e[static_cast<Eigen::Index>(i)] = data_->actuator_force[arm_[i].actuator];
  }
  return e;
}

Eigen::Vector3d RobotWorld::base_pose() const {
  return {data_->qpos[base_[0].qpos], data_->qpos[base_[1].qpos], data_->qpos[base_[2].qpos]};
}

Eigen::Vector3d RobotWorld::base_velocity() const {
  return {data_->qvel[base_[0].dof], data_->qvel[base_[1].dof], data_->qvel[base_[2].dof]};
}

double RobotWorld::gripper_width() const { return data_->qpos[fingers_[0].qpos] + data_->qpos[fingers_[1].qpos]; }

double RobotWorld::gripper_speed() const { return data_->qvel[fingers_[0].dof] + data_->qvel[fingers_[1].dof]; }

double RobotWorld::gripper_force() const {
  // closing pushes the fingers inward: a negative drive force is grip force
  const double left = -data_->actuator_force[fingers_[0].actuator];
  const double right = -data_->actuator_force[fingers_[1].actuator];
  return std::max(0.0, 0.5 * (left + right));
}

RawWrench RobotWorld::wrist_wrench() const {
  RawWrench wrench;
  const mjtNum* s = data_->sensordata;
  wrench.force = Eigen::Vector3d(s[force_sensor_adr_], s[force_sensor_adr_ + 1], s[force_sensor_adr_ + 2]);
  wrench.torque = Eigen::Vector3d(s[torque_sensor_adr_], s[torque_sensor_adr_ + 1], s[torque_sensor_adr_ + 2]);
  return wrench;
}

double RobotWorld::gripper_force_range() const {
  const mjModel* m = model_->get();
  const int a = fingers_[0].actuator;
  return m->actuator_ctrllimited[a] ? m->actuator_ctrlrange[2 * a + 1] : 100.0;
}

Eigen::Isometry3d RobotWorld::site_pose(int site_id) const {
  return pose_from(data_->site_xpos + 3 * site_id, data_->site_xmat + 9 * site_id);
}

Eigen::Isometry3d RobotWorld::body_pose(int body_id) const {
  return pose_from(data_->xpos + 3 * body_id, data_->xmat + 9 * body_id);
}

Eigen::Isometry3d RobotWorld::camera_optical_pose(int camera_id) const {
  Eigen::Isometry3d pose = pose_from(data_->cam_xpos + 3 * camera_id, data_->cam_xmat + 9 * camera_id);
  // MuJoCo's camera looks along -z with y up; the optical frame looks along +z with y down
  pose.linear() = pose.linear() * Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  return pose;
}

}  // namespace librarian::sim

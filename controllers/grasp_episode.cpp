#include "librarian/controllers/grasp_episode.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "librarian/common/error.h"
#include "librarian/common/units.h"
#include "librarian/kinematics/librarian_arm.h"

namespace librarian::controllers {
namespace {

Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

// the feature's depth: the ray through the normalised point (x, y) meets the books' plane,
// carried from the first frame to this one by the arm's own motion
std::optional<double> depth_on_plane(const vision::PlaneEstimate& plane, const Eigen::Isometry3d& now_T_start, double x,
                                     double y) {
  const Eigen::Vector3d normal = now_T_start.linear() * plane.normal;
  const Eigen::Vector3d point = now_T_start * (-plane.distance * plane.normal);
  const Eigen::Vector3d ray(x, y, 1.0);
  const double along = normal.dot(ray);
  if (std::abs(along) < 1e-9) return std::nullopt;
  const double z = normal.dot(point) / along;
  if (!(z > 0.0)) return std::nullopt;
  return z;
}

}  // namespace

Eigen::Isometry3d books_task_frame(const vision::PlaneEstimate& plane, const Eigen::Isometry3d& base_T_left,
                                   const Eigen::Vector3d& origin) {
  Eigen::Vector3d z = -(base_T_left.linear() * plane.normal);
  z.z() = 0.0;  // the books stand on a level shelf; a tilted book's lean is its own
  if (z.norm() < 1e-6) throw InputError("grasp setup: the books' plane is horizontal");
  z.normalize();
  Eigen::Isometry3d task = Eigen::Isometry3d::Identity();
  task.linear().col(2) = z;
  task.linear().col(0) = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  task.linear().col(1) = z.cross(task.linear().col(0));
  task.translation() = origin;
  return task;
}

std::optional<Eigen::Vector3d> point_on_plane(const vision::PlaneEstimate& plane, const Eigen::Matrix3d& k,
                                              const cv::Point2d& pixel) {
  const Eigen::Vector3d ray((pixel.x - k(0, 2)) / k(0, 0), (pixel.y - k(1, 2)) / k(1, 1), 1.0);
  const double along = plane.normal.dot(ray);
  if (std::abs(along) < 1e-9) return std::nullopt;
  const double t = -plane.distance / along;
  if (!(t > 0.0)) return std::nullopt;
  return t * ray;
}

vision::PlaneEstimate move_plane(const vision::PlaneEstimate& plane, const Eigen::Isometry3d& now_T_then) {
  vision::PlaneEstimate moved = plane;
  moved.normal = now_T_then.linear() * plane.normal;
  const Eigen::Vector3d point = now_T_then * (-plane.distance * plane.normal);
  moved.distance = -moved.normal.dot(point);
  return moved;
}

Eigen::Isometry3d approach_pose(const Eigen::Matrix3d& frame_axes, const Eigen::Vector3d& edge, double width,
                                const ApproachGeometry& geometry) {
  const Eigen::Vector3d x = frame_axes.col(0), y = frame_axes.col(1), z = frame_axes.col(2);
  const Eigen::Vector3d z_tool = std::cos(geometry.pitch) * z + std::sin(geometry.pitch) * y;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(2) = z_tool;
  pose.linear().col(1) = z_tool.cross(x);
  // the left nail's tip: its left face on the spine, the centre half an opening to its right
  const Eigen::Vector3d tip = edge + (geometry.nail_inside_label + geometry.gripper.nail_thickness + 0.5 * width) * x -
                              geometry.tip_above_label * y - geometry.start_gap * z;
  pose.translation() = tip - geometry.gripper.left_nail_lead * z_tool;
  return pose;
}

std::optional<double> label_lean(const vision::LabelQuad& label, const vision::PlaneEstimate& plane,
                                 const Eigen::Matrix3d& k, const Eigen::Matrix3d& task_R_camera) {
  const std::optional<Eigen::Vector3d> top = point_on_plane(plane, k, label.corners[0]);
  const std::optional<Eigen::Vector3d> bottom = point_on_plane(plane, k, label.corners[3]);
  if (!top || !bottom) return std::nullopt;
  const Eigen::Vector3d down = task_R_camera * (*bottom - *top);
  if (!(down.head<2>().norm() > 0.0)) return std::nullopt;
  // upright, the edge runs down the task's y; leaning right, its top is further along x
  return std::atan2(-down.x(), down.y());
}

double tool_roll(const Eigen::Matrix3d& task_R_tcp) { return std::atan2(task_R_tcp(1, 0), task_R_tcp(0, 0)); }

double tool_pitch(const Eigen::Matrix3d& task_R_tcp) {
  const double roll = tool_roll(task_R_tcp);
  const Eigen::Vector3d down(-std::sin(roll), std::cos(roll), 0.0);
  const Eigen::Vector3d axis = task_R_tcp.col(2);
  return std::atan2(down.dot(axis), axis.z());
}

double image_roll(const Eigen::Matrix3d& task_R_camera) {
  const Eigen::Vector3d along = task_R_camera.transpose() * Eigen::Vector3d::UnitX();
  return std::atan2(along.y(), along.x());
}

std::vector<vision::LabelQuad> segment_level_labels(const cv::Mat& frame, double roll, const Eigen::Matrix3d& k) {
  constexpr double kLevel = 0.005;
  if (std::abs(roll) < kLevel) return vision::segment_labels(frame);
  // turned by +roll (counter-clockwise on the screen, y down), the books' horizontal, which
  // runs down to the right at roll, comes level
  const cv::Point2f centre(static_cast<float>(k(0, 2)), static_cast<float>(k(1, 2)));
  const cv::Mat level_from_frame = cv::getRotationMatrix2D(centre, units::degrees(roll), 1.0);
  cv::Mat level;
  cv::warpAffine(frame, level, level_from_frame, frame.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::Mat frame_from_level;
  cv::invertAffineTransform(level_from_frame, frame_from_level);
  std::vector<vision::LabelQuad> labels = vision::segment_labels(level);
  for (vision::LabelQuad& label : labels) {
    std::vector<cv::Point2f> corners(label.corners.begin(), label.corners.end());
    cv::transform(corners, corners, frame_from_level);
    std::copy(corners.begin(), corners.end(), label.corners.begin());
  }
  return labels;
}

cv::Point2d edge_centre(const vision::LabelQuad& label) {
  return {0.5 * (label.corners[0].x + label.corners[3].x), 0.5 * (label.corners[0].y + label.corners[3].y)};
}

double start_match_bound(const vision::LabelQuad& predicted) {
  return std::max(4.0, 0.1 * vision::label_height(predicted));
}

vision::LabelQuad predict_label(const vision::LabelQuad& seen, const cv::Point2d& edge_now, double scale) {
  if (!(scale > 0.0) || !std::isfinite(scale)) throw InputError("predict_label: the scale must be positive");
  const cv::Point2d edge_then = edge_centre(seen);
  vision::LabelQuad predicted = seen;
  for (cv::Point2f& corner : predicted.corners) {
    corner = cv::Point2f(edge_now + scale * (cv::Point2d(corner) - edge_then));
  }
  predicted.area = seen.area * scale * scale;
  return predicted;
}

StartTarget find_label_at_start(const std::vector<vision::LabelQuad>& labels, const vision::LabelQuad& seen,
                                const cv::Point2d& edge_now, double depth_then, double depth_now) {
  if (!(depth_then > 0.0) || !(depth_now > 0.0) || !std::isfinite(depth_then) || !std::isfinite(depth_now)) {
    throw InputError("find_label_at_start: the label's depths must be positive");
  }
  // nearer or farther than where it was read, the label looks larger or smaller about its edge
  const vision::LabelQuad predicted = predict_label(seen, edge_now, depth_then / depth_now);
  const std::optional<std::size_t> found = follow_label(labels, predicted, start_match_bound(predicted));
  if (!found) return {predicted, false};
  const cv::Point2d miss = edge_centre(labels[*found]) - edge_centre(predicted);
  return {labels[*found], true, std::hypot(miss.x, miss.y)};
}

std::optional<std::size_t> follow_label(const std::vector<vision::LabelQuad>& labels, const vision::LabelQuad& previous,
                                        std::optional<double> max_distance) {
  const cv::Point2d last = edge_centre(previous);
  const double height = vision::label_height(previous);
  std::optional<std::size_t> best;
  // between two frames the edge moves a few pixels; a neighbour's is a label's width away,
  // which on the narrowest books is under half the label's height
  if (max_distance && !(*max_distance >= 0.0))
    throw InputError("follow_label: the largest distance must not be negative");
  double best_distance = max_distance ? *max_distance : std::max(8.0, 0.25 * height);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const double ratio = vision::label_height(labels[i]) / std::max(height, 1.0);
    if (ratio < 0.6 || ratio > 1.7) continue;
    const cv::Point2d d = edge_centre(labels[i]) - last;
    const double distance = std::hypot(d.x, d.y);
    if (distance < best_distance) {
      best_distance = distance;
      best = i;
    }
  }
  return best;
}

void ApproachDrift::observe(double lateral_speed, double forward_speed, bool turning) {
  if (turning || !(forward_speed > kMinForwardSpeed) || !std::isfinite(lateral_speed) || !std::isfinite(forward_speed))
    return;
  per_forward_ += smoothing_ * (lateral_speed / forward_speed - per_forward_);
}

bool wider_than_book(double label_width, double seen_width, double margin) { return label_width > seen_width + margin; }

namespace {

// the visual servo's state across frames
struct ServoState {
  vision::LabelQuad target;
  bool taken_up = false;  // a frame has had the target; before, it is the set-up's
  int frames_lost = 0;
  int frames_converged = 0;
  bool converged = false;
  bool lost = false;
  double last_grab = -1e9;
  std::optional<Twist> last_vision;  // the servo's twist from the latest frame
  ApproachDrift drift;               // its lateral speed per forward speed
  std::optional<double> lean;        // the book's lean (rad), smoothed over frames
};

// what the loop runs on, fixed for the grasp
struct Episode {
  hal::Robot& robot;
  const kinematics::ArmModel& arm;
  const GraspSetup& setup;
  const GraspOptions& options;
  hal::StereoCalibration calibration;
  hal::Duration period;
  Eigen::Isometry3d task_T_base;
  Eigen::VectorXd start_posture;
  Eigen::VectorXd posture;  // the null space's preferred posture
  Eigen::Isometry3d base_T_camera_start;
  Eigen::VectorXd still;  // zero joint velocities
};

// the loop's state across cycles
struct LoopState {
  ServoState servo;
  // the pose the commanded twist integrates to, tracked on the axes that are not compliant
  Eigen::Matrix3d reference_orientation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d reference_position = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> sensor_positions;  // the last three, for the sensor's acceleration
  std::vector<hal::Wrench> payload_samples;       // the held book, while it is held still
  std::vector<Eigen::Matrix3d> payload_orientations;
  double peak_force = 0.0;   // N, before the book is lifted
  double grasp_start = 0.0;  // s, on the robot's clock
};

// one cycle's measurements
struct Sensed {
  Eigen::VectorXd q;
  Eigen::Isometry3d base_T_tcp = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d task_T_tcp = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d base_T_sensor = Eigen::Isometry3d::Identity();
  hal::Wrench contact;  // processed, in the sensor frame
};

const std::string kTcpFrame = kinematics::frames::kTcp;
const std::string kSensorFrame = kinematics::frames::kWristSensor;

// a second abort would end the retreat too
void abort_once(BookGrasp& grasp, GraspFailure failure, const std::string& why, double t) {
  if (grasp.phase() != GraspPhase::retreat) grasp.abort(failure, why, t);
}

// the devices' cycle: every read and write goes through here, so one failure ends the grasp
bool cycle_ok(hal::ReturnStatus status, const std::string& failed, BookGrasp& grasp, const char* what, double time) {
  if (status == hal::ReturnStatus::ok) return true;
  grasp.abort(GraspFailure::device_error, std::string("device error: ") + failed + " failed to " + what, time);
  return false;
}

bool read_devices(const Episode& e, BookGrasp& grasp, double t) {
  std::string failed;
  return cycle_ok(e.robot.read_all(e.robot.clock->now(), e.period, &failed), failed, grasp, "read", t);
}

bool write_devices(const Episode& e, BookGrasp& grasp, double t) {
  std::string failed;
  return cycle_ok(e.robot.write_all(e.robot.clock->now(), e.period, &failed), failed, grasp, "write", t);
}

// the set-up and options the loop cannot follow
void check_setup(const GraspSetup& setup, const GraspOptions& options) {
  if (!setup.plane.valid) throw InputError("grasp setup: the books' plane is not known");
  if (!(setup.initial_width >= 0.0 && setup.initial_width <= options.grasp.gripper.max_width)) {
    throw InputError("grasp setup: the initial opening is outside the gripper's range");
  }
  if (!(options.control_period > 0.0) || !(options.camera_period >= options.control_period)) {
    throw InputError("grasp options: the control period must be positive and the camera's no shorter");
  }
  if (!(setup.feature_target.depth > 0.0) || !std::isfinite(setup.feature_target.x)) {
    throw InputError("grasp setup: the feature target needs a positive depth and a finite x");
  }
  const ServoTracking& tracking = options.tracking;
  if (!(options.roll.gain > 0.0) || !(options.roll.max_rate > 0.0) || !(options.roll.upright_band >= 0.0) ||
      !(tracking.converged_roll > 0.0) || !(tracking.lean_smoothing > 0.0 && tracking.lean_smoothing <= 1.0)) {
    throw InputError(
        "grasp options: the roll servo's gain, rate and convergence must be positive, its smoothing in (0, 1]");
  }
  if (!(options.servo.gain > 0.0) || !(options.servo.max_speed > 0.0) || !(options.hold_gain >= 0.0) ||
      tracking.converged_frames < 1 || tracking.lost_frames < 1 || !(options.max_duration > 0.0)) {
    throw InputError("grasp options: servo gain and speed, hold gain, frame counts and duration must be positive");
  }
}

// the servo would follow an edge that is not the book's: the nail lands beside it
GraspOutcome not_attempted(const GraspSetup& setup) {
  GraspOutcome outcome;
  outcome.failure = GraspFailure::label_wider_than_book;
  outcome.reason = "the target's label is seen " + std::to_string(*setup.label_width * 1000.0) +
                   " mm wide, wider than its book (" + std::to_string(*setup.seen_width * 1000.0) +
                   " mm): it takes in a neighbour's; not attempted";
  outcome.events.push_back({0.0, GraspPhase::failed, outcome.reason});
  return outcome;
}

Episode start_episode(hal::Robot& robot, const kinematics::ArmModel& arm, const GraspSetup& setup,
                      const GraspOptions& options, const hal::StereoCalibration& calibration) {
  const Eigen::VectorXd start_posture = robot.arm->joint_state().position;
  if (options.posture.size() != 0 && options.posture.size() != start_posture.size()) {
    throw InputError("grasp options: the posture has " + std::to_string(options.posture.size()) + " joints, the arm " +
                     std::to_string(start_posture.size()));
  }
  return Episode{robot,
                 arm,
                 setup,
                 options,
                 calibration,
                 hal::Duration(options.control_period),
                 setup.base_T_task.inverse(),
                 start_posture,
                 options.posture.size() != 0 ? options.posture : start_posture,
                 arm.forward(start_posture, kTcpFrame) * calibration.ee_T_left,
                 Eigen::VectorXd::Zero(robot.arm->dof())};
}

// the approach opening, then the tare, at rest and out of contact; the outcome when it fails
std::optional<GraspOutcome> tare(const Episode& e, BookGrasp& grasp, WrenchProcessor& wrench) {
  e.robot.arm->set_velocity_command(e.still);
  if (e.robot.gripper->set_command({e.setup.initial_width, 0.05, 20.0}) != hal::ReturnStatus::ok) {
    throw InputError("grasp setup: the gripper rejected the approach opening");
  }
  std::vector<hal::Wrench> samples;
  const double settle = 0.6;
  for (double t = 0.0; t < settle + e.options.tare_time; t += e.options.control_period) {
    const hal::Time now = e.robot.clock->now();
    if (!read_devices(e, grasp, 0.0) || !write_devices(e, grasp, 0.0)) break;
    if (t >= settle) samples.push_back(e.robot.wrist_sensor->wrench());
    e.robot.clock->wait_until(now + e.period);
  }
  if (!grasp.failure().empty() || samples.empty()) {
    GraspOutcome outcome;
    outcome.failure = grasp.failure().empty() ? GraspFailure::tare_failed : grasp.failure_code();
    outcome.reason = grasp.failure().empty() ? "the tare had no samples" : grasp.failure();
    return outcome;
  }
  wrench.tare(samples, e.arm.forward(e.robot.arm->joint_state().position, kSensorFrame).linear());
  return std::nullopt;
}

LoopState start_loop(const Episode& e) {
  LoopState s;
  s.servo.target = e.setup.target;
  s.reference_orientation = (e.task_T_base * e.arm.forward(e.start_posture, kTcpFrame)).linear();
  s.reference_position = (e.task_T_base * e.arm.forward(e.start_posture, kTcpFrame)).translation();
  s.grasp_start = e.robot.clock->now().count();
  return s;
}

// the grasp's time limit, and past it with the retreat's own: false once the loop must end
bool within_time(const Episode& e, BookGrasp& grasp, double t) {
  if (t > e.options.max_duration + e.options.grasp.limits.phase_timeout) {
    grasp.abort(GraspFailure::retreat_timeout, "the retreat took too long", t);
    return false;
  }
  if (t > e.options.max_duration) {
    abort_once(grasp, GraspFailure::grasp_timeout,
               "the grasp took longer than " + std::to_string(e.options.max_duration) + " s", t);
  }
  return true;
}

// where the tool is, and what it feels
Sensed sense(const Episode& e, WrenchProcessor& wrench, LoopState& s) {
  Sensed now;
  now.q = e.robot.arm->joint_state().position;
  now.base_T_tcp = e.arm.forward(now.q, kTcpFrame);
  now.task_T_tcp = e.task_T_base * now.base_T_tcp;
  now.base_T_sensor = e.arm.forward(now.q, kSensorFrame);
  s.sensor_positions.push_back(now.base_T_sensor.translation());
  if (s.sensor_positions.size() > 3) s.sensor_positions.erase(s.sensor_positions.begin());
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  const std::size_t n = s.sensor_positions.size();
  if (n >= 3) {
    const std::vector<Eigen::Vector3d>& p = s.sensor_positions;
    acceleration = (p[n - 1] - 2.0 * p[n - 2] + p[n - 3]) / (e.options.control_period * e.options.control_period);
  }
  now.contact = wrench.update(e.robot.wrist_sensor->wrench(), now.base_T_sensor, acceleration);
  return now;
}

// the books' plane in the task frame gives how far the long nail still has to go
std::optional<double> distance_to_books(const Episode& e, const Eigen::Isometry3d& task_T_tcp,
                                        const Eigen::Vector3d& position) {
  const Eigen::Isometry3d task_T_camera_start = e.task_T_base * e.base_T_camera_start;
  const Eigen::Vector3d normal = task_T_camera_start.linear() * e.setup.plane.normal;
  const Eigen::Vector3d on_plane = task_T_camera_start * (-e.setup.plane.distance * e.setup.plane.normal);
  const Eigen::Vector3d tool_axis = task_T_tcp.linear().col(2);
  const GripperGeometry& gripper = e.options.grasp.gripper;
  const Eigen::Vector3d tip =
      position + gripper.left_nail_lead * tool_axis - gripper.nail_half_height * task_T_tcp.linear().col(1);
  if (std::abs(normal.z()) > 0.5) return normal.dot(on_plane - tip) / normal.z();
  return std::nullopt;
}

// what the state machine knows this cycle, in the task frame, but for the servo's twist
GraspInputs grasp_inputs(const Episode& e, const Sensed& now, const ServoState& servo, double t) {
  const Eigen::Matrix3d task_R_sensor = e.task_T_base.linear() * now.base_T_sensor.linear();
  GraspInputs in;
  in.time = t;
  in.position = now.task_T_tcp.translation();
  in.force = task_R_sensor * now.contact.force;
  in.torque = task_R_sensor * now.contact.torque;
  in.gripper_width = e.robot.gripper->gripper_state().width;
  in.gripper_speed = e.robot.gripper->gripper_state().speed;
  in.vision_converged = servo.converged;
  in.pitch = tool_pitch(now.task_T_tcp.linear());
  in.roll = tool_roll(now.task_T_tcp.linear());
  if (servo.lost && servo.converged) in.drift_per_forward = servo.drift.per_forward();
  in.distance_to_books = distance_to_books(e, now.task_T_tcp, in.position);
  return in;
}

GraspSample sample_of(const GraspInputs& in) {
  GraspSample sample;
  sample.time = in.time;
  sample.position = in.position;
  sample.force = in.force;
  sample.torque = in.torque;
  sample.gripper_width = in.gripper_width;
  sample.roll = in.roll;
  return sample;
}

// the left image, at the camera's rate, while the servo or a recording wants it; empty when
// none was grabbed
cv::Mat grab_frame(const Episode& e, BookGrasp& grasp, ServoState& servo, bool servoing, double t) {
  cv::Mat frame;
  if ((servoing || e.options.frames_throughout) && t - servo.last_grab >= e.options.camera_period - 1e-9) {
    servo.last_grab = t;
    if (e.robot.camera->grab() != hal::ReturnStatus::ok ||
        e.robot.camera->retrieve(hal::CameraSide::left, frame) != hal::ReturnStatus::ok) {
      frame.release();
      // only the servo needs the frame; a recording just loses one
      if (servoing) abort_once(grasp, GraspFailure::device_error, "device error: the camera failed to grab", t);
    }
  }
  return frame;
}

// the servo's twist in the task frame for the feature at normalised x and depth z: lateral,
// and for a leaning book the roll, about the point a nail's lead ahead of the tcp (between the
// jaws, level with the long nail's tip: the lateral servo is putting it where it must be, and
// with the tool and the book turned alike about it, s* still holds)
Twist servo_twist(const Episode& e, const ServoState& servo, const Eigen::Isometry3d& task_T_camera,
                  const Eigen::Isometry3d& task_T_tcp, double x, double z, double roll) {
  const Twist camera_twist = lateral_visual_servo(x, e.setup.feature_target, z, e.options.servo);
  Twist task_twist = Twist::Zero();
  task_twist.head<3>() = task_T_camera.linear() * camera_twist.head<3>();
  if (servo.lean) {
    const Twist roll_twist = roll_visual_servo(*servo.lean, roll, e.options.roll);
    const Eigen::Vector3d w = roll_twist.tail<3>();
    task_twist.tail<3>() = w;
    task_twist.head<3>() += w.cross(-e.options.grasp.gripper.left_nail_lead * task_T_tcp.linear().col(2));
  }
  return task_twist;
}

// one frame of the visual servo: the target followed, its twist, the lean and the convergence
void visual_servo(const Episode& e, BookGrasp& grasp, const Sensed& now, const cv::Mat& frame, ServoState& servo,
                  GraspInputs& in, GraspSample& sample) {
  const Eigen::Matrix3d& k = e.calibration.left.K;
  const ServoTracking& tracking = e.options.tracking;
  const Eigen::Isometry3d base_T_camera = now.base_T_tcp * e.calibration.ee_T_left;
  const Eigen::Isometry3d task_T_camera = e.task_T_base * base_T_camera;
  const Eigen::Isometry3d now_T_start = base_T_camera.inverse() * e.base_T_camera_start;
  const std::vector<vision::LabelQuad> labels = segment_level_labels(frame, image_roll(task_T_camera.linear()), k);
  sample.labels = labels;
  sample.image_size = frame.size();
  // until a frame has had it, the target is the set-up's, seen or predicted from where the
  // arm stands still (the reach waits for it): it is sought only near there
  const std::optional<std::size_t> found = follow_label(
      labels, servo.target, servo.taken_up ? std::nullopt : std::optional(start_match_bound(servo.target)));
  if (!found) {
    // near the books the label leaves the view: expected once the servo has converged
    if (++servo.frames_lost >= tracking.lost_frames) {
      servo.lost = true;
      if (!servo.converged) {
        abort_once(grasp, GraspFailure::label_lost, "the target's label was lost before the visual servo converged",
                   in.time);
      }
    }
    return;
  }
  servo.frames_lost = 0;
  servo.target = labels[*found];
  servo.taken_up = true;
  sample.target_label = servo.target;
  const cv::Point2d edge = edge_centre(servo.target);
  const double x = (edge.x - k(0, 2)) / k(0, 0);
  const double y = (edge.y - k(1, 2)) / k(1, 1);
  const std::optional<double> z = depth_on_plane(e.setup.plane, now_T_start, x, y);
  const std::optional<double> lean =
      label_lean(servo.target, move_plane(e.setup.plane, now_T_start), k, task_T_camera.linear());
  if (lean) servo.lean = servo.lean ? *servo.lean + tracking.lean_smoothing * (*lean - *servo.lean) : *lean;
  if (!z) return;
  const Twist task_twist = servo_twist(e, servo, task_T_camera, now.task_T_tcp, x, *z, in.roll);
  in.vision = task_twist;
  servo.last_vision = task_twist;
  const double desired = e.setup.feature_target.at_depth(*z);
  sample.feature = x;
  sample.desired_feature = desired;
  sample.lateral_error = (x - desired) * *z;
  sample.feature_depth = *z;
  sample.lean = servo.lean;
  const bool rolled =
      !servo.lean || std::abs(roll_target(*servo.lean, e.options.roll) - in.roll) < tracking.converged_roll;
  servo.frames_converged =
      std::abs(*sample.lateral_error) < tracking.converged_error && rolled ? servo.frames_converged + 1 : 0;
  if (servo.frames_converged >= tracking.converged_frames) servo.converged = true;
}

// the twist with the pose it integrates to tracked on the directions that are not force
// controlled: servo lag and integration errors do not accumulate there
Twist track_pose(const GraspOptions& options, const GraspOutput& out, const Eigen::Vector3d& position,
                 const Eigen::Matrix3d& task_R_tcp, bool turning, LoopState& s) {
  Twist twist = out.twist;
  for (int a = 0; a < 3; ++a) {
    if (out.compliant[a] > 0.0) {
      s.reference_position[a] = position[a];
    } else {
      twist[a] += options.hold_gain * (s.reference_position[a] - position[a]);
      s.reference_position[a] += out.twist[a] * options.control_period;
    }
  }
  // the roll to a leaning book is closed by vision on the tool's measured roll: its reference
  // follows that roll (one that ran ahead of an arm slowed into its velocity limits would carry
  // the tool past the lean)
  if (turning) {
    const double lead = tool_roll(s.reference_orientation) - tool_roll(task_R_tcp);
    s.reference_orientation =
        Eigen::AngleAxisd(-lead, Eigen::Vector3d::UnitZ()).toRotationMatrix() * s.reference_orientation;
  }
  const Eigen::Vector3d turn = rotation_vector(s.reference_orientation * task_R_tcp.transpose());
  twist.tail<3>() += options.hold_gain * turn;
  const Eigen::Vector3d w = out.twist.tail<3>() * options.control_period;
  if (w.norm() > 0.0) {
    s.reference_orientation = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * s.reference_orientation;
  }
  return twist;
}

// the held book's samples for its payload, and the largest force before it is lifted
void record(const BookGrasp& grasp, const Sensed& now, const GraspInputs& in, LoopState& s) {
  if (grasp.phase() == GraspPhase::hold) {
    s.payload_samples.push_back(now.contact);
    s.payload_orientations.push_back(now.base_T_sensor.linear());
  }
  if (grasp.phase() != GraspPhase::pull_out && grasp.phase() != GraspPhase::hold &&
      grasp.phase() != GraspPhase::put_back) {
    s.peak_force = std::max(s.peak_force, in.force.norm());
  }
}

// task twist to joint velocities, the redundancy in the null space
JointVelocities joint_velocities(const Episode& e, const Eigen::VectorXd& q, const Twist& twist) {
  Twist base_twist;
  base_twist.head<3>() = e.setup.base_T_task.linear() * twist.head<3>();
  base_twist.tail<3>() = e.setup.base_T_task.linear() * twist.tail<3>();
  return resolve_twist(e.arm.jacobian(q, kTcpFrame), base_twist, q, e.posture, e.arm.limits(), e.options.redundancy);
}

// the joint limits, then the arm's and the gripper's commands
void send_commands(const Episode& e, BookGrasp& grasp, const Eigen::VectorXd& q, JointVelocities& joints,
                   const GraspOutput& out, double t) {
  for (int j = 0; j < e.arm.dof(); ++j) {
    const kinematics::JointLimits& limit = e.arm.limits()[static_cast<std::size_t>(j)];
    const bool at_lower = q[j] < limit.lower + e.options.joint_limit_margin && joints.velocity[j] < 0.0;
    const bool at_upper = q[j] > limit.upper - e.options.joint_limit_margin && joints.velocity[j] > 0.0;
    if (at_lower || at_upper) {
      abort_once(grasp, GraspFailure::joint_limit, "joint limit: " + e.arm.joint_names()[static_cast<std::size_t>(j)],
                 t);
      joints.velocity.setZero();  // nothing more toward the limit, not even this cycle
    }
  }
  if (e.robot.arm->set_velocity_command(joints.velocity) != hal::ReturnStatus::ok) {
    abort_once(grasp, GraspFailure::velocity_limit, "velocity limit: the arm rejected the joint velocities", t);
    e.robot.arm->set_velocity_command(e.still);
  }
  if (out.gripper && e.robot.gripper->set_command(*out.gripper) != hal::ReturnStatus::ok) {
    abort_once(grasp, GraspFailure::gripper_rejected, "the gripper rejected a command", t);
  }
}

// one control cycle; false once the loop must end
bool control_cycle(const Episode& e, BookGrasp& grasp, WrenchProcessor& wrench, LoopState& s,
                   const GraspObserver& observer) {
  const hal::Time now = e.robot.clock->now();
  const double t = now.count() - s.grasp_start;
  if (!within_time(e, grasp, t)) return false;
  if (!read_devices(e, grasp, t)) return true;
  const Sensed sensed = sense(e, wrench, s);
  GraspInputs in = grasp_inputs(e, sensed, s.servo, t);
  GraspSample sample = sample_of(in);
  // the visual servo, at the camera's rate, while the reach wants it
  const bool servoing = grasp.phase() == GraspPhase::reach && !s.servo.lost;
  const cv::Mat frame = grab_frame(e, grasp, s.servo, servoing, t);
  if (servoing && !frame.empty()) visual_servo(e, grasp, sensed, frame, s.servo, in, sample);
  // the servo turns the tool to a lean (for an upright book it holds the roll at the task's)
  const bool turning = servoing && s.servo.lean && roll_target(*s.servo.lean, e.options.roll) != 0.0;
  in.awaiting_target = servoing && !s.servo.taken_up;
  // between frames the servo's last twist stands (the camera runs slower than the loop)
  if (!in.vision && servoing && s.servo.last_vision && s.servo.frames_lost == 0) in.vision = s.servo.last_vision;
  const GraspOutput out = grasp.step(in);
  if (in.vision) s.servo.drift.observe((*in.vision)[axis::vx], out.twist[axis::vz], turning);
  if (grasp.finished()) return false;
  const Twist twist = track_pose(e.options, out, in.position, sensed.task_T_tcp.linear(), turning, s);
  record(grasp, sensed, in, s);
  JointVelocities joints = joint_velocities(e, sensed.q, twist);
  sample.velocity_scale = joints.scale;
  send_commands(e, grasp, sensed.q, joints, out, t);
  sample.phase = grasp.phase();
  if (!write_devices(e, grasp, t)) return true;
  if (observer) observer(sample, frame.empty() ? nullptr : &frame);
  e.robot.clock->wait_until(now + e.period);
  return true;
}

// the arm stopped where it is, and how the grasp went
GraspOutcome finish(const Episode& e, const BookGrasp& grasp, const LoopState& s, const Eigen::Vector3d& gravity) {
  e.robot.arm->set_velocity_command(e.still);
  e.robot.write_all(e.robot.clock->now(), e.period);
  GraspOutcome outcome;
  outcome.success = grasp.succeeded();
  outcome.refused = grasp.refused();
  outcome.failure = grasp.failure_code();
  outcome.reason = grasp.succeeded() ? "book held" : grasp.failure();
  outcome.duration = e.robot.clock->now().count() - s.grasp_start;
  outcome.contact_time = grasp.contact_time();
  outcome.gripped_time = grasp.gripped_time();
  outcome.clear_time = grasp.clear_time();
  outcome.peak_force = s.peak_force;
  outcome.events = grasp.events();
  if (!s.payload_samples.empty())
    outcome.payload = estimate_payload(s.payload_samples, s.payload_orientations, gravity);
  return outcome;
}

}  // namespace

GraspOutcome run_book_grasp(hal::Robot& robot, const kinematics::ArmModel& arm, const GraspSetup& setup,
                            const GraspOptions& options, const GraspObserver& observer) {
  check_setup(setup, options);
  const hal::StereoCalibration calibration = robot.camera->calibration();
  if (calibration.end_effector_frame != kTcpFrame) {
    throw InputError("grasp setup: the camera is calibrated to '" + calibration.end_effector_frame + "', not the tcp");
  }
  WrenchProcessingOptions wrench_options = options.wrench;
  wrench_options.sample_period = options.control_period;
  WrenchProcessor wrench(wrench_options);
  BookGrasp grasp(options.grasp, setup.seen_width, setup.label_width, setup.seen_width_uncertainty);
  if (setup.seen_width && setup.label_width &&
      wider_than_book(*setup.label_width, *setup.seen_width, options.label_width_margin)) {
    return not_attempted(setup);
  }
  const Episode episode = start_episode(robot, arm, setup, options, calibration);
  if (std::optional<GraspOutcome> failed = tare(episode, grasp, wrench)) return *failed;
  LoopState state = start_loop(episode);
  while (!grasp.finished() && control_cycle(episode, grasp, wrench, state, observer)) {
  }
  return finish(episode, grasp, state, wrench_options.gravity);
}

}  // namespace librarian::controllers

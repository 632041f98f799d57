#include "librarian/controllers/grasp_episode.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "librarian/common/error.h"
#include "librarian/kinematics/librarian_arm.h"

namespace librarian::controllers {
namespace {

Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

// the feature's depth: the ray through the normalised point (x, y) meets the books' plane,
// carried from the first frame to this one by the arm's own motion
std::optional<double> depth_on_plane(const vision::PlaneEstimate& plane, const Eigen::Isometry3d& now_T_start,
                                     double x, double y) {
  const Eigen::Vector3d normal = now_T_start.linear() * plane.normal;
  const Eigen::Vector3d point = now_T_start * (-plane.distance * plane.normal);
  const Eigen::Vector3d ray(x, y, 1.0);
  const double along = normal.dot(ray);
  if (std::abs(along) < 1e-9) return std::nullopt;
  const double z = normal.dot(point) / along;
  if (!(z > 0.0)) return std::nullopt;
  return z;
}

struct ServoState {
  vision::LabelQuad target;
  bool taken_up = false;  // a frame has had the target; before, it is the set-up's
  int frames_lost = 0;
  int frames_converged = 0;
  bool converged = false;
  bool lost = false;
  double last_grab = -1e9;
  std::optional<Twist> last_vision;   // the servo's twist from the latest frame
  ApproachDrift drift;                // its lateral speed per forward speed
  std::optional<double> lean;         // the book's lean (rad), smoothed over frames
};

// the devices' cycle: every read and write goes through here, so one failure ends the grasp
bool cycle_ok(hal::ReturnStatus status, const std::string& failed, BookGrasp& grasp, const char* what, double time) {
  if (status == hal::ReturnStatus::ok) return true;
  grasp.abort(GraspFailure::device_error, std::string("device error: ") + failed + " failed to " + what, time);
  return false;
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

std::optional<double> label_lean(const vision::LabelQuad& label, const vision::PlaneEstimate& plane, const Eigen::Matrix3d& k,
                                 const Eigen::Matrix3d& task_R_camera) {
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
  const cv::Mat level_from_frame = cv::getRotationMatrix2D(centre, roll * 180.0 / M_PI, 1.0);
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

double start_match_bound(const vision::LabelQuad& predicted) { return std::max(4.0, 0.1 * vision::label_height(predicted)); }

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
  if (max_distance && !(*max_distance >= 0.0)) throw InputError("follow_label: the largest distance must not be negative");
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
  if (turning || !(forward_speed > kMinForwardSpeed) || !std::isfinite(lateral_speed) || !std::isfinite(forward_speed)) return;
  per_forward_ += smoothing_ * (lateral_speed / forward_speed - per_forward_);
}

bool wider_than_book(double label_width, double recorded_width, double margin) { return label_width > recorded_width + margin; }

GraspOutcome run_book_grasp(hal::Robot& robot, const kinematics::ArmModel& arm, const GraspSetup& setup,
                            const GraspOptions& options, const GraspObserver& observer) {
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
  if (!(options.roll.gain > 0.0) || !(options.roll.max_rate > 0.0) || !(options.roll.upright_band >= 0.0) ||
      !(options.tracking.converged_roll > 0.0) || !(options.tracking.lean_smoothing > 0.0 && options.tracking.lean_smoothing <= 1.0)) {
    throw InputError("grasp options: the roll servo's gain, rate and convergence must be positive, its smoothing in (0, 1]");
  }
  if (!(options.servo.gain > 0.0) || !(options.servo.max_speed > 0.0) || !(options.hold_gain >= 0.0) ||
      options.tracking.converged_frames < 1 || options.tracking.lost_frames < 1 || !(options.max_duration > 0.0)) {
    throw InputError("grasp options: servo gain and speed, hold gain, frame counts and duration must be positive");
  }
  const hal::StereoCalibration calibration = robot.camera->calibration();
  const Eigen::Matrix3d& k = calibration.left.K;
  const std::string tcp = kinematics::frames::kTcp;
  const std::string sensor = kinematics::frames::kWristSensor;
  if (calibration.end_effector_frame != tcp) throw InputError("grasp setup: the camera is calibrated to '" + calibration.end_effector_frame + "', not the tcp");
  WrenchProcessingOptions wrench_options = options.wrench;
  wrench_options.sample_period = options.control_period;
  WrenchProcessor wrench(wrench_options);
  BookGrasp grasp(options.grasp, setup.recorded_width, setup.label_width);
  GraspOutcome outcome;
  if (setup.recorded_width && setup.label_width &&
      wider_than_book(*setup.label_width, *setup.recorded_width, options.label_width_margin)) {
    // the servo would follow an edge that is not the book's: the nail lands beside it
    outcome.failure = GraspFailure::label_wider_than_book;
    outcome.reason = "the target's label is seen " + std::to_string(*setup.label_width * 1000.0) +
                     " mm wide, wider than its book (" + std::to_string(*setup.recorded_width * 1000.0) +
                     " mm): it takes in a neighbour's; not attempted";
    outcome.events.push_back({0.0, GraspPhase::failed, outcome.reason});
    return outcome;
  }

  const hal::Duration period(options.control_period);
  const Eigen::Isometry3d task_T_base = setup.base_T_task.inverse();
  const Eigen::VectorXd start_posture = robot.arm->joint_state().position;
  if (options.posture.size() != 0 && options.posture.size() != start_posture.size()) {
    throw InputError("grasp options: the posture has " + std::to_string(options.posture.size()) + " joints, the arm " +
                     std::to_string(start_posture.size()));
  }
  const Eigen::VectorXd posture = options.posture.size() != 0 ? options.posture : start_posture;
  const Eigen::Isometry3d base_T_camera_start = arm.forward(start_posture, tcp) * calibration.ee_T_left;

  // the approach opening, then the tare, at rest and out of contact
  std::string failed;
  auto read = [&](double t) { return cycle_ok(robot.read_all(robot.clock->now(), period, &failed), failed, grasp, "read", t); };
  auto write = [&](double t) { return cycle_ok(robot.write_all(robot.clock->now(), period, &failed), failed, grasp, "write", t); };
  const Eigen::VectorXd still = Eigen::VectorXd::Zero(robot.arm->dof());
  robot.arm->set_velocity_command(still);
  if (robot.gripper->set_command({setup.initial_width, 0.05, 20.0}) != hal::ReturnStatus::ok) {
    throw InputError("grasp setup: the gripper rejected the approach opening");
  }
  std::vector<hal::Wrench> tare_samples;
  const double settle = 0.6;
  for (double t = 0.0; t < settle + options.tare_time; t += options.control_period) {
    const hal::Time now = robot.clock->now();
    if (!read(0.0) || !write(0.0)) break;
    if (t >= settle) tare_samples.push_back(robot.wrist_sensor->wrench());
    robot.clock->wait_until(now + period);
  }
  if (!grasp.failure().empty() || tare_samples.empty()) {
    outcome.failure = grasp.failure().empty() ? GraspFailure::tare_failed : grasp.failure_code();
    outcome.reason = grasp.failure().empty() ? "the tare had no samples" : grasp.failure();
    return outcome;
  }
  wrench.tare(tare_samples, arm.forward(robot.arm->joint_state().position, sensor).linear());

  ServoState servo;
  servo.target = setup.target;
  Eigen::Matrix3d reference_orientation = (task_T_base * arm.forward(start_posture, tcp)).linear();
  Eigen::Vector3d reference_position = (task_T_base * arm.forward(start_posture, tcp)).translation();
  std::vector<Eigen::Vector3d> sensor_positions;
  std::vector<hal::Wrench> payload_samples;
  std::vector<Eigen::Matrix3d> payload_orientations;
  const double grasp_start = robot.clock->now().count();

  while (!grasp.finished()) {
    const hal::Time now = robot.clock->now();
    const double t = now.count() - grasp_start;
    // abort once: a second abort would end the retreat too
    const auto abort_once = [&](GraspFailure failure, const std::string& why) {
      if (grasp.phase() != GraspPhase::retreat) grasp.abort(failure, why, t);
    };
    if (t > options.max_duration + options.grasp.limits.phase_timeout) {
      grasp.abort(GraspFailure::retreat_timeout, "the retreat took too long", t);
      break;
    }
    if (t > options.max_duration) abort_once(GraspFailure::grasp_timeout, "the grasp took longer than " + std::to_string(options.max_duration) + " s");
    if (!read(t)) continue;

    // where the tool is, and what it feels
    const Eigen::VectorXd q = robot.arm->joint_state().position;
    const Eigen::Isometry3d base_T_tcp = arm.forward(q, tcp);
    const Eigen::Isometry3d task_T_tcp = task_T_base * base_T_tcp;
    const Eigen::Isometry3d base_T_sensor = arm.forward(q, sensor);
    sensor_positions.push_back(base_T_sensor.translation());
    if (sensor_positions.size() > 3) sensor_positions.erase(sensor_positions.begin());
    Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
    const std::size_t n = sensor_positions.size();
    if (n >= 3) {
      acceleration = (sensor_positions[n - 1] - 2.0 * sensor_positions[n - 2] + sensor_positions[n - 3]) /
                     (options.control_period * options.control_period);
    }
    const hal::Wrench contact = wrench.update(robot.wrist_sensor->wrench(), base_T_sensor, acceleration);
    const Eigen::Matrix3d task_R_sensor = task_T_base.linear() * base_T_sensor.linear();

    GraspInputs in;
    in.time = t;
    in.position = task_T_tcp.translation();
    in.force = task_R_sensor * contact.force;
    in.torque = task_R_sensor * contact.torque;
    in.gripper_width = robot.gripper->gripper_state().width;
    in.gripper_speed = robot.gripper->gripper_state().speed;
    in.vision_converged = servo.converged;
    in.pitch = tool_pitch(task_T_tcp.linear());
    in.roll = tool_roll(task_T_tcp.linear());
    if (servo.lost && servo.converged) in.drift_per_forward = servo.drift.per_forward();
    {
      // the books' plane in the task frame gives how far the long nail still has to go
      const Eigen::Isometry3d task_T_camera_start = task_T_base * base_T_camera_start;
      const Eigen::Vector3d normal = task_T_camera_start.linear() * setup.plane.normal;
      const Eigen::Vector3d on_plane = task_T_camera_start * (-setup.plane.distance * setup.plane.normal);
      const Eigen::Vector3d tool_axis = task_T_tcp.linear().col(2);
      const Eigen::Vector3d tip = in.position + options.grasp.gripper.left_nail_lead * tool_axis -
                                  options.grasp.gripper.nail_half_height * task_T_tcp.linear().col(1);
      if (std::abs(normal.z()) > 0.5) in.distance_to_books = normal.dot(on_plane - tip) / normal.z();
    }

    GraspSample sample;
    sample.time = t;
    sample.position = in.position;
    sample.force = in.force;
    sample.torque = in.torque;
    sample.gripper_width = in.gripper_width;
    sample.roll = in.roll;

    // the visual servo, at the camera's rate, while the reach wants it
    cv::Mat frame;
    const bool servoing = grasp.phase() == GraspPhase::reach && !servo.lost;
    if ((servoing || options.frames_throughout) && t - servo.last_grab >= options.camera_period - 1e-9) {
      servo.last_grab = t;
      if (robot.camera->grab() != hal::ReturnStatus::ok ||
          robot.camera->retrieve(hal::CameraSide::left, frame) != hal::ReturnStatus::ok) {
        frame.release();
        // only the servo needs the frame; a recording just loses one
        if (servoing) abort_once(GraspFailure::device_error, "device error: the camera failed to grab");
      }
    }
    if (servoing && !frame.empty()) {
      {
        const Eigen::Isometry3d base_T_camera = base_T_tcp * calibration.ee_T_left;
        const Eigen::Isometry3d task_T_camera = task_T_base * base_T_camera;
        const Eigen::Isometry3d now_T_start = base_T_camera.inverse() * base_T_camera_start;
        const std::vector<vision::LabelQuad> labels = segment_level_labels(frame, image_roll(task_T_camera.linear()), k);
        // until a frame has had it, the target is the set-up's, seen or predicted from where
        // the arm stands still (the reach waits for it): it is sought only near there
        const std::optional<std::size_t> found =
            follow_label(labels, servo.target, servo.taken_up ? std::nullopt : std::optional(start_match_bound(servo.target)));
        if (!found) {
          // near the books the label leaves the view: expected once the servo has converged
          if (++servo.frames_lost >= options.tracking.lost_frames) {
            servo.lost = true;
            if (!servo.converged) abort_once(GraspFailure::label_lost, "the target's label was lost before the visual servo converged");
          }
        } else {
          servo.frames_lost = 0;
          servo.target = labels[*found];
          servo.taken_up = true;
          const cv::Point2d e = edge_centre(servo.target);
          const double x = (e.x - k(0, 2)) / k(0, 0);
          const double y = (e.y - k(1, 2)) / k(1, 1);
          const std::optional<double> z = depth_on_plane(setup.plane, now_T_start, x, y);
          const std::optional<double> lean =
              label_lean(servo.target, move_plane(setup.plane, now_T_start), k, task_T_camera.linear());
          if (lean) servo.lean = servo.lean ? *servo.lean + options.tracking.lean_smoothing * (*lean - *servo.lean) : *lean;
          if (z) {
            const Twist camera_twist = lateral_visual_servo(x, setup.feature_target, *z, options.servo);
            Twist task_twist = Twist::Zero();
            task_twist.head<3>() = task_T_camera.linear() * camera_twist.head<3>();
            // a leaning book: the roll, about the point a nail's lead ahead of the tcp (between
            // the jaws, level with the long nail's tip: the lateral servo is putting it where it
            // must be, and with the tool and the book turned alike about it, s* still holds)
            if (servo.lean) {
              const Twist roll = roll_visual_servo(*servo.lean, in.roll, options.roll);
              const Eigen::Vector3d w = roll.tail<3>();
              task_twist.tail<3>() = w;
              task_twist.head<3>() += w.cross(-options.grasp.gripper.left_nail_lead * task_T_tcp.linear().col(2));
            }
            in.vision = task_twist;
            servo.last_vision = task_twist;
            const double desired = setup.feature_target.at_depth(*z);
            sample.feature = x;
            sample.desired_feature = desired;
            sample.lateral_error = (x - desired) * *z;
            sample.feature_depth = *z;
            sample.lean = servo.lean;
            const bool rolled = !servo.lean || std::abs(roll_target(*servo.lean, options.roll) - in.roll) < options.tracking.converged_roll;
            servo.frames_converged =
                std::abs(*sample.lateral_error) < options.tracking.converged_error && rolled ? servo.frames_converged + 1 : 0;
            if (servo.frames_converged >= options.tracking.converged_frames) servo.converged = true;
          }
        }
      }
    }

    // the servo turns the tool to a lean (for an upright book it holds the roll at the task's)
    const bool turning = servoing && servo.lean && roll_target(*servo.lean, options.roll) != 0.0;
    in.awaiting_target = servoing && !servo.taken_up;
    // between frames the servo's last twist stands (the camera runs slower than the loop)
    if (!in.vision && servoing && servo.last_vision && servo.frames_lost == 0) in.vision = servo.last_vision;
    const GraspOutput out = grasp.step(in);
    if (in.vision) servo.drift.observe((*in.vision)[axis::vx], out.twist[axis::vz], turning);
    if (grasp.finished()) break;

    // the pose the twist integrates to is tracked on the directions that are not force
    // controlled: servo lag and integration errors do not accumulate there
    Twist twist = out.twist;
    const Eigen::Matrix3d task_R_tcp = task_T_tcp.linear();
    for (int a = 0; a < 3; ++a) {
      if (out.compliant[a] > 0.0) {
        reference_position[a] = in.position[a];
      } else {
        twist[a] += options.hold_gain * (reference_position[a] - in.position[a]);
        reference_position[a] += out.twist[a] * options.control_period;
      }
    }
    // the roll to a leaning book is closed by vision on the tool's measured roll: its reference
    // follows that roll, or a reference that ran ahead of an arm slowed into its velocity limits
    // carried the tool past the lean (15.7 degrees for a book leaning 9.7)
    if (turning) {
      const double lead = tool_roll(reference_orientation) - tool_roll(task_R_tcp);
      reference_orientation = Eigen::AngleAxisd(-lead, Eigen::Vector3d::UnitZ()).toRotationMatrix() * reference_orientation;
    }
    const Eigen::Vector3d turn = rotation_vector(reference_orientation * task_R_tcp.transpose());
    twist.tail<3>() += options.hold_gain * turn;
    const Eigen::Vector3d w = out.twist.tail<3>() * options.control_period;
    if (w.norm() > 0.0) reference_orientation = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * reference_orientation;
    if (grasp.phase() == GraspPhase::hold) {
      payload_samples.push_back(contact);
      payload_orientations.push_back(base_T_sensor.linear());
    }
    if (grasp.phase() != GraspPhase::pull_out && grasp.phase() != GraspPhase::hold) {
      outcome.peak_force = std::max(outcome.peak_force, in.force.norm());
    }

    // task twist to joint velocities, the redundancy in the null space
    Twist base_twist;
    base_twist.head<3>() = setup.base_T_task.linear() * twist.head<3>();
    base_twist.tail<3>() = setup.base_T_task.linear() * twist.tail<3>();
    JointVelocities joints = resolve_twist(arm.jacobian(q, tcp), base_twist, q, posture, arm.limits(), options.redundancy);
    sample.velocity_scale = joints.scale;
    for (int j = 0; j < arm.dof(); ++j) {
      const kinematics::JointLimits& limit = arm.limits()[static_cast<std::size_t>(j)];
      const bool at_lower = q[j] < limit.lower + options.joint_limit_margin && joints.velocity[j] < 0.0;
      const bool at_upper = q[j] > limit.upper - options.joint_limit_margin && joints.velocity[j] > 0.0;
      if (at_lower || at_upper) {
        abort_once(GraspFailure::joint_limit, "joint limit: " + arm.joint_names()[static_cast<std::size_t>(j)]);
        joints.velocity.setZero();  // nothing more toward the limit, not even this cycle
      }
    }
    if (robot.arm->set_velocity_command(joints.velocity) != hal::ReturnStatus::ok) {
      abort_once(GraspFailure::velocity_limit, "velocity limit: the arm rejected the joint velocities");
      robot.arm->set_velocity_command(still);
    }
    if (out.gripper && robot.gripper->set_command(*out.gripper) != hal::ReturnStatus::ok) {
      abort_once(GraspFailure::gripper_rejected, "the gripper rejected a command");
    }
    sample.phase = grasp.phase();
    if (!write(t)) continue;
    if (observer) observer(sample, frame.empty() ? nullptr : &frame);
    robot.clock->wait_until(now + period);
  }

  // stop the arm where it is
  robot.arm->set_velocity_command(still);
  robot.write_all(robot.clock->now(), period);
  outcome.success = grasp.succeeded();
  outcome.refused = grasp.refused();
  outcome.failure = grasp.failure_code();
  outcome.reason = grasp.succeeded() ? "book held" : grasp.failure();
  outcome.duration = robot.clock->now().count() - grasp_start;
  outcome.contact_time = grasp.contact_time();
  outcome.gripped_time = grasp.gripped_time();
  outcome.clear_time = grasp.clear_time();
  outcome.events = grasp.events();
  if (!payload_samples.empty()) {
    outcome.payload = estimate_payload(payload_samples, payload_orientations, wrench_options.gravity);
  }
  return outcome;
}

}  // namespace librarian::controllers

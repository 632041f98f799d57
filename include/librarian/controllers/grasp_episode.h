#pragma once
/// @file
/// Runs the grasp of one book on a robot: the BookGrasp state machine at 500 Hz over the
/// hardware interfaces, with the wrist sensor's processing, the visual servo on the left
/// camera and the arm's redundancy resolved in the null space. The same code drives the
/// simulated and the real robot.

#include <Eigen/Geometry>
#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "librarian/common/units.h"
#include "librarian/controllers/book_grasp.h"
#include "librarian/controllers/grasp_failure.h"
#include "librarian/controllers/hybrid_control.h"
#include "librarian/controllers/redundancy.h"
#include "librarian/controllers/wrench_processing.h"
#include "librarian/hal/robot.h"
#include "librarian/kinematics/arm_model.h"
#include "librarian/vision/label_segmentation.h"
#include "librarian/vision/plane_estimation.h"

namespace librarian::controllers {

/// What the grasp starts from: the results of the search and the vision.
struct GraspSetup {
  /// The task frame in the arm's base frame: x along the books to the right, y down, z into
  /// the shelf (from the books' plane).
  Eigen::Isometry3d base_T_task = Eigen::Isometry3d::Identity();
  /// The target's label in the left image grabbed when the grasp starts, or where it must be
  /// in it when that image's segmentation has no quad there (`find_label_at_start`). Until a
  /// frame of the servo has a quad within `start_match_bound` of this, the reach waits, still
  /// (at most `ServoTracking::lost_frames` frames).
  vision::LabelQuad target;
  /// The books' plane in the left optical frame at that moment (gives the feature's depth).
  vision::PlaneEstimate plane;
  /// Where the feature must sit (learned offline, see FeatureTarget).
  FeatureTarget feature_target;
  /// Gripper opening for the approach (m): narrower than the book, so the right nail lands on
  /// its spine.
  double initial_width = 0.01;
  /// The spine's width as seen in the reading view (m), when both its sides were found
  /// (vision::measure_spine). A library's catalog does not record it.
  std::optional<double> seen_width;
  /// The target label's width as seen (m), when measured.
  std::optional<double> label_width;
  /// m the seen width may be off (the grasp task sets it from
  /// GraspTaskOptions::spine_width_uncertainty, in pixels at the label's depth). Range: [0, 0.01).
  double seen_width_uncertainty = 0.0;
};

/// How the visual servo's frames are judged: when the servo has converged, when its target
/// is lost, and how the book's lean is smoothed.
struct ServoTracking {
  /// m: a frame whose lateral error of the feature (on the books' plane) is under this counts
  /// toward convergence. Range: > 0 (not checked).
  double converged_error = 0.001;
  /// rad: for a leaning book, the tool's roll must also be within this of its target. Range:
  /// > 0.
  double converged_roll = 0.01;
  /// Frames in a row that must count toward convergence. Range: >= 1.
  int converged_frames = 3;
  /// Frames in a row without the target after which it counts as lost (the grasp stops if the
  /// servo has not converged). Range: >= 1.
  int lost_frames = 6;
  /// The share of each frame's lean in the smoothed lean. Range: (0, 1].
  double lean_smoothing = 0.3;
};

/// Tuning of the episode around the state machine.
struct GraspOptions {
  GraspParameters grasp;
  VisualServoParameters servo;  ///< the lateral servo
  RollServoParameters roll;     ///< the tool's roll to a tilted book's lean
  ServoTracking tracking;       ///< the servo's convergence and its target's loss
  RedundancyParameters redundancy;
  WrenchProcessingOptions wrench;     ///< tool load, filter; sample_period is the control period
  double control_period = 0.002;      ///< s (500 Hz). Range: > 0.
  double camera_period = 1.0 / 24.0;  ///< s between frames while the servo runs. Range: >= control_period.
  /// m the target's label may be seen wider than its spine at set-up: a
  /// wider one takes in a neighbour's label or spine, its left edge need not be the book's,
  /// and the grasp is not attempted. Checked at set-up only. Range: any (not checked).
  double label_width_margin = 0.0015;
  double hold_gain = 4.0;  ///< 1/s, on the directions the task leaves alone. Range: >= 0.
  double joint_limit_margin =
      0.01;                    ///< rad: closer to a joint limit, moving toward it, aborts. Range: any (not checked).
  double tare_time = 0.1;      ///< s of samples averaged by the tare. Range: > 0 (else the tare fails).
  double max_duration = 60.0;  ///< s for the whole grasp, the retreat after it aside. Range: > 0.
  /// The null space's preferred posture (rad); empty: the posture the grasp starts in.
  Eigen::VectorXd posture;
  /// Grab frames for the observer all along (video), not only while the servo runs.
  bool frames_throughout = false;
};

/// One control cycle, for plots, video and evaluation.
struct GraspSample {
  double time = 0.0;  ///< s since the grasp started
  GraspPhase phase = GraspPhase::reach;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< tcp in the task frame
  Eigen::Vector3d force = Eigen::Vector3d::Zero();     ///< processed contact force, task frame
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  double gripper_width = 0.0;
  /// Visual servo, on cycles with a new frame of the target: s, s*(Z) and the lateral error (m).
  std::optional<double> feature;
  std::optional<double> desired_feature;
  std::optional<double> lateral_error;
  std::optional<double> feature_depth;  ///< Z of the feature's point (m), from the books' plane
  std::optional<double> lean;           ///< the book's lean (rad), smoothed, on those cycles
  double roll = 0.0;                    ///< the tool's roll (rad), every cycle
  double velocity_scale = 1.0;          ///< how much the joint velocities had to be scaled
  /// On cycles with a new frame: the labels segmented in it (left image, px) and the target's
  /// among them when the servo followed it. For observers (a video's overlays); the servo
  /// does not read them back.
  std::vector<vision::LabelQuad> labels;
  std::optional<vision::LabelQuad> target_label;
  cv::Size image_size;  ///< of the frame the labels were segmented in; empty on cycles without one
};

/// Called after every cycle; `frame` is the left image when one was grabbed this cycle.
using GraspObserver = std::function<void(const GraspSample& sample, const cv::Mat* frame)>;

/// How the grasp went.
struct GraspOutcome {
  bool success = false;
  bool refused = false;                       ///< stopped on purpose: the book is beyond the gripper's limits
  GraspFailure failure = GraspFailure::none;  ///< why it failed, as a code; none on success
  std::string reason;                         ///< why it failed, for people; "book held" on success
  double duration = 0.0;                      ///< s from the start of the reach to the end
  std::optional<double> contact_time;
  std::optional<double> gripped_time;
  std::optional<double> clear_time;  ///< s, the book drawn clear of the shelf
  double peak_force = 0.0;           ///< N, largest contact force before the book was lifted
  std::vector<GraspEvent> events;
  RigidLoad payload;  ///< the held book, estimated from the wrist sensor
};

/// Runs the grasp until the book is held clear of the shelf or the grasp fails. Devices must
/// be active. Control-cycle problems (a device error, a joint limit) end the grasp with a
/// failure code and a reason; only setup errors (a setup the robot cannot follow) throw, as
/// InputError.
///
/// The set-up is checked and the wrist sensor tared; then each 500 Hz cycle senses the tool's
/// pose and the contact wrench, runs the visual servo on the cycles with a frame, steps the
/// state machine, tracks the commanded pose on the axes that are not force controlled,
/// resolves the twist into joint velocities with the redundancy in the null space, sends the
/// commands and calls the observer.
GraspOutcome run_book_grasp(hal::Robot& robot, const kinematics::ArmModel& arm, const GraspSetup& setup,
                            const GraspOptions& options = {}, const GraspObserver& observer = {});

/// Where the grasp starts from, relative to the target's label: the tool pitched down so the
/// camera, 100 mm above it, keeps the label (near the bottom of the spine) in view until the
/// nails are about 13 cm from the books.
struct ApproachGeometry {
  double pitch = units::radians(30.0);  ///< rad, tool axis below horizontal. Range: (0, pi/2).
  double tip_above_label = 0.01;        ///< m, the long nail's tip above the centre of the label's edge
  double start_gap = 0.24;              ///< m, from that tip to the spines. Range: > 0.
  /// m: the left nail's left face this far right of the label's left edge, on the spine, so
  /// that following the spine to the left finds the gap. Range: >= 0.
  double nail_inside_label = 0.001;
  GripperGeometry gripper;  ///< the nails' lead and thickness place the tcp
};

/// The task frame of the books in the arm's base frame from their plane (in the left optical
/// frame, whose pose is `base_T_left`): z into the books, level; x along them to the right; y
/// down; origin at `origin`.
Eigen::Isometry3d books_task_frame(const vision::PlaneEstimate& plane, const Eigen::Isometry3d& base_T_left,
                                   const Eigen::Vector3d& origin);

/// The point of the books' plane seen at `pixel` (left optical frame), or nullopt when the
/// ray misses the plane.
std::optional<Eigen::Vector3d> point_on_plane(const vision::PlaneEstimate& plane, const Eigen::Matrix3d& k,
                                              const cv::Point2d& pixel);

/// The plane seen from a camera that has moved: `now_T_then` maps the old optical frame to the new.
vision::PlaneEstimate move_plane(const vision::PlaneEstimate& plane, const Eigen::Isometry3d& now_T_then);

/// The tcp's start pose (in the frame of `frame_axes` and `edge`): `edge` is the centre of the
/// label's left edge, `frame_axes` the task frame's orientation, `width` the gripper's opening.
Eigen::Isometry3d approach_pose(const Eigen::Matrix3d& frame_axes, const Eigen::Vector3d& edge, double width,
                                const ApproachGeometry& geometry = {});

/// Where a label seen in one view must appear in another: moved so that the centre of its edge
/// AD is at `edge_now`, and scaled about it by `scale` (its depth then over its depth now).
/// @throws InputError for a scale that is not positive and finite.
vision::LabelQuad predict_label(const vision::LabelQuad& seen, const cv::Point2d& edge_now, double scale);

/// How far (px) from where the arm's motion and the books' plane put a label, in a view taken
/// with the arm still, a quad may be and still be that label: a tenth of its height, 4 px at
/// least (a neighbour's edge is a book's width away).
double start_match_bound(const vision::LabelQuad& predicted);

/// The target's label in the view where the approach starts.
struct StartTarget {
  vision::LabelQuad quad;  ///< the view's quad for it, or its prediction where none is near
  bool seen = false;       ///< the view's segmentation had a quad near the prediction
  double miss = 0.0;       ///< px from the prediction to that quad's edge, when seen
};

/// Finds, in `labels` (the segmentation of a view taken with the arm still), the label seen
/// earlier as `seen`, whose edge's centre the books' plane and the arm's motion put at
/// `edge_now` (px) in this view, `depth_then` and `depth_now` (m) from the camera: the quad
/// nearest the prediction within `start_match_bound`, else the prediction itself.
/// @throws InputError for depths that are not positive and finite.
StartTarget find_label_at_start(const std::vector<vision::LabelQuad>& labels, const vision::LabelQuad& seen,
                                const cv::Point2d& edge_now, double depth_then, double depth_now);

/// The target among `labels` (one frame's segmentation): the one whose edge AD is nearest to
/// `previous`'s, when it is within a quarter of the label's height (8 px at least) and about as
/// tall. `max_distance` (px), when given, replaces the quarter of the height: where the camera
/// has not moved since `previous` was predicted, the label is much nearer to it than that.
/// Exposed for tests. @throws InputError for a negative `max_distance`.
std::optional<std::size_t> follow_label(const std::vector<vision::LabelQuad>& labels, const vision::LabelQuad& previous,
                                        std::optional<double> max_distance = std::nullopt);

/// The approach's drift, kept as a feed-forward once the label leaves the view: the lateral
/// servo's speed per speed toward the books, smoothed over the cycles that move toward them.
/// Cycles where the tool turns to a lean are left out: the servo's speed then corrects the
/// turn's sideways swing, no drift of the approach. Inside the control cycle: a sample that is
/// not finite is left out, nothing throws.
class ApproachDrift {
 public:
  /// `smoothing`: the share of each new sample, per cycle (0.02 at 500 Hz: 0.1 s)
  explicit ApproachDrift(double smoothing = 0.02) : smoothing_(smoothing) {}
  /// One cycle's lateral and forward speeds (m/s, task x and z), and whether the tool turns.
  void observe(double lateral_speed, double forward_speed, bool turning);
  double per_forward() const { return per_forward_; }
  /// Below this speed toward the books (m/s) a cycle says nothing of the drift.
  static constexpr double kMinForwardSpeed = 0.005;

 private:
  double smoothing_;
  double per_forward_ = 0.0;
};

/// Whether a label seen `label_width` wide (m, on the books' plane) is wider than its spine,
/// seen `seen_width` wide, allows (`margin` m more): it then takes in a neighbour's label or
/// spine. Exposed for tests.
bool wider_than_book(double label_width, double seen_width, double margin);

/// The lean of the book that carries `label` (rad, positive with its top to the right): the
/// direction of its edge AD on the books' `plane` (both in the left optical frame, intrinsics
/// `k`), turned into the task frame by `task_R_camera`. On the plane, not in the image: the
/// pitched camera's perspective slants the image of a vertical edge by its distance from the
/// image's centre. nullopt when a corner's ray misses the plane.
std::optional<double> label_lean(const vision::LabelQuad& label, const vision::PlaneEstimate& plane,
                                 const Eigen::Matrix3d& k, const Eigen::Matrix3d& task_R_camera);

/// The tool's roll about the task's z (rad): the angle of its x axis in the task's x-y plane.
/// The roll servo turns the tool about the task's z, and levelling turns it about its own x,
/// so that axis stays in that plane.
double tool_roll(const Eigen::Matrix3d& task_R_tcp);

/// The tool's axis below the task's z (rad), about its own x: below level for a pitched tool,
/// however it is rolled.
double tool_pitch(const Eigen::Matrix3d& task_R_tcp);

/// How far (rad) the books' horizontal is turned in the image of a camera whose orientation in
/// the task frame is `task_R_camera`: the angle of the task's x axis at the image's centre
/// (positive when it runs down to the right).
double image_roll(const Eigen::Matrix3d& task_R_camera);

/// The labels of `frame` (see vision::segment_labels) from a camera that rolls with the tool by
/// `roll` (rad, image_roll), in `frame`'s pixels. The segmentation seeds labels along the
/// lightest row of each band of rows, so a row of labels slanted across the image loses those
/// its band's row misses (at 7.5 degrees the labels right of the centre stood 50-80 px above
/// the left ones' row): the frame is turned level about the principal point (intrinsics `k`)
/// first, and the corners turned back. Within 0.3 degrees of level it is segmented as it is.
std::vector<vision::LabelQuad> segment_level_labels(const cv::Mat& frame, double roll, const Eigen::Matrix3d& k);

/// Centre of the edge AD (eq. 14's E), pixels.
cv::Point2d edge_centre(const vision::LabelQuad& label);

}  // namespace librarian::controllers

#pragma once
/// @file
/// Where the robot stands and how it holds the arm to read and grasp a book at any shelf's
/// height: the reading view's tilt, the approach's tool pitch and the base's standoff, chosen
/// by inverse kinematics over the poses that bound the grasp's workspace. Kinematics only:
/// neither the bookcase's boards nor the books are checked for collision.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "librarian/common/units.h"
#include "librarian/controllers/grasp_episode.h"
#include "librarian/kinematics/arm_model.h"

namespace librarian::tasks {

/// How reaches are planned. Angles are tried in the order given, the first that works wins.
struct ReachOptions {
  /// rad, the reading view's camera turned about its x from level (+ looks up). Each in
  /// [-pi/3, pi/3].
  std::vector<double> view_tilts = {0.0,
                                    units::radians(-15.0),
                                    units::radians(15.0),
                                    units::radians(-30.0),
                                    units::radians(30.0),
                                    units::radians(-45.0)};
  /// rad, the approach's start pitch (controllers::ApproachGeometry::pitch). Each in
  /// (0, pi/3]; the nails go level before they touch, whatever the start. How much pitch
  /// keeps the label in the camera's view depends on the height (max_label_angle): the
  /// middle shelves' 30 degrees is too much for the top shelf's reach, 10 too little lower.
  std::vector<double> approach_pitches = {units::radians(30.0), units::radians(15.0), units::radians(45.0),
                                          units::radians(10.0)};
  /// m, the long nail's tip above the centre of the label's left edge
  /// (controllers::ApproachGeometry::tip_above_label): where up the spine the nails go in.
  /// Tried in this order, each with every pitch; a height that would put the nails' top
  /// within top_clearance of the book's top is skipped. The last, level with the label, is
  /// for the top shelf, where 1 cm more is beyond the arm. Each in [-0.05, 0.3].
  std::vector<double> tip_heights = {0.01, 0.05, 0.09, 0.0};
  /// m, the nails' top kept under the book's top (its catalog height, less label_above_bottom). >= 0.
  double top_clearance = 0.03;
  /// m, the label's edge centre above the book's bottom that tip heights are bounded with:
  /// labels sit near the bottom of the spine. >= 0.
  double label_above_bottom = 0.05;
  /// m, the long nail's tip from the spines at the approach's start
  /// (controllers::ApproachGeometry::start_gap). Tried in this order, each with every tip
  /// height, tilt and pitch: from farther, the label is seen nearer the camera's axis while
  /// the servo converges (the top shelf's). Each in [0.1, 0.5].
  std::vector<double> start_gaps = {0.24, 0.31};
  /// rad: from the approach's start until the tip is servo_travel nearer the spines, the label's
  /// edge must be seen within this angle of the left camera's axis vertically, or the
  /// visual servo has too little to follow: the camera's vertical half field of view (12.2
  /// degrees on the librarian's) less a margin. In (0, pi/4].
  double max_label_angle = units::radians(10.0);
  /// m, how far the reach goes with the label in view: its first 7 cm, about 0.9 s at the
  /// servo's 8 cm/s. > 0.
  double servo_travel = 0.07;
  /// m, the long nail's tip from the spines where the path checked turns the tool level: the
  /// grasp stays pitched while the servo sees the label and levels once it does not, about
  /// 11 cm from the spines with the middle shelves' approach. >= 0.
  double level_gap = 0.10;
  /// m, the arm's mount behind the approach's tcp, horizontally, that a stand prefers. In
  /// [min_standoff, max_standoff].
  double standoff = 0.72;
  /// m, the nearest stand chosen (the margin's check may try one nearer). > 0.
  double min_standoff = 0.16;
  double max_standoff = 1.00;   ///< m, the farthest stand tried. > min_standoff.
  double standoff_step = 0.04;  ///< m, between the stands tried. In (0, 0.1].
  /// m, reachable stands needed on either side of the one chosen, for the base's arrival
  /// error. In [0, 0.2].
  double margin = 0.04;
  /// m, the camera's distance to the label in the reading view (d in paper 001, Figure 9). > 0.
  double reading_distance = 0.30;
  /// m, how deep the long nail's tip goes into the books, level: the wedge and the regrasp. >= 0.
  double insertion_depth = 0.06;
  /// m, the long nail's tip out of the spines at the end of the pull-out, level. >= 0.
  double pull_out = 0.28;
  /// m, the arm's mount ahead of the base's centre (models/librarian_robot.xml).
  double mount_forward = 0.12;
  /// m, the base's radius, and the least room between its front and the spines at a stand
  /// (the margin's stands too: room for the base's arrival error). Both >= 0.
  double base_radius = 0.30;
  double base_clearance = 0.05;
  /// IK's restarts from random postures (kinematics::IkOptions::restarts) for the poses only
  /// checked, not moved to: more finds more stands, slower where none is. In [0, 50].
  int check_restarts = 3;
};

/// An approach the arm reaches from where it stands.
struct ApproachReach {
  double pitch = 0.0;            ///< rad, the start's tool pitch
  double tip_above_label = 0.0;  ///< m, the long nail's tip above the label's edge centre
  double start_gap = 0.0;        ///< m, the long nail's tip from the spines at the start
  Eigen::VectorXd start;         ///< rad, the posture at the approach's start
};

/// The approach for the label whose left edge's centre is at `edge` (arm base frame), on
/// books whose task frame has the axes `task_axes` (controllers::books_task_frame), opened
/// `width`, on a book `book_height` (m) tall when the catalog says (when not, only the first
/// tip height is tried): the first start gap, tip height and pitch (options.start_gaps, then
/// tip_heights, then approach_pitches) from which the arm reaches the start (from `q_now`,
/// pulled toward it) with the label in the camera's view, and the path on: pitched to
/// level_gap, levelled, the nails at the spines, at the insertion's depth, and the book pulled
/// out. nullopt when none does: the book is out of reach from this stand, or too short for
/// every tip height the arm reaches. `geometry` gives the rest of the approach (its pitch, tip
/// height and start gap are the ones tried). @throws InputError for options out of range, or
/// an edge, width or height that is not finite and positive.
std::optional<ApproachReach> plan_approach_reach(const kinematics::ArmModel& arm, const Eigen::Matrix3d& task_axes,
                                                 const Eigen::Vector3d& edge, double width,
                                                 const Eigen::VectorXd& q_now, std::optional<double> book_height,
                                                 const ReachOptions& options = {},
                                                 const controllers::ApproachGeometry& geometry = {});

/// Where the base stands to read and grasp a label at one height.
struct ShelfStand {
  double view_tilt = 0.0;        ///< rad, the reading view's tilt (+ looks up)
  double approach_pitch = 0.0;   ///< rad, the approach's start pitch
  double tip_above_label = 0.0;  ///< m, the approach's tip height above the label's edge centre
  double start_gap = 0.0;        ///< m, the approach's start: the long nail's tip from the spines
  double standoff = 0.0;         ///< m, the arm's mount behind the approach's tcp, horizontally
  bool with_margin = false;      ///< the stands options.margin nearer and farther reach too
  Eigen::VectorXd reading;       ///< rad, the reading view's posture
};

/// The stand for a label whose left edge's centre is `label_height` (m) above the floor, on
/// books square to the base's x axis, `book_height` (m) tall when known (as
/// plan_approach_reach): the first start gap, tip height, view tilt and approach pitch (in
/// the options' order) that have a stand with the margin, at the standoff nearest
/// options.standoff that leaves the base its clearance; where none has the margin, the first
/// that reaches at all, without it. nullopt when no stand reaches: the height is out of this
/// arm's reach (or the book too short for the tip heights that reach it). `label_width` (m)
/// centres the view on the label. @throws InputError for options out of range or a height
/// that is not finite.
std::optional<ShelfStand> plan_shelf_stand(const kinematics::ArmModel& arm, double label_height, double label_width,
                                           std::optional<double> book_height, const ReachOptions& options = {});

/// `options` with the stand's own start gap, tip height and approach pitch tried first (the
/// rest after, in their order): the way the stand was chosen with a margin for the base's
/// arrival, so that the approach keeps it where it still reaches. @throws InputError for
/// options out of range.
ReachOptions preferring(const ReachOptions& options, const ShelfStand& stand);

/// The reading view's camera pose for a stand: `label_centre` seen from reading_distance along
/// `task_axes`' z, tilted by `view_tilt` about its x. Both in one frame, returned in it.
Eigen::Isometry3d reading_camera_pose(const Eigen::Matrix3d& task_axes, const Eigen::Vector3d& label_centre,
                                      double view_tilt, double reading_distance);

/// @throws InputError naming the first field of `options` out of range.
void check_reach_options(const ReachOptions& options);

}  // namespace librarian::tasks

#pragma once
/// @file
/// The grasp of one book as a state machine (paper 001, section 5): reach under the hybrid
/// force/vision law, insert the long left nail, then the right one while opening, close,
/// extract a little, regrasp with the pads, pull the book out and hold it.
///
/// It sees the world as a real controller does: the contact wrench, the tool's position and
/// the gripper's width, all in the task frame, plus the visual servo's output. It commands a
/// task-frame twist and the gripper. Nothing here knows about the robot or the simulator.

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "librarian/controllers/grasp_parameters.h"
#include "librarian/controllers/hybrid_control.h"
#include "librarian/hal/gripper.h"

namespace librarian::controllers {

/// The steps of Figure 12.
enum class GraspPhase {
  reach,        ///< hybrid law: vision laterally, force toward the books (a)
  left_nail,    ///< follow the spine to the left until the long nail drops into the gap (b, c)
  right_nail,   ///< push on; open while the right nail is blocked (d, e)
  close,        ///< squeeze the book between the nails
  extract,      ///< pull it part way out (f)
  release,      ///< open a little (g)
  regrasp,      ///< advance so the pads reach the part that sticks out (h)
  grip,         ///< squeeze with the pads
  pull_out,     ///< lift a few millimetres and draw the book clear of the shelf (i)
  hold,         ///< stay still with the book
  retreat,      ///< after an abort: open and back away
  done,
  failed
};

const char* to_string(GraspPhase phase);

/// What the controller knows this cycle, in the task frame (x along the books to the right,
/// y down, z into the shelf, fixed when the grasp starts).
struct GraspInputs {
  double time = 0.0;                                   ///< s
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< tcp (m)
  Eigen::Vector3d force = Eigen::Vector3d::Zero();     ///< on the tool, contact only (N)
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();    ///< N m
  double gripper_width = 0.0;                          ///< m
  double gripper_speed = 0.0;                          ///< m/s
  /// The visual servo's twist (task frame), when the target's feature is tracked this cycle.
  std::optional<Twist> vision;
  /// The visual servo has converged (its error stayed small).
  bool vision_converged = false;
  /// No frame has had the target's label yet: the reach waits, still, so that the label stays
  /// where the set-up predicted it.
  bool awaiting_target = false;
  /// After the label left the view: the lateral speed per forward speed the servo last
  /// needed (the approach direction's error), kept as a feed-forward.
  std::optional<double> drift_per_forward;
  /// Tool axis below the task's z (rad, about the tool's own x: see tool_pitch).
  double pitch = 0.0;
  /// The tool's roll about the task's z (rad, positive turns its x toward the task's y, as
  /// for a book leaning right: see tool_roll).
  double roll = 0.0;
  /// Expected distance from the long nail's leading point to the spines (m, from the books'
  /// plane), when known.
  std::optional<double> distance_to_books;
};

/// What to do this cycle.
struct GraspOutput {
  Twist twist = Twist::Zero();  ///< tcp, task frame
  /// 1 on the force-controlled directions: the caller follows the twist there as it is. On
  /// the others it tracks the pose the twist integrates to (so a direction the grasp leaves
  /// at zero is held where it is).
  Eigen::Matrix<double, 6, 1> compliant = Eigen::Matrix<double, 6, 1>::Zero();
  std::optional<hal::GripperCommand> gripper;  ///< a new gripper command, when one is due
  bool wants_vision = false;    ///< the visual servo is still in the loop
};

/// A phase change, for logs and plots.
struct GraspEvent {
  double time = 0.0;
  GraspPhase phase = GraspPhase::reach;
  std::string note;
};

class BookGrasp {
 public:
  /// `recorded_width`: the book's thickness as the library records it, when known; the jaws
  /// then do not open, or close on, much more than that (a right gap narrower than the nail
  /// would otherwise send the right nail on to the next gap, round a neighbour).
  /// @throws InputError for parameters out of their ranges (see GraspParameters) or a
  /// recorded width that is not positive.
  /// `label_width`: the target label's width as seen (m). With the recorded width it bounds
  /// the left nail's slide: the label is on the spine, so the book's left side is at most
  /// their difference left of the label's edge; a longer slide has passed the gap and would go
  /// on round the neighbour.
  explicit BookGrasp(GraspParameters parameters = {}, std::optional<double> recorded_width = {},
                     std::optional<double> label_width = {});

  /// One control cycle. Never throws.
  GraspOutput step(const GraspInputs& inputs);
  /// Stops the grasp for `reason` (a safety check outside: joint limits, a device error):
  /// the gripper retreats, then the grasp ends as failed.
  void abort(const std::string& reason, double time);

  GraspPhase phase() const { return phase_; }
  bool finished() const { return phase_ == GraspPhase::done || phase_ == GraspPhase::failed; }
  bool succeeded() const { return phase_ == GraspPhase::done; }
  /// The grasp stopped on purpose because the book is beyond the gripper's limits.
  bool refused() const { return refused_; }
  /// Why it failed; empty otherwise.
  const std::string& failure() const { return failure_; }
  const std::vector<GraspEvent>& events() const { return events_; }
  /// Task z of the tcp at first contact, once made.
  std::optional<double> contact_depth() const { return contact_z_; }
  /// Time of first contact and of the book being gripped by the pads (for the s/cm figure).
  std::optional<double> contact_time() const { return contact_time_; }
  std::optional<double> gripped_time() const { return gripped_time_; }
  /// Time the pull-out drew the book clear of the shelf (the grasp's end; the hold after it is a check).
  std::optional<double> clear_time() const { return clear_time_; }
  /// Width held after the first close (m).
  double held_width() const { return held_width_; }
  const GraspParameters& parameters() const { return p_; }
  /// How far ahead of the tcp, along the task's z, the long nail's foremost point is.
  double nail_lead() const;
  /// The tool's turn toward level about the long nail's tip (zero once level), added to `twist`:
  /// about the tool's own x, so that a roll for a tilted book is kept.
  void level(const GraspInputs& in, Twist& twist) const;

 private:
  void enter(GraspPhase phase, double time, std::string note = {});
  void fail(const std::string& reason, double time);
  bool jaws_settled(const GraspInputs& in);
  // toward the tool along its axis, less what the phase knows is not contact ahead
  double push(const GraspInputs& in) const { return -in.force.z() - push_offset_; }
  double toward_books(const GraspInputs& in, double speed, std::optional<double> expected_contact = {});
  // the speed along the task's z, changed by at most `acceleration` per second (only its rise
  // unless both_ways); every phase's z speed passes here, so the bound holds across phases
  double limit_z_speed(const GraspInputs& in, double v, double acceleration, bool both_ways);
  GraspOutput reach(const GraspInputs& in);
  GraspOutput left_nail(const GraspInputs& in);
  GraspOutput wedge_left_nail(const GraspInputs& in);
  // from a neighbour standing back from the book, back to the book's side, then the wedge
  GraspOutput return_left_nail(const GraspInputs& in);
  // the wedge's push (rising from the approach's force) and its checks, for either nail: it has
  // parted the books once wedge_depth past entry_z. A timeout is the caller's to report
  // (fail_unparted), as the right nail beside a recessed neighbour may still grip the book
  enum class WedgeStatus { going, timed_out, failed };
  WedgeStatus wedge(const GraspInputs& in, double start, double entry_z, const std::string& side, GraspOutput& out);
  double wedge_push(const GraspInputs& in, double start) const;  // N, the push a wedge begun at `start` holds
  void fail_unparted(const GraspInputs& in, double start, const std::string& side);
  // where a recessed right neighbour does not part: the push eases, then the nails close on
  // the strip of the book's side it leaves bare, if deep enough
  void ease_onto_bare_strip(const GraspInputs& in, GraspOutput& out);
  // the speed toward the books that holds a push of `force` (the force law, at most `speed`)
  double press(const GraspInputs& in, double force, double speed);
  double press_in_gap(const GraspInputs& in);
  GraspOutput right_nail(const GraspInputs& in);
  // the jaws' opening toward the recorded width before the right nail touches; returns the
  // tool's sideways speed that keeps the left nail where it is
  double pre_open(const GraspInputs& in, GraspOutput& out);
  static double left_nail_x(const GraspInputs& in);
  bool right_side_known() const;
  // the jaws are more than drop_zone short of the book's right side (false when not known)
  bool short_of_right_side(const GraspInputs& in) const;
  /// The jaws' opening that puts the right nail at the book's right side.
  double right_side_width(const GraspInputs& in) const;
  void start_left_wedge(const GraspInputs& in, std::string note);
  void start_right_wedge(const GraspInputs& in, std::string note);
  GraspOutput wedge_right_nail(const GraspInputs& in, double right_contact_z);
  GraspOutput squeeze(const GraspInputs& in, GraspPhase next);
  GraspOutput move_to_depth(const GraspInputs& in, double target_z, double speed, double acceleration, GraspPhase next);
  GraspOutput release(const GraspInputs& in);
  GraspOutput pull_out(const GraspInputs& in);
  GraspOutput retreat(const GraspInputs& in);

  GraspParameters p_;
  std::optional<double> recorded_width_;
  double max_slide_ = 0.0;  // the slide's bound for this book
  double fast_slide_ = 0.0; // the slide goes at slide_speed this far, then at seam_slide_speed
  bool side_expected_ = false;  // the recorded and label widths say where the left side is
  std::optional<double> flush_seam_x_;  // tcp x at the slow slide's first dip, where no recess followed
  GraspPhase phase_ = GraspPhase::reach;
  double phase_start_ = 0.0;
  bool phase_fresh_ = true;  // the first cycle of a phase issues its gripper command
  std::vector<GraspEvent> events_;
  std::string failure_;
  std::optional<double> contact_z_;
  std::optional<double> contact_time_;
  std::optional<double> gripped_time_;
  std::optional<double> clear_time_;
  Eigen::Vector3d phase_entry_position_ = Eigen::Vector3d::Zero();
  double slide_start_x_ = 0.0;
  bool opening_ = false;
  bool pre_opening_ = false;  // the jaws open toward the recorded width before the right nail touches
  double settled_since_ = -1.0;
  double held_width_ = 0.0;
  double grasp_z_ = 0.0;
  bool lifted_ = false;
  bool refused_ = false;
  double contact_pitch_ = 0.0;
  double contact_roll_ = 0.0;  // the tool's roll when the reach ended: the book's lean
  bool leaning() const { return std::abs(contact_roll_) > p_.right_nail.leaning_roll; }
  int touching_cycles_ = 0;
  double forward_speed_ = 0.0;  // the last speed toward the books toward_books gave
  double forward_time_ = 0.0;
  std::optional<double> blocked_z_;  // deepest tcp z at which a nail was last blocked
  std::optional<double> wedge_start_;  // time the left nail was caught in a seam
  double wedge_z_ = 0.0;               // tcp z then
  bool wedged_in_ = false;             // the wedge has parted the books
  // the inserted left nail's drag, measured before the right nail can touch (its push is not
  // the right nail's)
  double push_offset_ = 0.0;
  std::optional<double> left_drop_z_;  // tcp z where the sliding left nail's push last fell
  double left_drop_x_ = 0.0;           // tcp x then
  // the left nail's x (its inner face, as the jaws' opening puts it) where it found the book's
  // left side: its drop off the spine's edge, or the seam it wedged in
  std::optional<double> left_side_x_;
  bool left_returning_ = false;        // the left nail goes back from a neighbour to the book's side
  // it went back once and found no side there (from a recessed neighbour, or to a flush
  // seam): it does not go back again, by either way
  bool left_returned_ = false;
  bool flush_returning_ = false;       // the way back is to a flush seam, from the slide's bound
  std::optional<double> dropped_z_;           // tcp z where the right nail last dropped off a spine
  std::optional<double> right_wedge_start_;   // time the right nail began to wedge
  double opening_speed_ = 0.0;
  // m: the jaws, closing back to the book's side, that stop this far short of their target
  // stopped on it (and not on nothing)
  static constexpr double kSideStopMargin = 0.001;
  // m: the opening the jaws closed toward from a neighbour standing back from the book
  double right_return_target_ = 0.0;
  // they stopped on the book's side on the way (set only by that return: the bare-strip grip
  // is for a right wedge that began at a recessed neighbour)
  bool right_side_met_ = false;
  bool easing_ = false;               // the wedge's push eases before the nails grip the bare strip
  bool returning_ = false;  // the right nail goes back from a neighbour to the book's side
  double drag_sum_ = 0.0;
  int drag_cycles_ = 0;
};

}  // namespace librarian::controllers

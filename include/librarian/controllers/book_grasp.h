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
#include <cmath>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "librarian/controllers/grasp_failure.h"
#include "librarian/controllers/grasp_parameters.h"
#include "librarian/controllers/hybrid_control.h"
#include "librarian/hal/gripper.h"

namespace librarian::controllers {

/// The steps of Figure 12.
enum class GraspPhase {
  reach,       ///< hybrid law: vision laterally, force toward the books (a)
  left_nail,   ///< follow the spine to the left until the long nail drops into the gap (b, c)
  right_nail,  ///< push on; open while the right nail is blocked (d, e)
  close,       ///< squeeze the book between the nails
  extract,     ///< pull it part way out (f)
  release,     ///< open a little (g)
  regrasp,     ///< advance so the pads reach the part that sticks out (h)
  grip,        ///< squeeze with the pads
  pull_out,    ///< lift a few millimetres and draw the book clear of the shelf (i)
  hold,        ///< stay still with the book
  put_back,    ///< weighed too heavy: the book back in, down and pushed home, then the retreat
  retreat,     ///< after an abort: open and back away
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
  bool wants_vision = false;                   ///< the visual servo is still in the loop
};

/// A phase change, for logs and plots.
struct GraspEvent {
  double time = 0.0;
  GraspPhase phase = GraspPhase::reach;
  std::string note;
};

/// The steps within BookGrasp's phases, each with what it needs (what outlives a step is
/// BookGrasp's own).
namespace grasp_steps {

/// Left nail: follows the spine to the left, until the nail drops into the gap or is caught
/// in a seam.
struct LeftSlide {
  std::optional<double> drop_z;        ///< tcp z where the sliding nail's push last fell
  double drop_x = 0.0;                 ///< tcp x then
  std::optional<double> flush_seam_x;  ///< tcp x at the slow slide's first dip, where no recess followed
  bool after_return = false;           ///< a return found no side: the nail does not go back again
};
/// Left nail: from a neighbour standing back from the book, back right to where the push fell.
struct LeftReturnToSide {
  double drop_x = 0.0;  ///< tcp x
};
/// Left nail: from the slide's bound, back right to its first dip, a seam beside a flush
/// neighbour.
struct LeftReturnToFlushSeam {
  double seam_x = 0.0;  ///< tcp x
};
/// Either nail at a seam narrower than it: the push rises until the books part.
struct Wedge {
  double start = 0.0;     ///< s, when the nail was caught
  double caught_z = 0.0;  ///< tcp z then
  bool parted = false;    ///< the books have parted
};
using LeftNailStep = std::variant<LeftSlide, LeftReturnToSide, LeftReturnToFlushSeam, Wedge>;

/// Right nail: on toward the spine (the jaws may be pre-opening), or on past its edge after a
/// drop.
struct RightApproach {};
/// Right nail: blocked on the spine, the jaws open.
struct RightOpening {
  double speed = 0.0;  ///< m/s, the opening's
};
/// Right nail: on a neighbour standing back from the book, the jaws close back onto the
/// book's side.
struct RightReturnToSide {
  double start = 0.0;         ///< s
  double target_width = 0.0;  ///< m, the opening the jaws were sent to
};
/// Right nail: the wedge.
struct RightWedge {
  Wedge wedge;
  /// Begun after jaws that stopped on the book's side on their way back from a recessed
  /// neighbour: should it not part, the nails may grip the strip of side left bare.
  bool side_met = false;
};
/// Right nail: the unparted wedge's push eases off the recessed neighbour before the nails
/// grip the strip of side it leaves bare.
struct RightEase {};
using RightNailStep = std::variant<RightApproach, RightOpening, RightReturnToSide, RightWedge, RightEase>;

/// Pull-out: the lift, then the draw out of the shelf.
enum class PullOutStep { lift, draw };
/// Put-back: the draw backwards, the book lowered onto the board, then pushed back in.
enum class PutBackStep { back_in, lower, push };

}  // namespace grasp_steps

/// The state machine. Its phase changes only through enter(), which logs the change as a
/// GraspEvent; within the nails' phases and the pull-out the step is explicit
/// (grasp_steps), each phase's steps changing in that phase's own functions. A failure ends
/// any phase with its code and message, then the retreat.
class BookGrasp {
 public:
  /// `seen_width`: the spine's width as the camera saw it (m), when measured; the jaws
  /// then do not open, or close on, much more than that (a right gap narrower than the nail
  /// would otherwise send the right nail on to the next gap, round a neighbour).
  /// `label_width`: the target label's width as seen (m). With the seen width it bounds
  /// the left nail's slide: the label is on the spine, so the book's left side is at most
  /// their difference left of the label's edge; a longer slide has passed the gap and would go
  /// on round the neighbour.
  /// @throws InputError for parameters out of their ranges (see GraspParameters) or a
  /// seen or label width that is not positive, or an uncertainty outside [0, 10) mm.
  /// `seen_width_uncertainty` (m): how far the seen width may be off. The decisions the seen
  /// width bounds widen by it (the slide's length, where a drop off the right spine's edge
  /// may be, how far past the right side a blocked nail wedges); where the moves slow down
  /// does not (its zones are wider than the uncertainty already).
  explicit BookGrasp(GraspParameters parameters = {}, std::optional<double> seen_width = {},
                     std::optional<double> label_width = {}, double seen_width_uncertainty = 0.0);

  /// One control cycle. Never throws.
  GraspOutput step(const GraspInputs& inputs);
  /// Stops the grasp with `failure` and `reason` (a safety check outside: joint limits, a
  /// device error): the gripper retreats, then the grasp ends as failed; during the retreat
  /// it ends at once. The first failure's code and reason are the ones kept.
  void abort(GraspFailure failure, const std::string& reason, double time);

  GraspPhase phase() const { return phase_; }
  bool finished() const { return phase_ == GraspPhase::done || phase_ == GraspPhase::failed; }
  bool succeeded() const { return phase_ == GraspPhase::done; }
  /// The grasp stopped on purpose because the book is beyond the gripper's limits.
  bool refused() const { return is_refusal(failure_code_); }
  /// Why it failed, for people; empty otherwise.
  const std::string& failure() const { return failure_; }
  /// Why it failed, as a code; GraspFailure::none otherwise.
  GraspFailure failure_code() const { return failure_code_; }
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
  /// The step within the left and the right nail's phases, and the pull-out's.
  const grasp_steps::LeftNailStep& left_nail_step() const { return left_step_; }
  const grasp_steps::RightNailStep& right_nail_step() const { return right_step_; }
  grasp_steps::PullOutStep pull_out_step() const { return pull_out_step_; }
  /// kg, the book as weighed once lifted, when it has been.
  std::optional<double> weighed_mass() const { return weighed_mass_; }

 private:
  using LeftSlide = grasp_steps::LeftSlide;
  using LeftReturnToSide = grasp_steps::LeftReturnToSide;
  using LeftReturnToFlushSeam = grasp_steps::LeftReturnToFlushSeam;
  using Wedge = grasp_steps::Wedge;
  using RightApproach = grasp_steps::RightApproach;
  using RightOpening = grasp_steps::RightOpening;
  using RightReturnToSide = grasp_steps::RightReturnToSide;
  using RightWedge = grasp_steps::RightWedge;
  using RightEase = grasp_steps::RightEase;
  using PullOutStep = grasp_steps::PullOutStep;
  using PutBackStep = grasp_steps::PutBackStep;

  // what a wedge's cycle came to; a timeout is the caller's to report, as the right nail
  // beside a recessed neighbour may still grip the book
  enum class WedgeStatus { going, timed_out, failed };

  // phases and their bookkeeping
  void enter(GraspPhase phase, double time, std::string note = {});
  void fail(GraspFailure failure, const std::string& reason, double time);
  // the safety limits and the phase timeout; false once the grasp has ended
  bool check_limits(const GraspInputs& in);
  GraspOutput step_phase(const GraspInputs& in);
  bool jaws_settled(const GraspInputs& in);

  // the push and the speed toward the books
  // toward the tool along its axis, less what the phase knows is not contact ahead
  double push(const GraspInputs& in) const { return -in.force.z() - push_offset_; }
  double toward_books(const GraspInputs& in, double speed, std::optional<double> expected_contact = {});
  // the speed along the task's z, changed by at most `acceleration` per second (only its rise
  // unless both_ways); every phase's z speed passes here, so the bound holds across phases
  double limit_z_speed(const GraspInputs& in, double v, double acceleration, bool both_ways);
  // the speed toward the books that holds a push of `force` (the force law, at most `speed`)
  double press(const GraspInputs& in, double force, double speed);
  double press_in_gap(const GraspInputs& in);

  // the reach
  GraspOutput reach(const GraspInputs& in);
  double guarded_speed(const GraspInputs& in, double force_law_speed, bool far) const;

  // the left nail
  GraspOutput left_nail(const GraspInputs& in);
  GraspOutput slide_left_nail(const GraspInputs& in, LeftSlide& slide);
  // where the sliding nail's push falls and comes back; true when it came back on a neighbour
  // standing back from the book
  bool track_left_drop(const GraspInputs& in, LeftSlide& slide);
  void end_slide_step(const GraspInputs& in, LeftSlide& slide);
  GraspOutput return_left_nail(const GraspInputs& in, double target_x, bool to_flush_seam);
  void start_left_wedge(const GraspInputs& in, std::string note);
  GraspOutput wedge_left_nail(const GraspInputs& in, Wedge& wedging);

  // either nail's wedge: the push (rising from the force law's f*) and its checks; it has
  // parted the books once wedge.depth past entry_z
  WedgeStatus wedge(const GraspInputs& in, Wedge& wedging, double entry_z, const std::string& side, GraspOutput& out);
  double wedge_push(const GraspInputs& in, double start) const;  // N, the push a wedge begun at `start` holds
  void fail_unparted(const GraspInputs& in, double start, const std::string& side);

  // the right nail
  GraspOutput right_nail(const GraspInputs& in);
  // the left nail's drag, measured while the right nail is short of its spine
  void measure_left_drag(const GraspInputs& in, double right_contact_z);
  GraspOutput approach_right_nail(const GraspInputs& in, double right_contact_z);
  // the seam checks of the approach and the opening; true when the right nail starts to wedge
  bool start_right_wedge_if_held(const GraspInputs& in, bool blocked, GraspOutput& out);
  void start_right_wedge(const GraspInputs& in, std::string note);
  void open_or_drop(const GraspInputs& in, bool blocked, double speed, GraspOutput& out);
  void end_right_step(const GraspInputs& in, GraspOutput& out);
  // the jaws' opening toward the seen width before the right nail touches; returns the
  // tool's sideways speed that keeps the left nail where it is
  double pre_open(const GraspInputs& in, GraspOutput& out);
  GraspOutput wedge_right_nail(const GraspInputs& in, double right_contact_z);
  void return_right_nail(const GraspInputs& in, RightReturnToSide back, GraspOutput& out);
  // where a recessed right neighbour does not part: the push eases, then the nails close on
  // the strip of the book's side it leaves bare, if deep enough
  void ease_onto_bare_strip(const GraspInputs& in, GraspOutput& out);
  bool opening() const { return std::holds_alternative<RightOpening>(right_step_); }
  static double left_nail_x(const GraspInputs& in);
  bool right_side_known() const;
  // the jaws are more than drop_zone short of the book's right side (false when not known)
  bool short_of_right_side(const GraspInputs& in) const;
  // the jaws' opening that puts the right nail at the book's right side
  double right_side_width(const GraspInputs& in) const;
  bool leaning() const { return std::abs(contact_roll_) > p_.right_nail.leaning_roll; }

  // the extraction
  GraspOutput squeeze(const GraspInputs& in, GraspPhase next);
  GraspOutput move_to_depth(const GraspInputs& in, double target_z, double speed, double acceleration, GraspPhase next);
  GraspOutput release(const GraspInputs& in);
  GraspOutput regrasp(const GraspInputs& in);
  GraspOutput pull_out(const GraspInputs& in);
  GraspOutput hold(const GraspInputs& in);
  GraspOutput put_back(const GraspInputs& in);
  // `weight`: in kg, as the reason gives it
  void start_put_back(const GraspInputs& in, const std::string& weight);
  GraspOutput retreat(const GraspInputs& in);

  GraspParameters p_;

  // the book, as the library and the view know it
  std::optional<double> seen_width_;
  double width_uncertainty_ = 0.0;  // m the seen width may be off
  double max_slide_ = 0.0;          // the slide's bound for this book
  double fast_slide_ = 0.0;         // the slide goes at slide.speed this far, then at slide.seam_speed
  bool side_expected_ = false;      // the seen and label widths say where the left side is

  // the phase
  GraspPhase phase_ = GraspPhase::reach;
  double phase_start_ = 0.0;
  bool phase_fresh_ = true;  // the first cycle of a phase issues its gripper command
  Eigen::Vector3d phase_entry_position_ = Eigen::Vector3d::Zero();
  double settled_since_ = -1.0;
  int touching_cycles_ = 0;
  // the inserted left nail's drag, measured before the right nail can touch (its push is not
  // the right nail's)
  double push_offset_ = 0.0;

  // the steps within the phases
  grasp_steps::LeftNailStep left_step_;
  grasp_steps::RightNailStep right_step_;
  PullOutStep pull_out_step_ = PullOutStep::lift;
  PutBackStep put_back_step_ = PutBackStep::back_in;

  // the push toward the books
  std::optional<double> blocked_z_;  // deepest tcp z at which a nail was last blocked
  double forward_speed_ = 0.0;       // the last speed toward the books commanded
  double forward_time_ = 0.0;        // s, when

  // facts that outlive a step
  double contact_pitch_ = 0.0;
  double contact_roll_ = 0.0;   // the tool's roll when the reach ended: the book's lean
  double slide_start_x_ = 0.0;  // tcp x where the left nail's slide started
  // the left nail's x (its inner face, as the jaws' opening puts it) where it found the book's
  // left side: its drop off the spine's edge, or the seam it wedged in
  std::optional<double> left_side_x_;
  std::optional<double> right_drop_z_;  // tcp z where the right nail last dropped off a spine
  bool pre_opened_ = false;             // the jaws were sent toward the seen width before the right nail touched
  double drag_sum_ = 0.0;               // the left nail's drag (N), summed over drag_cycles_
  int drag_cycles_ = 0;
  // m: the jaws, closing back to the book's side, that stop this far short of their target
  // stopped on it (and not on nothing)
  static constexpr double kSideStopMargin = 0.001;

  // the weighing and the put-back
  double max_book_mass_ = 0.0;  // kg, grasp_limits' heaviest book
  double weight_sum_ = 0.0;     // N down, summed over weight_cycles_
  int weight_cycles_ = 0;
  std::optional<double> weighed_mass_;
  double drawn_ = 0.0;                                        // m the first pull drew the book out
  Eigen::Vector3d pull_out_start_ = Eigen::Vector3d::Zero();  // tcp where the lift started
  double push_start_z_ = 0.0;                                 // tcp z where the put-back's push started
  std::string put_back_reason_;

  // the outcome
  std::vector<GraspEvent> events_;
  std::string failure_;
  GraspFailure failure_code_ = GraspFailure::none;
  std::optional<double> contact_z_;
  std::optional<double> contact_time_;
  std::optional<double> gripped_time_;
  std::optional<double> clear_time_;
  double held_width_ = 0.0;
  double grasp_z_ = 0.0;  // tcp z when the nails held the book
};

}  // namespace librarian::controllers

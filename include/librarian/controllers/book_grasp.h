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

/// Geometry of the gripper the grasp needs (see docs/robot.md).
struct GripperGeometry {
  double left_nail_lead = 0.025;  ///< m, the left nail's tip ahead of the tcp (the right nail's tip)
  double pad_setback = 0.030;     ///< m, the pads' front ends behind the tcp
  /// m: spring-steel plates 0.3 mm thick, so that they enter the generator's narrowest free
  /// gaps (0.5 mm), with a wedge tip that parts pressed books (see docs/grasp.md)
  double nail_thickness = 0.0003;
  double nail_half_height = 0.015; ///< m, the nails and pads reach this far above and below the tool axis
  double max_width = 0.1;         ///< m, widest opening
};

/// Tuning of the grasp; the defaults are the benchmark's.
struct GraspParameters {
  GripperGeometry gripper;
  /// rad/s^2: once vision is done the tool turns level about the long nail's tip, braking at
  /// this to stop level (a proportional law's tail took 0.6 s over the last 10 degrees)
  double level_deceleration = 2.0;
  double level_tolerance = 0.03;  ///< rad: the nails count as level within this
  double level_rate = 1.0;        ///< rad/s at most, so the turn's inertia does not read as contact
  int contact_cycles = 5;         ///< the push must last this many cycles to count as contact
  double free_speed = 0.25;       ///< m/s, toward the books while they are known to be far
  double servo_speed = 0.08;      ///< m/s, the same while the visual servo has not converged
  /// m: nearer than this to the books' plane, the force law's speed. Spines stand up to 3 mm
  /// off their neighbours' and the plane is within 1.5 mm: a book proud of the plane is met at
  /// no more than about 3 cm/s
  double slow_down_distance = 0.006;
  /// m/s^2: the guarded move brakes at this down to the force law's speed at slow_down_distance
  double reach_deceleration = 1.0;
  /// N: the nails, sliding back beside the book, met something (a neighbour that closed the
  /// gap): the regrasp stops advancing before it pushes that book into the shelf
  double regrasp_force = 0.8;
  /// m, how far the long nail's tip goes back into the row, beside the book, in the regrasp
  double regrasp_reentry = 0.04;
  /// f* 0.8 N, under the sliding friction of the lightest books; 2 mm/s per N (at 5 the push
  /// on a stiff spine bounced between 0 and 8 N); 2 cm/s until contact.
  ForceLawParameters approach{0.8, 0.002, 0.02};
  /// m/s^2: the force law's speed toward the books rises no faster than this (it may drop
  /// at once)
  double forward_acceleration = 0.2;
  /// m/s^2, the extraction's starts and stops: a 2 kg book at 1 m/s^2 pulls 2 N on the
  /// nails' grip (a jump to 10 cm/s pulled 18 N and slipped the nails)
  double move_acceleration = 1.0;
  /// m/s^2, the regrasp's: at 1 m/s^2 the tool's own inertia read as the pads meeting the
  /// book (regrasp_force) and stopped them 60 mm short
  double regrasp_acceleration = 0.5;
  /// m: within this of the depth where a spine was felt, or where one is expected, the tool
  /// moves slowly even when nothing pushes back
  double contact_zone = 0.003;
  double contact_zone_speed = 0.01;  ///< m/s at most there while nothing pushes back
  double contact_force = 0.35;   ///< N, push that counts as first contact
  double blocked_force = 0.45;   ///< N, push above which a nail is on a spine
  double free_force = 0.2;       ///< N, push below which nothing is ahead
  /// m/s, sideways search of the left gap on the book's own spine, short of where its side is
  /// expected (a 7 cm book's nail slides 15 mm there)
  double slide_speed = 0.04;
  /// m the slide may go beyond the book's recorded width less its label's: the nail starts
  /// 1 mm inside the label's edge and must pass the book's side by its own thickness,
  /// and the label's width as seen may be 1-2 mm off
  double slide_margin = 0.004;
  /// m, no left gap within this: the grasp fails (a wide book's 36 mm label may stand 26 mm
  /// from its left side)
  double max_slide = 0.035;
  /// N sideways while following the spine: the books move, not the nail. Below
  /// slide_speed / lateral_force_gain (5 N), where the admittance would stall the slide.
  double slide_force_limit = 3.0;
  /// m/s, the slide near where the book's side is expected (its recorded width less its
  /// label's, halved, from the label's edge): a 0.5 mm gap passes under the nail in 0.1 s, long
  /// enough for the push to fall and the nail to drop in; at slide_speed a 0.74 mm gap was
  /// passed in 25 ms
  double seam_slide_speed = 0.005;
  /// m before the expected side at which the slide slows to seam_slide_speed
  double seam_zone = 0.002;
  /// m: a dip in the push this near the slide's start is its bounce off the spine after the
  /// first contact, not a seam beside a flush neighbour (a narrow book's slide is all slow)
  double first_dip_skip = 0.0005;
  /// N sideways at which the slow slide's admittance stalls
  double seam_stall_force = 1.5;
  /// N sideways that stops the slide at a seam: a neighbour's side or corner holds the nail
  /// (a pressed run's 0.2 mm gap, or a neighbour standing proud of the book)
  double seam_caught_force = 1.0;
  /// m: a right nail still blocked with the jaws this far past the book's right side (its
  /// recorded width, plus how far the left nail now stands left of where it found the left
  /// side) is past the seam, pressing a neighbour that gives way sideways (one standing proud
  /// of the book): it wedges there rather than open on
  double past_side_margin = 0.001;
  /// The wedge: at a seam narrower than the nail, its wedge tip (two bevels, edge centred)
  /// parts the book from its neighbour. The push toward the books rises at wedge_force_rate
  /// up to wedge_force while the tool leans on the neighbour with wedge_lean_force; the nail
  /// is in once it is wedge_depth past where it was caught.
  double wedge_force = 6.0;        ///< N, the most the wedge pushes
  double wedge_force_rate = 4.0;   ///< N/s
  double wedge_lean_force = 0.5;   ///< N sideways, toward the neighbour
  double wedge_depth = 0.003;      ///< m, past the 2 mm bevel
  /// s: the books do not part, and the grasp stops; but for a right wedge that began at a
  /// neighbour standing back from the book, after jaws that stopped on the book's side: there
  /// the push eases off the neighbour and, with a strip of side at least min_bare_strip deep
  /// bare in front of it, the nails close on the book by that strip
  double wedge_timeout = 3.0;
  /// m: the least depth of the book's side, bare in front of a recessed right neighbour, that
  /// the nails grip the book by, measured once the push has eased (the nail's depth past its
  /// drop off the spine's edge). Pressed seed 2 `PQ548 .K1 1962` (2.6 mm) and default seed 3
  /// `PN236 .D2 D59 1957` (3.1 mm: the wedge pushed its neighbour back) come out by theirs.
  /// The nail's 2 mm bevel would lie on less than 2 mm.
  double min_bare_strip = 0.001;
  /// N: the wedge has parted the books once it is wedge_depth in and its push has fallen below
  /// this (between parted books the nail drags 0.1-0.7 N). A push that stays up while the nail
  /// goes on in is the book itself sliding back under the wedge: a light book on a slippery
  /// board went 40 mm into the shelf at 2.4 N, and the nails then closed on nothing
  double wedge_parted_push = 1.5;
  /// m past wedge_depth that a wedge may go in with its push still up before the grasp stops
  double wedge_give_way = 0.002;
  /// Once a nail is in its gap (wedge_depth past the contact depth) its sides drag on the
  /// books: the force law there holds gap_push_force, with a gain that reaches insert_speed
  /// when nothing drags. Under the 0.8 N of the approach's law a 0.6 N drag left the nail
  /// creeping at 0.4 mm/s.
  double gap_push_force = 3.0;     ///< N
  double gap_push_gain = 0.025;    ///< m/s per N
  double wedge_side_force_limit = 8.0;  ///< N sideways: the wedge moves more than two books
  /// N, the jaws' force while the right nail wedges: it leans the nail on the seam
  double wedge_grip_force = 1.0;
  /// m: a nail blocked this much deeper than where it dropped off the spine's edge is on a
  /// neighbour standing back from the book, past the seam. At 0.5 mm a neighbour 0.79 mm back
  /// was missed: the nail's bevel caught its corner 0.4 mm deeper, the slide went on along it
  /// and found no gap (narrow seed 3 `NA506.6 .Q9 1998`). At 0.3 mm it was missed again once
  /// the set-up stood square to the book: the bevel caught that corner 0.29 mm deeper
  double recess_step = 0.0002;
  double left_nail_depth = 0.02; ///< m past first contact: the left nail is in
  double both_nails_depth = 0.04;///< m past first contact: both nails are in
  /// m/s, opening while the right nail is blocked, until the jaws are right_seam_zone short
  /// of the recorded width; then at seam_slide_speed
  double open_speed = 0.04;
  /// m: while the right nail is still short of the spine the jaws open to the recorded width
  /// less this (at least right_seam_zone, so that all the opening against the spine is slow);
  /// a 7 cm book's opening took 1 s at open_speed. The right nail waits 3 mm short of the spine
  /// while the jaws still open faster than seam_slide_speed
  double pre_open_margin = 0.002;
  /// m: the right nail's edge is near the book's right side once the jaws are this short of
  /// its recorded width (the width is recorded to 0.5 mm, and the left nail stands at or left
  /// of the left side, never right of it); opened at open_speed there, the jaws' sweep along
  /// the spine read as a seam's hold
  double right_seam_zone = 0.002;
  /// m: the right nail's push falling with the jaws more than this short of the book's right
  /// side is no drop off the spine's edge (the width is recorded to 0.5 mm). Counted as one, a
  /// light touch 2 mm inside the side read as a neighbour standing back, and the nail wedged
  /// on the book's own spine (wide seed 2 `PQ548 .C419 1952`)
  double drop_zone = 0.001;
  /// m the jaws may open, or hold, beyond the book's recorded width: the left nail may stand
  /// off the book's side by up to its gap (5 mm at most), and the right nail must clear the spine
  double width_tolerance = 0.006;
  /// rad: a tool rolled more than this when the reach ends is on a leaning book (the roll
  /// servo leaves the tool upright for an upright one)
  double leaning_roll = 0.02;
  /// m: a leaning book's jaws open this far past its right side before the right nail reaches
  /// the spines (its gaps open up with the lean, 5 mm and more at the nails' height)
  double lean_clearance = 0.001;
  double lateral_force_gain = 0.004;  ///< m/s per N of lateral force (its minimisation)
  double insert_speed = 0.05;    ///< m/s, the force law's speed limit once a nail is in
  double grip_force = 35.0;      ///< N
  double close_speed = 0.04;     ///< m/s
  double empty_width = 0.003;    ///< m: closed narrower than this, nothing is held
  /// m, the extraction before the regrasp. The shallowest books (12 cm, spines 1 cm behind
  /// the board's edge) tip off the board beyond 70 mm; the pads (55 mm behind the long nail's
  /// tip) then reach 65 - 55 + regrasp_reentry = 30 mm of book
  double first_pull = 0.065;
  /// m, opening added for the regrasp: the nails clear the book's sides but stay in line with
  /// their gaps (at 2 mm a nail 1 mm off the book's side met the corner of a neighbour 2 mm
  /// away, and the pads held only 1 cm of the book)
  double release_clearance = 0.0003;
  double pull_speed = 0.15;      ///< m/s, the first pull (by the nails) and the regrasp
  double pull_out_speed = 0.60;  ///< m/s, drawing the book clear once the pads hold it
  /// m/s^2, its start and stop: the rubber pads hold 35 N, a 2 kg book pulls 4 N more at this.
  /// At 1 m/s^2 and 40 cm/s the pull-out took 1.2 s, and the heaviest wide books, held by
  /// their first few centimetres, turned more in the pads (31 degrees against 25)
  double pull_out_acceleration = 2.0;
  double lift = 0.005;           ///< m, raised before pulling out
  /// m/s, the lift's. At 5 cm/s the grasps took 0.14-0.25 s less, but the heaviest wide book
  /// (`LB730 .T354 1960 v.1`, 1.9 kg) turned 28 degrees in the pads, 3 more, near the 30 that
  /// fail
  double lift_speed = 0.02;
  double pull_out = 0.25;        ///< m: with the first pull, more than the deepest book (0.26 m)
  double hold_time = 0.5;        ///< s
  double retreat_distance = 0.08;///< m
  double settle_speed = 0.002;   ///< m/s: the jaws count as stopped below this
  double settle_time = 0.12;     ///< s
  double force_limit = 40.0;     ///< N, any |force| beyond aborts
  double torque_limit = 4.0;     ///< N m while in contact
  double carry_torque_limit = 10.0;  ///< N m once the book hangs on the tool (the sensor's 12 N m range, less a margin)
  /// N: a lifted book pulling down harder than this is refused: the grasp opens and backs
  /// away (the book drops the 5 mm it was lifted). The grip's friction capacity at a pad
  /// friction of 0.5 is 2 x 0.5 x 35 N = 35 N.
  double max_payload_force = 35.0;
  double phase_timeout = 12.0;   ///< s in any one phase
};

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
  /// @throws InputError for parameters that cannot work (non-positive speeds, depths out of
  /// order) or a recorded width that is not positive.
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
  bool leaning() const { return std::abs(contact_roll_) > p_.leaning_roll; }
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

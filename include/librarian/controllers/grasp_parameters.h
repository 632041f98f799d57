#pragma once
/// @file
/// The grasp's parameters, grouped by the phase that uses them. The defaults are the
/// benchmark's; why each has its value is in docs/grasp.md ("Why the parameters have their
/// values").
///
/// Each field gives its unit, its meaning and its valid range. BookGrasp's constructor rejects
/// a value outside its range with InputError, except where the range says "not checked".
/// Frames and signs are those of GraspInputs: the task frame has x along the books to the
/// right, y down and z into the shelf; the push is the force the books exert back on the
/// tool along -z, less what a phase knows is not contact ahead.

#include "librarian/controllers/hybrid_control.h"

namespace librarian::controllers {

/// Geometry of the gripper the grasp needs (see docs/robot.md).
struct GripperGeometry {
  /// m, how far the left nail's tip stands ahead of the tcp (which is at the right nail's
  /// tip). Range: > 0 (not checked).
  double left_nail_lead = 0.025;
  /// m, how far the pads' front ends stand behind the tcp. Range: >= 0 (not checked).
  double pad_setback = 0.030;
  /// m, the nails' thickness (spring-steel plates with a wedge tip). Range: > 0 (not checked).
  double nail_thickness = 0.0003;
  /// m, how far the nails and pads reach above and below the tool axis. Range: > 0 (not
  /// checked).
  double nail_half_height = 0.015;
  /// m, the jaws' widest opening. Range: > 0.
  double max_width = 0.1;
};

/// The reach: the hybrid law's approach until the push is felt, the servo has converged and
/// the nails are level.
struct ReachParameters {
  /// m/s, the guarded move's top speed toward the books while the books' plane puts them
  /// farther than slow_down_distance and the visual servo has converged. Range: >=
  /// push.law.max_speed.
  double free_speed = 0.25;
  /// m/s, the same top speed while the visual servo has not converged. Range: >=
  /// push.law.max_speed.
  double servo_speed = 0.08;
  /// m, distance from the long nail's leading point to the books' plane within which the
  /// guarded move has slowed to the force law's speed. Range: >= 0 (not checked).
  double slow_down_distance = 0.006;
  /// m/s^2, the guarded move's braking down to the force law's speed at slow_down_distance.
  /// Range: > 0.
  double deceleration = 1.0;
  /// N, the least push that counts toward first contact (not while the books' plane puts
  /// them farther than slow_down_distance). Range: > push.free_force.
  double contact_force = 0.35;
  /// Control cycles in a row the push must last to count as contact (the regrasp asks twice
  /// as many). Range: > 0.
  int contact_cycles = 5;
  /// rad/s, the fastest turn of the levelling about the long nail's tip, once vision is done.
  /// Range: > 0.
  double level_rate = 1.0;
  /// rad/s^2, the levelling's braking, so that it stops level. Range: > 0.
  double level_deceleration = 2.0;
  /// rad, the tool's pitch within which the nails count as level and the reach may end.
  /// Range: >= 0 (not checked).
  double level_tolerance = 0.03;
};

/// The push toward the books wherever they may be touched, in every phase that inserts a
/// nail: the force law, what counts as blocked and free, the slow zone about a spine, the law
/// inside a gap and the depths at which the nails count as in.
struct PushParameters {
  /// The force law toward the books (f* in N, gain in m/s per N, max_speed in m/s: the speed
  /// until contact). Range: all > 0, desired_force > blocked_force.
  ForceLawParameters law{0.8, 0.002, 0.02};
  /// m/s^2, the fastest rise of the speed toward the books (it may drop at once). Range: > 0.
  double acceleration = 0.2;
  /// m, half-width of the slow zone in depth about where a spine was last felt (and about
  /// where the right nail's spine is expected). Range: >= 0.
  double contact_zone = 0.003;
  /// m/s, the most the tool moves toward the books inside the slow zone while nothing pushes
  /// back. Range: > 0.
  double contact_zone_speed = 0.01;
  /// N, the push above which a nail is on a spine. Range: > free_force, < law.desired_force.
  double blocked_force = 0.45;
  /// N, the push below which nothing is ahead of the nails. Range: < blocked_force.
  double free_force = 0.2;
  /// m/s per N of lateral force: the sideways admittance that minimises the lateral force.
  /// Range: > 0 (checked only through slide.max_side_force).
  double lateral_force_gain = 0.004;
  /// m/s, the force law's top speed once a nail is in or is being inserted. Range: > 0.
  double insert_speed = 0.05;
  /// N, the push the law holds once a nail is in its gap (wedge.depth past its contact depth),
  /// where the books' sides drag on it. Range: > blocked_force, < wedge.max_force.
  double gap_force = 3.0;
  /// m/s per N of that law's force error (it reaches insert_speed when nothing drags). Range:
  /// > 0.
  double gap_gain = 0.025;
  /// m: a nail blocked again this much deeper than where its push last fell (its drop off the
  /// spine's edge) is on a neighbour standing back from the book, past the seam. Range: >= 0
  /// (not checked).
  double recess_step = 0.0002;
  /// m past the first contact's depth at which the left nail is in. Range: > 0.
  double left_nail_depth = 0.02;
  /// m past the first contact's depth at which both nails are in. Range: > left_nail_depth.
  double both_nails_depth = 0.04;
};

/// The left nail's slide along the spine to the left, to the gap at the book's left side.
struct SlideParameters {
  /// m/s, the slide's speed short of where the book's side is expected. Range: > 0.
  double speed = 0.04;
  /// m/s, the slide's speed near where the book's side is expected, and every slow move at a
  /// seam (the left nail's return, the right nail's opening near the book's side). Range: > 0,
  /// <= speed.
  double seam_speed = 0.005;
  /// m before the expected side at which the slide slows to seam_speed (and, on a return, the
  /// reach of the search for the side about its target). Range: >= 0.
  double seam_zone = 0.002;
  /// m the slide may go beyond the spine's seen width less its label's. Range: > 0.
  double margin = 0.004;
  /// m, the longest slide (where the widths do not bound it more). Range: > 0 (not checked).
  double max_distance = 0.035;
  /// N sideways while following the spine above which the nail drags the books: the grasp
  /// fails. Range: > 0, < speed / push.lateral_force_gain.
  double max_side_force = 3.0;
  /// N sideways at which the slow slide's admittance stalls. Range: > caught_force, <
  /// max_side_force.
  double stall_force = 1.5;
  /// N sideways that stops a slide at a seam (a neighbour's side or corner holds the nail),
  /// and a right nail's opening. Range: > 0, < stall_force.
  double caught_force = 1.0;
  /// m of slide from its start within which a dip in the push is the bounce off the spine
  /// after the first contact, not a seam beside a flush neighbour. Range: >= 0.
  double first_dip_skip = 0.0005;
};

/// The wedge: at a seam narrower than the nail, the wedge tip parts the book from its
/// neighbour. The push rises at force_rate up to max_force while the tool leans on the
/// neighbour with lean_force; the nail is in once it is depth past where it was caught with
/// its push below parted_push.
struct WedgeParameters {
  /// N, the most the wedge pushes. Range: >= push.law.desired_force, < limits.max_force.
  double max_force = 6.0;
  /// N/s, the rise of the wedge's push from the force law's f*. Range: > 0.
  double force_rate = 4.0;
  /// N sideways, toward the neighbour, while the left nail wedges. Range: >= 0, <
  /// slide.caught_force.
  double lean_force = 0.5;
  /// m past where the nail was caught at which it may count as in (also: a nail this far
  /// past its contact depth is in its gap). Range: > 0.
  double depth = 0.003;
  /// N, the push below which a wedge depth in has parted the books. Range: >
  /// push.blocked_force.
  double parted_push = 1.5;
  /// m past depth that a wedge may go in with its push still up (the book sliding back under
  /// it) before the grasp stops. Range: > 0.
  double give_way = 0.002;
  /// s a wedge may take to part the books before the grasp stops (or, beside a recessed right
  /// neighbour, the nails grip the bare strip of side). Range: > 0.
  double timeout = 3.0;
  /// N sideways above which parting moves the books aside: the grasp stops. Range: >
  /// slide.caught_force.
  double max_side_force = 8.0;
  /// N, the jaws' force while the right nail wedges (it leans the nail on the seam). Range:
  /// > 0 (not checked).
  double grip_force = 1.0;
};

/// The right nail: the jaws' opening, before and against the spine, to the gap at the book's
/// right side, and what it meets there.
struct RightNailParameters {
  /// m/s, the jaws' opening: before the right nail touches, and while it is blocked short of
  /// seam_zone from the seen width. Range: > 0.
  double open_speed = 0.04;
  /// m: before the right nail touches, the jaws open to the seen width less this. Range:
  /// >= seam_zone.
  double pre_open_margin = 0.002;
  /// m short of the seen width from which the blocked jaws open at slide.seam_speed.
  /// Range: >= 0.
  double seam_zone = 0.002;
  /// m: a fall of the push with the jaws more than this short of the book's right side is no
  /// drop off the spine's edge. Range: >= 0.
  double drop_zone = 0.001;
  /// m: a right nail still blocked with the jaws this far past the book's right side is on the
  /// seam beside a neighbour that gives way, and wedges there. Range: >= 0 (not checked).
  double past_side_margin = 0.001;
  /// m the jaws may open, or hold, beyond the spine's seen width: past it the grasp stops.
  /// Range: > 0.
  double width_tolerance = 0.006;
  /// m, the least depth of the book's side, bare in front of a recessed right neighbour that
  /// does not part, that the nails grip the book by. Range: > 0.
  double min_bare_strip = 0.001;
  /// rad: a tool rolled more than this when the reach ends is on a leaning book. Range: >= 0
  /// (not checked).
  double leaning_roll = 0.02;
  /// m: a leaning book's jaws open this far past its right side before the right nail
  /// reaches the spines. Range: >= 0 (not checked).
  double lean_clearance = 0.001;
};

/// The extraction: close on the nails, the first pull, the release and the regrasp with the
/// pads, the lift and the pull-out, the hold; and the retreat after a failure.
struct ExtractionParameters {
  /// m/s, the jaws' closing speed (on the nails, then on the pads). Range: > 0.
  double close_speed = 0.04;
  /// N, the jaws' grip. Range: > 0.
  double grip_force = 35.0;
  /// m: jaws closed narrower than this hold nothing. Range: >= 0 (not checked).
  double empty_width = 0.003;
  /// m/s: the jaws count as stopped below this speed. Range: > 0.
  double settle_speed = 0.002;
  /// s the jaws must be stopped (and a phase must have lasted) to count as settled. Range: > 0.
  double settle_time = 0.12;
  /// m, the first pull, by the nails. Range: > 0.
  double first_pull = 0.065;
  /// m/s, the first pull's speed and the regrasp's. Range: > 0.
  double pull_speed = 0.15;
  /// m/s^2, the first pull's starts and stops, the lift's braking and the right nail's stop
  /// short of the spine. Range: > 0.
  double move_acceleration = 1.0;
  /// m, opening added to the held width for the regrasp. Range: >= 0 (not checked).
  double release_clearance = 0.0003;
  /// m past the first contact's depth that the tcp goes back to in the regrasp. Range: any
  /// (not checked).
  double regrasp_reentry = 0.04;
  /// N, the push that, lasting twice reach.contact_cycles after 5 mm of travel, stops the
  /// regrasp where the pads are. Range: >= 0 (not checked).
  double regrasp_force = 0.8;
  /// m/s^2, the regrasp's starts and stops. Range: > 0.
  double regrasp_acceleration = 0.5;
  /// m, how far the book is lifted before the pull-out. Range: >= 0.
  double lift = 0.005;
  /// m/s, the lift's speed. Range: > 0.
  double lift_speed = 0.02;
  /// m, the pull-out after the lift. Range: > 0.
  double pull_out = 0.25;
  /// m/s, the pull-out's speed. Range: > 0.
  double pull_out_speed = 0.60;
  /// m/s^2, the pull-out's starts and stops. Range: > 0.
  double pull_out_acceleration = 2.0;
  /// s the book is held still, clear of the shelf, before the grasp is done. Range: >= 0.
  double hold_time = 0.5;
  /// m, how far the retreat after a failure backs away. Range: > 0.
  double retreat_distance = 0.08;
  /// s into the hold after which the held book is weighed on the wrist sensor (the force down
  /// averaged to the hold's end, once the draw's braking has died out): a book heavier than
  /// the grip holds (grasp_limits) is put back. Range: [0, hold_time).
  double weigh_settle = 0.2;
  /// N: a book being put back goes in until the push reaches this within first_pull of where
  /// it stood (it meets its old place, or the shelf's back), or until it is in as far as the
  /// first pull drew it. Range: > 0.
  double put_back_force = 10.0;
};

/// The safety limits: past any of them the grasp stops and retreats.
struct SafetyLimits {
  /// N, the largest contact force (the book's weight left out once lifted). Range: > 0.
  double max_force = 40.0;
  /// N m, the largest torque until the book is lifted. Range: > 0.
  double max_torque = 4.0;
  /// N m, the largest torque once the book hangs on the tool. Range: > 0.
  double max_carry_torque = 10.0;
  /// N: a lifted book pulling down harder than this is put back at once, wherever the
  /// pull-out is; the weighing in the hold refuses lighter ones. Range: > 0.
  double max_payload = 35.0;
  /// s, the longest any one phase may take. Range: > 0.
  double phase_timeout = 12.0;
};

/// Tuning of the grasp; the defaults are the benchmark's.
struct GraspParameters {
  GripperGeometry gripper;
  ReachParameters reach;
  PushParameters push;
  SlideParameters slide;
  WedgeParameters wedge;
  RightNailParameters right_nail;
  ExtractionParameters extraction;
  SafetyLimits limits;
};

}  // namespace librarian::controllers

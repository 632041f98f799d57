#pragma once
/// @file
/// Why a grasp did not end with the book held, as a code (libfranka's errors): callers and
/// scoring branch on the code, never on the message that goes with it.

#include <optional>
#include <string_view>

namespace librarian::controllers {

/// The cause of a grasp that did not end with the book held. Each failure also carries a
/// message for people (the figures behind it); the code is what programs test.
enum class GraspFailure {
  none,  ///< the book is held (or the grasp has not ended)
  // refusals: the book is beyond the gripper's limits or the arm's reach; nothing is forced
  refused_too_wide,      ///< seen wider than the jaws take
  refused_too_heavy,     ///< weighed once lifted, heavier than the grip holds
  refused_out_of_reach,  ///< no placement of the base and arm reaches the reading view or the approach
  // before anything touches the books: what the robot sees does not allow an attempt
  label_wider_than_book,  ///< the target's label is seen wider than its book: it takes in a neighbour's
  no_plane,               ///< no estimate of the books' plane in the reading view
  target_not_identified,  ///< no label in view is the target's
  label_off_plane,        ///< the target's label is not on the books' plane
  label_behind_camera,    ///< the label is behind the camera where the approach starts
  approach_move_failed,   ///< the arm did not arrive at the approach's start
  // in the control cycle
  tare_failed,       ///< the wrist sensor's tare had no samples
  device_error,      ///< a device failed to read, write or grab
  force_limit,       ///< a contact force beyond the safety limit
  torque_limit,      ///< a torque beyond the safety limit
  joint_limit,       ///< a joint came too near its limit
  velocity_limit,    ///< the arm rejected the joint velocities
  gripper_rejected,  ///< the gripper rejected a command
  phase_timeout,     ///< a phase took longer than its time limit
  grasp_timeout,     ///< the whole grasp took longer than its time limit
  retreat_timeout,   ///< the retreat after a failure took too long
  label_lost,        ///< the target's label left the view before the visual servo converged
  // the books
  no_gap,                ///< no gap beside the book within the slide's or the jaws' bound
  books_pushed_aside,    ///< the nail or the wedge moves the books instead of entering a gap
  book_slides_back,      ///< the book slides back into the shelf under the wedge
  books_do_not_part,     ///< the wedge does not part the book from its neighbour
  wider_than_jaws,       ///< the jaws reached their widest with the right nail still blocked
  closed_on_nothing,     ///< the nails or pads closed on nothing
  holds_more_than_book,  ///< the nails hold more than the spine's seen width
};

/// The last code (for iterating over all of them).
inline constexpr GraspFailure kLastGraspFailure = GraspFailure::holds_more_than_book;

/// The code's name as it appears in JSON and logs (snake_case, e.g. "force_limit").
const char* to_string(GraspFailure failure);
/// The code named `name` (as to_string gives it), or nullopt.
std::optional<GraspFailure> grasp_failure_from_string(std::string_view name);

/// A refusal: the book is beyond the gripper's limits or the arm's reach, an answer rather
/// than a failure.
bool is_refusal(GraspFailure failure);
/// A safety limit was reached (force, torque, joint or velocity).
bool is_safety_limit(GraspFailure failure);

}  // namespace librarian::controllers

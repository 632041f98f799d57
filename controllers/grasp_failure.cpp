#include "librarian/controllers/grasp_failure.h"

namespace librarian::controllers {

// a switch, so that a code added without a name fails the build (-Wswitch)
const char* to_string(GraspFailure failure) {
  switch (failure) {
    case GraspFailure::none:
      return "none";
    case GraspFailure::refused_too_wide:
      return "refused_too_wide";
    case GraspFailure::refused_too_heavy:
      return "refused_too_heavy";
    case GraspFailure::refused_out_of_reach:
      return "refused_out_of_reach";
    case GraspFailure::label_wider_than_book:
      return "label_wider_than_book";
    case GraspFailure::no_plane:
      return "no_plane";
    case GraspFailure::target_not_identified:
      return "target_not_identified";
    case GraspFailure::label_off_plane:
      return "label_off_plane";
    case GraspFailure::label_behind_camera:
      return "label_behind_camera";
    case GraspFailure::approach_move_failed:
      return "approach_move_failed";
    case GraspFailure::tare_failed:
      return "tare_failed";
    case GraspFailure::device_error:
      return "device_error";
    case GraspFailure::force_limit:
      return "force_limit";
    case GraspFailure::torque_limit:
      return "torque_limit";
    case GraspFailure::joint_limit:
      return "joint_limit";
    case GraspFailure::velocity_limit:
      return "velocity_limit";
    case GraspFailure::gripper_rejected:
      return "gripper_rejected";
    case GraspFailure::phase_timeout:
      return "phase_timeout";
    case GraspFailure::grasp_timeout:
      return "grasp_timeout";
    case GraspFailure::retreat_timeout:
      return "retreat_timeout";
    case GraspFailure::label_lost:
      return "label_lost";
    case GraspFailure::no_gap:
      return "no_gap";
    case GraspFailure::books_pushed_aside:
      return "books_pushed_aside";
    case GraspFailure::book_slides_back:
      return "book_slides_back";
    case GraspFailure::books_do_not_part:
      return "books_do_not_part";
    case GraspFailure::wider_than_jaws:
      return "wider_than_jaws";
    case GraspFailure::closed_on_nothing:
      return "closed_on_nothing";
    case GraspFailure::holds_more_than_book:
      return "holds_more_than_book";
  }
  return "unknown";
}

std::optional<GraspFailure> grasp_failure_from_string(std::string_view name) {
  for (int i = 0; i <= static_cast<int>(kLastGraspFailure); ++i) {
    const auto failure = static_cast<GraspFailure>(i);
    if (name == to_string(failure)) return failure;
  }
  return std::nullopt;
}

bool is_refusal(GraspFailure failure) {
  return failure == GraspFailure::refused_too_wide || failure == GraspFailure::refused_too_heavy ||
         failure == GraspFailure::refused_out_of_reach;
}

bool is_safety_limit(GraspFailure failure) {
  return failure == GraspFailure::force_limit || failure == GraspFailure::torque_limit ||
         failure == GraspFailure::joint_limit || failure == GraspFailure::velocity_limit;
}

}  // namespace librarian::controllers

#pragma once
/// @file
/// The gripper's physical limits for a book: the widest spine its jaws take and the heaviest
/// book its grip holds. The grasp task refuses a spine seen wider before touching it; the
/// grasp weighs the book in the hold and puts back one heavier (docs/grasp.md).

#include "librarian/controllers/book_grasp.h"

namespace librarian::controllers {

/// The widest and heaviest book the grasp takes.
struct GraspLimits {
  double max_width = 0.0;  ///< m
  double max_mass = 0.0;   ///< kg
};

/// From the gripper and the grasp: the jaws must open past the book by `width_margin` (the
/// right nail clears the spine's side, the in-grasp check fires 2 mm short of the widest
/// opening), and the lifted book's weight must stay under `payload_share` of the payload
/// refusal (the lift's acceleration and the sensor's noise take the rest; see docs/grasp.md).
/// @throws InputError for a non-positive gravity, a share outside (0, 1], or a margin that
/// leaves no width.
GraspLimits grasp_limits(const GraspParameters& parameters, double width_margin = 0.005, double payload_share = 0.9,
                         double gravity = 9.81);

}  // namespace librarian::controllers

#pragma once
/// @file
/// The gripper's physical limits for a book, and the refusal before an attempt: a book the
/// library records as wider than the jaws take, or heavier than the grip holds, is not tried.
///
/// The description is what the library knows of the book (its catalog record: thickness and
/// weight, entered when the book was catalogued), not what the simulator knows. A part that is
/// not recorded rules nothing out; the checks inside the grasp (the jaws at their widest, the
/// payload once lifted) still stop it.

#include <optional>
#include <string>

#include "librarian/controllers/book_grasp.h"

namespace librarian::controllers {

/// A book's size and weight as the library records them; either may be unknown.
struct BookDescription {
  std::optional<double> width;  ///< m, the spine's width (the book's thickness)
  std::optional<double> mass;   ///< kg
};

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

/// Why the book must not be attempted, or nullopt when nothing recorded rules it out.
/// @throws InputError for a recorded width or mass that is not positive and finite.
std::optional<std::string> refusal_reason(const BookDescription& book, const GraspLimits& limits);

}  // namespace librarian::controllers

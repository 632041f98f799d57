#include "librarian/controllers/grasp_limits.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "librarian/common/error.h"

namespace librarian::controllers {
namespace {

std::string fixed(double value, int decimals) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(decimals) << value;
  return out.str();
}

}  // namespace

GraspLimits grasp_limits(const GraspParameters& parameters, double width_margin, double payload_share, double gravity) {
  if (!(gravity > 0.0)) throw InputError("grasp limits: gravity must be positive");
  if (!(payload_share > 0.0 && payload_share <= 1.0))
    throw InputError("grasp limits: the payload share must be in (0, 1]");
  if (!(width_margin >= 0.0) || !(width_margin < parameters.gripper.max_width)) {
    throw InputError("grasp limits: the width margin must be in [0, the gripper's widest opening)");
  }
  return {parameters.gripper.max_width - width_margin, payload_share * parameters.limits.max_payload / gravity};
}

std::optional<std::string> refusal_reason(const BookDescription& book, const GraspLimits& limits) {
  const auto check = [](const std::optional<double>& value, const char* what) {
    if (value && !(std::isfinite(*value) && *value > 0.0)) {
      throw InputError(std::string("book description: the ") + what + " must be positive and finite, not " +
                       std::to_string(*value));
    }
  };
  check(book.width, "width");
  check(book.mass, "mass");
  if (book.width && *book.width > limits.max_width) {
    return "refused before the attempt: the book is " + fixed(*book.width * 1000.0, 0) +
           " mm wide, the gripper takes at most " + fixed(limits.max_width * 1000.0, 0) + " mm";
  }
  if (book.mass && *book.mass > limits.max_mass) {
    return "refused before the attempt: the book weighs " + fixed(*book.mass, 2) + " kg, the grip holds at most " +
           fixed(limits.max_mass, 2) + " kg";
  }
  return std::nullopt;
}

}  // namespace librarian::controllers

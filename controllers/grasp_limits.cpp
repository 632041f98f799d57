#include "librarian/controllers/grasp_limits.h"

#include "librarian/common/error.h"

namespace librarian::controllers {

GraspLimits grasp_limits(const GraspParameters& parameters, double width_margin, double payload_share, double gravity) {
  if (!(gravity > 0.0)) throw InputError("grasp limits: gravity must be positive");
  if (!(payload_share > 0.0 && payload_share <= 1.0))
    throw InputError("grasp limits: the payload share must be in (0, 1]");
  if (!(width_margin >= 0.0) || !(width_margin < parameters.gripper.max_width)) {
    throw InputError("grasp limits: the width margin must be in [0, the gripper's widest opening)");
  }
  return {parameters.gripper.max_width - width_margin, payload_share * parameters.limits.max_payload / gravity};
}

}  // namespace librarian::controllers

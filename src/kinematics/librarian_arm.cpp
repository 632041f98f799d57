#include "librarian/kinematics/librarian_arm.h"

#include "librarian/common/embedded_resources.h"

namespace librarian::kinematics {

ArmModel librarian_arm_model() {
  return ArmModel::from_urdf_string(std::string(resources::arm_urdf()), frames::kBase, frames::kTcp,
                                    "models/pa10.urdf (built in)");
}

}  // namespace librarian::kinematics

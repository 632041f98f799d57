// links the installed libraries and checks the embedded robot model is there
#include <librarian/kinematics/librarian_arm.h>
#include <librarian/sim/sim_backend.h>

int main() {
  const auto arm = librarian::kinematics::librarian_arm_model();
  const auto scene = librarian::scene::load_scene_string(librarian::scene::default_scene_yaml(), "default");
  const auto model = librarian::sim::load_scene_model(scene);
  return arm.dof() == 7 && model->get()->nu == 12 ? 0 : 1;
}

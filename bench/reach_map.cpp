// reach_map: which reading views and approaches the arm reaches, shelf by shelf.
//
// For one book on each shelf of the default bookcase's middle module (seed 1, or the seed
// given), it tries the camera at the reading distance (0.30 m) before the label, turned up
// or down by a view tilt, and the tool at the approach's start with a pitch, from the base
// standing square to the books with the arm's mount a standoff behind the approach's tcp.
// A combination is reachable when IK (seeded from the grasp posture, then from the reading
// posture, as the grasp does) converges for both from the same placement. Kinematics only:
// no collision with the bookcase is checked. Prints one line per shelf and combination.
//
//   build/bench/reach_map [SEED]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "librarian/common/units.h"
#include "librarian/controllers/grasp_episode.h"
#include "librarian/evaluation/grasp_referee.h"
#include "librarian/kinematics/inverse_kinematics.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian/scene/procedural_library.h"
#include "librarian/scene/scene_description.h"
#include "librarian/tasks/grasp_task.h"
#include "librarian/tasks/robot_session.h"

namespace {

using namespace librarian;

constexpr double kReadingDistance = 0.30;                               // m, as the benchmark's set-up
constexpr double kMountForward = 0.12;                                  // m, the arm's mount ahead of the base's centre
const double kTilts[] = {-60.0, -45.0, -30.0, -15.0, 0.0, 15.0, 30.0};  // degrees, + looks up
const double kPitches[] = {-15.0, 0.0, 15.0, 30.0, 45.0, 60.0};         // degrees, + tool down

// one book a shelf of module 1, away from the module's ends
std::vector<const scene::GeneratedBook*> one_book_a_shelf(const scene::World& world) {
  std::vector<const scene::GeneratedBook*> books;
  for (const scene::GeneratedBook& b : world.library.books) {
    if (b.module != 1 || b.flags.missing || b.slot < 5) continue;
    if (static_cast<int>(books.size()) <= b.shelf) books.resize(b.shelf + 1, nullptr);
    if (!books[b.shelf]) books[b.shelf] = &b;
  }
  return books;
}

bool reaches(const kinematics::ArmModel& arm, const Eigen::Isometry3d& base_T_camera,
             const Eigen::Isometry3d& base_T_approach) {
  kinematics::IkOptions view;
  view.posture = tasks::grasp_posture();
  view.posture_gain = 0.5;
  view.restarts = 8;
  const kinematics::IkResult seen =
      kinematics::solve_ik(arm, base_T_camera, kinematics::frames::kCamera, tasks::grasp_posture(), view);
  if (!seen.converged) return false;
  kinematics::IkOptions approach = view;
  approach.posture = seen.q;
  return kinematics::solve_ik(arm, base_T_approach, kinematics::frames::kTcp, seen.q, approach).converged;
}

// the standoffs (m) from which one view tilt and tool pitch are both reached
std::vector<double> reaching_standoffs(const kinematics::ArmModel& arm, const scene::GeneratedBook& book, double tilt,
                                       double pitch) {
  const evaluation::BookFrame f = evaluation::book_frame(book);
  controllers::ApproachGeometry geometry;
  geometry.pitch = units::radians(pitch);
  const Eigen::Isometry3d approach = controllers::approach_pose(f.axes(), f.edge, 0.01, geometry);
  Eigen::Isometry3d camera = Eigen::Isometry3d::Identity();
  camera.linear() = Eigen::AngleAxisd(units::radians(tilt), f.x).toRotationMatrix() * f.axes();
  camera.translation() = f.edge + 0.5 * book.label_size[0] * f.x - kReadingDistance * camera.linear().col(2);
  std::vector<double> standoffs;
  for (int cm = 30; cm <= 100; cm += 5) {
    const Eigen::Vector3d mount = approach.translation() - (0.01 * cm + kMountForward) * f.z;
    const Eigen::Isometry3d world_T_base = tasks::planar_pose(mount.x(), mount.y(), std::atan2(f.z.y(), f.z.x()));
    if (reaches(arm, world_T_base.inverse() * camera, world_T_base.inverse() * approach))
      standoffs.push_back(0.01 * cm);
  }
  return standoffs;
}

}  // namespace

int main(int argc, char** argv) {
  const std::uint64_t seed = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1;
  const scene::World world = scene::build_world(scene::load_scene_or_default(std::nullopt), seed);
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  std::printf("shelf  label z  view tilt  tool pitch  standoffs reached (m)\n");
  const std::vector<const scene::GeneratedBook*> books = one_book_a_shelf(world);
  for (std::size_t shelf = 0; shelf < books.size(); ++shelf) {
    if (!books[shelf]) continue;
    const scene::GeneratedBook& book = *books[shelf];
    const double label_z = book.label_corners[0][2];
    bool any = false;
    for (double tilt : kTilts) {
      for (double pitch : kPitches) {
        const std::vector<double> s = reaching_standoffs(arm, book, tilt, pitch);
        if (s.empty()) continue;
        any = true;
        std::printf("%5zu  %7.2f  %+9.0f  %+10.0f  %.2f..%.2f\n", shelf, label_z, tilt, pitch, s.front(), s.back());
      }
    }
    if (!any) std::printf("%5zu  %7.2f  none reached ('%s')\n", shelf, label_z, book.call_number.c_str());
  }
  return 0;
}

// spine_widths: how well the spine's width is measured in the grasp's reading view.
//
// For the benchmark books of each scene and seed (the free books nearest the view target, as
// eval-grasp picks them), it puts the robot at the grasp's reading view (camera level, 0.30 m
// before the label, off sideways as eval-grasp sets it up), grabs the left image, finds the target's label (the
// segmented quad nearest where the true label's edge projects), measures the spine
// (vision::measure_spine) and compares the width, taken on the label's depth, with the true
// one. Prints one line a book (with how far the camera stands from the spine's centre along
// the shelf) and a summary; the referee's truth is read here only.
// SPINE_CONTRAST, SPINE_MIN and SPINE_SMOOTH in the environment override the parameters of
// the same meaning (vision::SpineParameters), for tuning on the development seeds.
//
//   build/bench/spine_widths SEEDS BOOKS SCENE...     e.g. 11..16 3 scenes/default.yaml
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "librarian/app/common_options.h"
#include "librarian/controllers/grasp_limits.h"
#include "librarian/evaluation/grasp_benchmark.h"
#include "librarian/evaluation/grasp_referee.h"
#include "librarian/sim/sim_backend.h"
#include "librarian/tasks/grasp_task.h"
#include "librarian/tasks/robot_session.h"
#include "librarian/tasks/stereo_capture.h"
#include "librarian/vision/spine_measurement.h"

namespace {

using namespace librarian;

struct Measured {
  bool segmented = false;
  std::optional<double> width;     // m
  double camera_off_centre = 0.0;  // m, the camera's optical centre from the spine's centre, along the shelf (truth)
};

Measured measure_one(const evaluation::RobotMaker& make, const std::string& scene, std::uint64_t seed,
                     const std::string& code, double& truth) {
  tasks::RobotSession session(make(evaluation::RobotRequest{scene, seed, std::nullopt}));
  const std::shared_ptr<sim::SimSession> sim = sim::find_session(session.robot());
  evaluation::GraspReferee referee(sim, code);
  truth = referee.book().size[0];
  referee.place_at_reading_view(evaluation::setup_offset(seed, 0.01));
  hal::Robot& robot = session.robot();
  tasks::start_robot(robot);
  const tasks::StereoPair view = tasks::capture_pair(robot);
  const std::optional<evaluation::LabelInView> in_view =
      evaluation::find_label_in_view(*sim, robot, referee.book(), view.left);
  const Eigen::Matrix3d& k = robot.camera->calibration().left.K;
  Measured m;
  {
    const hal::StereoCalibration& truth_calibration = sim->camera_calibration();
    const Eigen::Vector3d base = sim->world().base_pose();
    const Eigen::Vector3d camera =
        (tasks::planar_pose(base.x(), base.y(), base.z()) *
         sim->arm_model().forward(robot.arm->joint_state().position, truth_calibration.end_effector_frame) *
         truth_calibration.ee_T_left)
            .translation();
    const scene::GeneratedBook& book = referee.book();
    const Eigen::Vector3d centre(book.position[0], book.position[1], book.position[2]);
    m.camera_off_centre = (camera - centre).dot(evaluation::book_frame(book).x);
  }
  if (!in_view) return m;
  m.segmented = true;
  const double depth = in_view->depth;
  vision::SpineParameters p;
  if (const char* v = std::getenv("SPINE_CONTRAST")) p.contrast = std::atof(v);
  if (const char* v = std::getenv("SPINE_MIN")) p.min_difference = std::atof(v);
  if (const char* v = std::getenv("SPINE_SMOOTH")) p.smoothing = std::atoi(v);
  // as far as the jaws open, as the grasp task looks
  const double max_width = controllers::grasp_limits(tasks::default_grasp_task_options().grasp.grasp).max_width;
  p.reach = max_width / (depth / k(0, 0));
  const vision::SpineSides sides = vision::measure_spine(view.left, in_view->label, p);
  if (sides.width()) m.width = *sides.width() / k(0, 0) * depth;
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: spine_widths A..B BOOKS SCENE...\n");
    return 2;
  }
  spdlog::set_level(spdlog::level::warn);
  const std::string seeds = argv[1];
  const std::uint64_t first = std::stoull(seeds.substr(0, seeds.find(".."))),
                      last = std::stoull(seeds.substr(seeds.find("..") + 2));
  const int books = std::stoi(argv[2]);
  const evaluation::RobotMaker make = app::robot_maker(app::DriverOptions{}, "");
  std::vector<double> errors;
  int total = 0, unsegmented = 0, unmeasured = 0;
  for (int s = 3; s < argc; ++s) {
    for (std::uint64_t seed = first; seed <= last; ++seed) {
      for (const std::string& code : evaluation::benchmark_books(std::string(argv[s]), seed, books)) {
        ++total;
        double truth = 0.0;
        const Measured m = measure_one(make, argv[s], seed, code, truth);
        if (!m.segmented) ++unsegmented;
        if (m.segmented && !m.width) ++unmeasured;
        if (m.width) errors.push_back(*m.width - truth);
        std::printf("%s %llu '%s' camera %+.1f mm off its centre, true %.1f mm measured %s\n", argv[s],
                    static_cast<unsigned long long>(seed), code.c_str(), m.camera_off_centre * 1000.0, truth * 1000.0,
                    m.width ? fmt::format("{:.1f} mm ({:+.1f})", *m.width * 1000.0, (*m.width - truth) * 1000.0).c_str()
                            : (m.segmented ? "no side" : "label not segmented"));
      }
    }
  }
  std::vector<double> absolute;
  for (double e : errors) absolute.push_back(std::abs(e));
  std::sort(absolute.begin(), absolute.end());
  const auto share = [&](double bound) {
    return absolute.empty()
               ? 0.0
               : static_cast<double>(std::upper_bound(absolute.begin(), absolute.end(), bound) - absolute.begin()) /
                     static_cast<double>(absolute.size());
  };
  double mean = 0.0;
  for (double e : errors) mean += e / static_cast<double>(errors.size());
  std::printf("books %d, label not segmented %d, a side not found %d, measured %zu\n", total, unsegmented, unmeasured,
              errors.size());
  if (!absolute.empty()) {
    std::printf("error: mean %+.2f mm, median |e| %.2f mm, p90 %.2f mm, max %.2f mm; within 1 mm %.2f, 2 mm %.2f\n",
                mean * 1000.0, absolute[absolute.size() / 2] * 1000.0,
                absolute[static_cast<std::size_t>(0.9 * static_cast<double>(absolute.size() - 1))] * 1000.0,
                absolute.back() * 1000.0, share(0.001), share(0.002));
  }
  return 0;
}

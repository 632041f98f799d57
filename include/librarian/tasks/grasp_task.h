#pragma once
/// @file
/// The grasp episode, written once against the robot's interfaces: from a view of the
/// shelf with the target's label in it, the label identified, the approach planned on the
/// books' plane and reached, then the hybrid force/vision grasp and the extraction
/// (controllers::run_book_grasp). The same code runs on the simulated and the real robot; it
/// sees only the cameras, the wrist sensor, the gripper, the joints and the catalog.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "librarian/controllers/grasp_episode.h"
#include "librarian/controllers/grasp_failure.h"
#include "librarian/hal/robot.h"
#include "librarian/kinematics/arm_model.h"
#include "librarian/tasks/catalog.h"
#include "librarian/tasks/feature_calibration.h"
#include "librarian/tasks/reach_planning.h"
#include "librarian/vision/ocr_engine.h"
#include "librarian/vision/plane_estimation.h"
#include "librarian/vision/spine_measurement.h"

namespace librarian::tasks {

/// The arm's preferred posture while grasping (rad, S1..W2): in its vertical plane, elbow
/// up, the wrist bent up. The null space of the grasp pulls toward it.
Eigen::VectorXd grasp_posture();

/// How the grasp episode runs.
struct GraspTaskOptions {
  /// The controller's tuning, with the tool load and posture of this robot.
  controllers::GraspOptions grasp;
  /// s*, from the offline calibration.
  FeatureCalibration feature = default_feature_calibration();
  /// Seed of the books' plane estimate (its RANSAC), for repeatable runs.
  std::uint64_t plane_seed = 1;
  /// m, sideways (along the books): a deliberate error of the approach's start, which the
  /// visual servo must correct. 0 on a real robot; benchmarks of the servo set it. Within
  /// [-0.03, 0.03].
  double approach_offset = 0.0;
  /// How the target's spine is measured in the reading view (its `reach` is set from the
  /// jaws' widest opening).
  vision::SpineParameters spine;
  /// Pixels at the label's depth in the reading view: how far the spine's seen width may be
  /// off, which widens the grasp's decisions that the width bounds
  /// (controllers::BookGrasp). In [0, 20].
  double spine_width_uncertainty = 3.0;
  /// How the approach's start pitch is chosen (tasks::plan_approach_reach).
  ReachOptions reach;
};

/// The options of this robot: controllers::GraspOptions with the librarian's tool load and
/// grasp_posture().
GraspTaskOptions default_grasp_task_options();

/// What happened to the books and the tool, as the task's observers see it. Observers watch;
/// they cannot change what the episode does. They run inside the episode, on_cycle inside its
/// 500 Hz control cycle, so a slow observer slows the cycle on a real clock; one that throws
/// ends the episode with its exception.
class GraspTaskObserver {
 public:
  virtual ~GraspTaskObserver() = default;
  /// The approach is planned from the reading view: the books' `plane` (left optical frame)
  /// and the task frame it gives (its axes, and as origin the target label's edge) in the
  /// arm's base frame.
  /// The target was identified in the reading view: its left image, the labels segmented in it,
  /// the readings of the first of them (as far as reading went) and the target's index.
  virtual void on_target_identified(const cv::Mat& /*view*/, const std::vector<vision::LabelQuad>& /*labels*/,
                                    const std::vector<std::string>& /*readings*/, std::size_t /*target*/) {}
  virtual void on_approach_planned(const vision::PlaneEstimate& /*plane*/, const Eigen::Isometry3d& /*base_T_task*/) {}
  /// The arm stands still at the approach's start; its view is grabbed next.
  virtual void on_approach_reached() {}
  /// The grasp's control loop starts; `first_view` is the left image at the approach's start.
  virtual void on_grasp_start(const cv::Mat& /*first_view*/) {}
  /// After every control cycle of the grasp; `frame` is the left image when one was grabbed.
  virtual void on_cycle(const controllers::GraspSample& /*sample*/, const cv::Mat* /*frame*/) {}
};

/// Several observers as one, called in the order they were added.
class GraspTaskObservers final : public GraspTaskObserver {
 public:
  /// `observer` must outlive this; nullptr is ignored.
  void add(GraspTaskObserver* observer);
  void on_target_identified(const cv::Mat& view, const std::vector<vision::LabelQuad>& labels,
                            const std::vector<std::string>& readings, std::size_t target) override;
  void on_approach_planned(const vision::PlaneEstimate& plane, const Eigen::Isometry3d& base_T_task) override;
  void on_approach_reached() override;
  void on_grasp_start(const cv::Mat& first_view) override;
  void on_cycle(const controllers::GraspSample& sample, const cv::Mat* frame) override;

 private:
  std::vector<GraspTaskObserver*> observers_;
};

/// The episode as the robot knows it.
struct GraspTaskResult {
  std::string book;      ///< the canonical call number sought
  bool success = false;  ///< the controller holds the book clear of the shelf
  bool refused = false;  ///< not attempted, or put back: the book is beyond the gripper's limits
  controllers::GraspFailure failure = controllers::GraspFailure::none;
  std::string reason;      ///< for people: "book held", or why not
  bool grasp_ran = false;  ///< the grasp's control loop ran (the reach started)
  /// s from the start of the reach to the book drawn clear of the shelf (the hold after it,
  /// which weighs the book, is not counted); to the end for a failure
  double time_s = 0.0;
  double grasp_time_s = 0.0;  ///< s from first contact to the book gripped by the pads
  double peak_force_n = 0.0;  ///< largest contact force before the book was lifted
  double payload_kg = 0.0;    ///< the wrist sensor's estimate of the held book
  /// s, the visual servo's lateral error's time constant, fitted to its decay
  std::optional<double> servo_time_constant_s;
  std::vector<controllers::GraspEvent> events;
  /// m, the spine's width as seen in the reading view, when both its sides were found
  std::optional<double> seen_width_m;
};

/// The result as JSON: every field above, `failure` by its name (controllers::to_string),
/// optional figures null when absent, and each event's time, phase and note.
nlohmann::json to_json(const GraspTaskResult& result);

/// The result of a refusal before anything moved: `book`, `refusal` (a code for which
/// controllers::is_refusal holds) and its `reason`, as one event at t = 0.
GraspTaskResult refused_before_moving(const std::string& book, controllers::GraspFailure refusal,
                                      const std::string& reason);

/// The episode. The robot is started, its left camera sees the target's label from about
/// the reading distance (0.30 m), level; `book` is a call number of `catalog`. Failures of
/// the episode come back as a result with a code.
/// @throws InputError for a call number that does not parse or is not in the catalog, or
/// options that cannot work; RuntimeError when the camera fails before the grasp starts
/// (inside the grasp's control loop a device failure is the code device_error).
GraspTaskResult run_grasp_task(hal::Robot& robot, const kinematics::ArmModel& arm, const Catalog& catalog,
                               const std::string& book, vision::OcrEngine& engine, const GraspTaskOptions& options,
                               GraspTaskObserver* observer = nullptr);

/// The time constant (s) of an exponential decay fitted by least squares to log|e| against
/// t, from the first sample until |e| falls under 0.3 mm; 0 when fewer than 3 samples or no
/// decay. `errors` are (t s, e m).
double fit_time_constant(const std::vector<std::pair<double, double>>& errors);

}  // namespace librarian::tasks

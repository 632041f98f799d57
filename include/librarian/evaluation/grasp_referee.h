#pragma once
/// @file
/// The grasp's referee: on the simulator's side, it alone reads the generator's ground truth.
/// It places the robot where a search would have left it (the benchmark's set-up), watches
/// the episode through the task's observer interface without feeding anything back, and
/// scores the result against the true poses of the books.

#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "librarian/common/error.h"
#include "librarian/controllers/grasp_failure.h"
#include "librarian/evaluation/simulation_cost.h"
#include "librarian/scene/procedural_library.h"
#include "librarian/sim/sim_backend.h"
#include "librarian/tasks/catalog.h"
#include "librarian/tasks/grasp_task.h"
#include "librarian/tasks/reach_planning.h"

namespace librarian::evaluation {

/// Why the referee scores as failed a grasp whose controller ended holding the book.
enum class ScoredFailure {
  none,
  not_clear_of_shelf,  ///< the book's back is not 1 cm clear of the shelf's front
  dropped,             ///< the book is not in the gripper
  turned_in_grip,      ///< the book turned more than kMaxTurnInGrip in the pads
  neighbour_moved,     ///< another book moved more than 1 cm
  error,               ///< the episode could not be set up or run (an exception)
};
const char* to_string(ScoredFailure failure);

/// Degrees the held book may turn in the pads and still count as held.
inline constexpr double kMaxTurnInGrip = 30.0;

/// One refereed grasp: the episode's own result, and what the ground truth says of it.
struct GraspReport {
  tasks::GraspTaskResult episode;                      ///< the episode as the robot knows it
  bool success = false;                                ///< held, clear of the shelf, firm, and no neighbour moved 1 cm
  ScoredFailure scored_failure = ScoredFailure::none;  ///< the referee's, where it overrides the episode's success
  std::string reason;                                  ///< the episode's, or the referee's where it overrides
  double s_per_cm = 0.0;                               ///< the episode's time per cm of the book's true width
  double book_width_cm = 0.0;                          ///< true
  double book_mass_kg = 0.0;                           ///< true
  double slip_mm = 0.0;                    ///< of the book's point under the tcp, from the pads' grip to the end
  double slip_deg = 0.0;                   ///< the book's turn in the gripper over the same time
  double neighbour_displacement_mm = 0.0;  ///< largest displacement of any other free book
  /// mm the book stands from where it was generated at the end, when the grasp ran (for a
  /// book put back: how far from its place it was left)
  std::optional<double> book_displacement_mm;
  std::optional<double> lateral_error_at_contact_mm;  ///< true nail position against the desired one
  /// at first contact, from the true poses: the book's lean (degrees, positive with its top to
  /// the right) and the tool's roll less that lean
  std::optional<double> book_lean_deg;
  std::optional<double> roll_error_at_contact_deg;
  /// free books that, as the reach starts, had turned more than 2 degrees or moved more than
  /// 5 mm since they were generated: the scene was not at rest (empty when it was)
  std::vector<std::string> unsettled_books;
  /// welded books that the robot, or a free book moving, touched during the grasp: the
  /// physics held them still where real ones might have moved (physics.dynamic_radius too
  /// small for this grasp). Empty when none was
  std::vector<std::string> welded_books_touched;
  /// the book truly wider or heavier than the gripper's limits: its right answer is a refusal
  bool beyond_limits = false;
  SimulationCost simulation;  ///< from the episode's start to its end; zero for a refusal before anything moved
};

/// The report as JSON: the episode's (tasks::to_json) with the referee's success and reason,
/// and the fields above; `failure` is the referee's code where it overrides the episode's,
/// else the episode's ("none" for a success).
nlohmann::json to_json(const GraspReport& report);

/// The library's catalog of a generated library: every book's call number, title, author,
/// year (its call number's date) and height rounded up to the centimetre; neither its
/// thickness nor its mass, which a library's catalog does not record.
tasks::Catalog library_catalog(const scene::GeneratedLibrary& library);

/// The book's height as a library's catalog records it: in centimetres, rounded up (MARC 300).
int catalog_height_cm(const scene::GeneratedBook& book);

/// The book of `code` on the shelves of `library`, free or welded. @throws
/// lcc::InvalidCallNumber for a code that does not parse, InputError for a book not on any
/// shelf.
const scene::GeneratedBook& find_shelved_book(const scene::GeneratedLibrary& library, const std::string& code);
/// The same, and free. @throws as find_shelved_book, and InputError for a welded book.
const scene::GeneratedBook& find_book(const scene::GeneratedLibrary& library, const std::string& code);

/// The book's true task frame: x along the shelf to the right, y down, z into the shelf
/// (level), and the centre of its label's left edge.
struct BookFrame {
  Eigen::Vector3d x, y, z, edge;
  Eigen::Matrix3d axes() const;
};
BookFrame book_frame(const scene::GeneratedBook& book);

/// The set-up's goal is beyond the arm's reach from the base's placement: for a grasp, a
/// refusal (GraspFailure::refused_out_of_reach) rather than an error.
class OutOfReachError : public InputError {
 public:
  using InputError::InputError;
};

/// The sideways error (m) of a seed's set-up: uniform in [-setup_error, setup_error].
double setup_offset(std::uint64_t seed, double setup_error);

/// The set-up's arrival errors of a seed (scene::ArrivalErrors): the base's x, y (m) and yaw
/// (rad) and the camera's height (m), each uniform in +-its setting.
Eigen::Vector4d arrival_error(std::uint64_t seed, const scene::ArrivalErrors& errors);

/// Where place_robot stands the base: the arm's mount `standoff` (m) behind the tcp of the
/// approach to the book that starts pitched `approach_pitch` (rad) with the nails' tip
/// `tip_above_label` (m) above the label's edge, horizontally (tasks::ShelfStand). The
/// defaults are the middle shelves' stand.
struct StandPlacement {
  double standoff = tasks::ReachOptions{}.standoff;
  double approach_pitch = controllers::ApproachGeometry{}.pitch;
  double tip_above_label = controllers::ApproachGeometry{}.tip_above_label;
  double start_gap = controllers::ApproachGeometry{}.start_gap;  ///< m, the approach's start from the spines
  double mount_forward = tasks::ReachOptions{}.mount_forward;    ///< m, the arm's mount ahead of the base's centre
};

/// Teleports the simulated robot, not yet started, so that its arm frame `frame` (the tcp or
/// the camera) is at `world_T_goal`, the base square to `book` at `stand`, the jaws open
/// `width` (m). Then the base is moved by `base_error` (x, y m, yaw rad; the arm's joints
/// stay) and its odometry reads where it was meant to stand: a search's arrival. Set-up, not
/// control.
/// @throws OutOfReachError when the arm cannot reach the goal.
void place_robot(sim::SimSession& session, const scene::GeneratedBook& book, const Eigen::Isometry3d& world_T_goal,
                 const std::string& frame, double width, const Eigen::Vector3d& base_error = Eigen::Vector3d::Zero(),
                 const StandPlacement& stand = {});

/// Watches one grasp of `book` in `session` and scores it. It reads the simulator only.
class GraspReferee final : public tasks::GraspTaskObserver {
 public:
  /// @throws as find_book.
  GraspReferee(std::shared_ptr<sim::SimSession> session, const std::string& book);

  const scene::GeneratedBook& book() const { return *book_; }
  /// The set-up: the robot, not yet started, standing where tasks::plan_shelf_stand puts it
  /// (with `reach`, the task's own options) for the height of the target's label (the library
  /// map's shelf), its camera before the
  /// label at the reading distance (0.30 m), tilted as the stand says, off sideways by
  /// `offset` (m); then the scene's arrival errors of the session's seed (robot.arrival): the
  /// camera's height off, the base off in position and yaw with the arm's joints as they
  /// were, the odometry unaware.
  /// @throws OutOfReachError when no stand reaches that label.
  void place_at_reading_view(double offset, const tasks::ReachOptions& reach = {});

  void on_approach_planned(const vision::PlaneEstimate& plane, const Eigen::Isometry3d& base_T_task) override;
  void on_approach_reached() override;
  void on_grasp_start(const cv::Mat& first_view) override;
  void on_cycle(const controllers::GraspSample& sample, const cv::Mat* frame) override;

  /// The episode scored against the truth.
  GraspReport score(const tasks::GraspTaskResult& episode) const;

 private:
  void log_servo_against_truth(const controllers::GraspSample& s) const;
  void log_nails_against_truth(const controllers::GraspSample& s) const;
  void record_contact();
  void note_welded_contacts();

  std::shared_ptr<sim::SimSession> session_;
  const scene::GeneratedBook* book_ = nullptr;
  BookFrame frame_;
  int target_body_ = -1;
  int tcp_site_ = -1;
  std::vector<std::string> unsettled_books_;
  std::vector<std::pair<int, Eigen::Vector3d>> others_;      // every other free book's body and start
  std::map<int, const scene::GeneratedBook*> welded_geoms_;  // the touchable welded books' geoms
  std::set<std::string> welded_touched_;
  bool contact_seen_ = false;
  std::optional<double> lateral_error_at_contact_mm_;
  std::optional<double> book_lean_deg_;
  std::optional<double> roll_error_at_contact_deg_;
  std::optional<Eigen::Isometry3d> tcp_T_book_gripped_;
  controllers::GraspPhase last_phase_ = controllers::GraspPhase::reach;
  int cycle_ = 0;
};

}  // namespace librarian::evaluation

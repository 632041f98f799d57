#pragma once
/// @file
/// The search's eyes on the robot (search::ShelfViewer over hal::Robot): for a view of a
/// shelf, the base stands before it where the arm's reading posture for the shelf's height
/// puts the camera at the reading distance (tasks::plan_shelf_stand), the camera is aligned
/// with the books' plane, and the labels are segmented and read against the catalog
/// (read_shelf_view). Where each label stands along the shelf comes from the camera's pose on
/// the map and the aligned view's depth. A sweep is a row of such views along the shelf.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "librarian/hal/robot.h"
#include "librarian/kinematics/arm_model.h"
#include "librarian/library/library_description.h"
#include "librarian/search/shelf_viewer.h"
#include "librarian/tasks/base_motion.h"
#include "librarian/tasks/catalog.h"
#include "librarian/tasks/reach_planning.h"
#include "librarian/tasks/shelf_reading.h"
#include "librarian/vision/ocr_engine.h"

namespace librarian::tasks {

struct RobotShelfViewerOptions {
  /// How a view is read. Its closer looks are taken only where the search asks for one
  /// (look_closer): a view and a sweep read what the aligned view shows. They come no nearer
  /// than 0.22 m: a reading posture's nail tips stand 0.163 m ahead of the camera.
  ShelfReadingOptions reading = default_reading();
  ReachOptions reach;
  /// m, a label's centre above the board its book stands on: where a library pastes its
  /// labels (a few centimetres up the spine). In [0, 0.3].
  double label_above_board = 0.04;
  /// m, a label's width, to centre views on labels. In (0, 0.1].
  double label_width = 0.03;
  /// Fraction of a view's width the next view of a sweep moves on: less than 1 overlaps
  /// them, so that a label cut by one view's edge is whole in the next. In (0, 1].
  double sweep_step = 0.7;
  /// m between the books and the tool's tip, in either posture, where the arm changes posture
  /// (to another shelf's): the base backs off that far first, so that the nails do not sweep
  /// through a shelf. In [0, 1].
  double retreat = 0.15;
  /// m, the lowest label height read, in [0, 2]. Lower shelves are out of sight even where a
  /// reading stand reaches them (can_view). The UJI bookcase's bottom shelf (labels 0.14 m
  /// up) has no stand; the one above it (0.41 m) is read from above, the camera tilted down
  /// by its stand's tilt.
  double min_label_height = 0.3;
  /// rad, the arm's posture while the base drives from one bookcase to another, or carries a
  /// book (S1..W2): folded over the base, every frame within its disc.
  Eigen::VectorXd travel_posture = default_travel_posture();

  static Eigen::VectorXd default_travel_posture();
  static ShelfReadingOptions default_reading();
};

/// @throws InputError naming the field out of range.
void check_robot_shelf_viewer_options(const RobotShelfViewerOptions& options);

/// Whether a viewer with `options` reads labels `label_height` (m) above the floor: at least
/// min_label_height up, with a reading stand (plan_shelf_stand) for them.
bool labels_in_sight(const kinematics::ArmModel& arm, double label_height, const RobotShelfViewerOptions& options);

/// What the looks cost.
struct ViewerCosts {
  int views = 0;         ///< views read, closer looks included
  int camera_moves = 0;  ///< arm moves to a reading posture
  int base_moves = 0;
  double base_travel = 0.0;  ///< m
  int ocr_calls = 0;
  double ocr_milliseconds = 0.0;
  std::vector<std::string> notes;  ///< views that failed, and why
};

class RobotShelfViewer final : public search::ShelfViewer {
 public:
  /// Every reference must outlive this. @throws InputError for options out of range.
  RobotShelfViewer(hal::Robot& robot, const kinematics::ArmModel& arm, const library::LibraryDescription& library,
                   const Catalog& catalog, vision::OcrEngine& engine, BaseMover& mover,
                   const RobotShelfViewerOptions& options = {});

  std::vector<search::SeenLabel> view(const search::ShelfPlace& place, double from) override;
  void sweep(const search::ShelfPlace& place, double from, double to,
             const std::function<bool(const search::SeenLabel&)>& on_label) override;
  search::SeenLabel look_closer(const search::ShelfPlace& place, const search::SeenLabel& label) override;
  double now() const override;
  /// A shelf whose labels stand at least min_label_height up, with a reading stand for them.
  bool can_view(const search::ShelfPlace& place) const override;

  /// Whether the shelf's reading stand looks down on its labels (a shelf below the arm's
  /// square view). Such views keep their distance: a closer look, or the grasp's approach,
  /// would bring the tool, which hangs below the camera, into the board under the labels.
  bool read_from_above(const search::ShelfPlace& place) const;
  /// Stands before `place` with the camera centred on `position` (m along it) at the reading
  /// distance, level as the shelf's stand says: the grasp's start. False (with a note) when
  /// no stand reaches the shelf or a move fails.
  bool stand_before(const search::ShelfPlace& place, double position);
  /// Backs the base straight off the bookcase of the last view until the tool is clear of it,
  /// then folds the arm to the travel posture: before the base drives elsewhere. False (with a
  /// note) when a move fails.
  bool step_back_and_fold();
  /// m of shelf one view shows.
  double view_width() const;
  const ViewerCosts& costs() const { return costs_; }
  /// Shows `observer` every image the views grab, named by place and view; nullptr: none.
  /// It must outlive this, or be reset.
  void set_observer(ShelfReadingObserver* observer) { observer_ = observer; }

 private:
  const library::Bookcase& bookcase(const std::string& id) const;
  std::vector<search::SeenLabel> read_here(const search::ShelfPlace& place, bool closer_looks);
  void note(std::string text);
  bool move_arm(const search::ShelfPlace& place, const ShelfStand& stand);
  bool move_base(const search::ShelfPlace& place, const hal::Pose2d& to, double forward, double yaw);
  double reach_of(const Eigen::VectorXd& posture) const;
  double sweep_reach(const Eigen::VectorXd& from, const Eigen::VectorXd& to) const;
  double distance_to_front(const library::Bookcase& bookcase, const hal::Pose2d& pose) const;
  bool leave_bookcase(const search::ShelfPlace& place);
  bool fold(const std::string& next);
  double along_shelf(const search::ShelfPlace& place, const Eigen::Vector3d& map_point) const;

  hal::Robot& robot_;
  const kinematics::ArmModel& arm_;
  const library::LibraryDescription& library_;
  const Catalog& catalog_;
  vision::OcrEngine& engine_;
  BaseMover& mover_;
  RobotShelfViewerOptions options_;
  ViewerCosts costs_;
  ShelfReadingObserver* observer_ = nullptr;
  std::optional<ShelfStand> stand_for(const search::ShelfPlace& place) const;

  mutable std::map<long, std::optional<ShelfStand>> stands_;  // by label height in mm
  double view_tilt_ = 0.0;                                    // rad, the last stand's
  std::string last_bookcase_;                                 // of the last stand
  std::optional<long> posture_height_mm_;                     // the label height the arm's posture is for
};

}  // namespace librarian::tasks

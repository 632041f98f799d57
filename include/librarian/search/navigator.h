#pragma once
/// @file
/// The base's navigation from its odometry and laser alone: localization on the library map,
/// a path planned on the map's grid, followed with a stop for whatever the laser sees in the
/// way (a person in the aisle), and a new path around it when it stays there.

#include <optional>
#include <string>
#include <vector>

#include "librarian/hal/laser_scan.h"
#include "librarian/hal/mobile_base.h"
#include "librarian/search/localization.h"
#include "librarian/search/occupancy_grid.h"
#include "librarian/search/path_follower.h"
#include "librarian/search/path_planner.h"

namespace librarian::search {

struct NavigationOptions {
  PlannerOptions planner;
  FollowerOptions follower;
  LocalizationOptions localization;
  /// m ahead of the base's edge: a return nearer than this in the corridor the base sweeps
  /// stops it. In [0.1, 3].
  double stop_distance = 0.5;
  /// m beyond the base's radius, all round: a return of something the map does not have this
  /// near stops the base, whichever way it drives. In [0, 1].
  double safety_margin = 0.15;
  /// s the way stays blocked before a path around what blocks it is planned. In [0, 60].
  double replan_after = 2.0;
  /// m, the radius of the discs the laser's unmapped returns become for a new path, in [0.05, 1].
  double obstacle_radius = 0.15;
  /// m of path left within which every scan also refines the belief by matching it to the map
  /// (Localization::refine). In [0, 10].
  double refine_within = 0.5;
  /// m and rad the odometry must move before a scan weighs the particles again.
  double update_distance = 0.02;
  double update_turn = 0.02;
};

/// @throws InputError naming the field out of range.
void check_navigation_options(const NavigationOptions& options);

enum class NavigationState {
  driving,  ///< following the path
  blocked,  ///< stopped: something the map does not have is in the way
  arrived,  ///< at the goal, within the follower's tolerances
  no_path,  ///< no way to the goal from here
};

const char* to_string(NavigationState state);

/// One cycle's outcome.
struct NavigationStep {
  NavigationState state = NavigationState::driving;
  hal::Twist2d command;  ///< base frame, to send this cycle
  hal::Pose2d belief;    ///< where the base believes it is
};

class Navigator {
 public:
  /// Starts believing the base is at `start` on `map` (the map must outlive this) and that
  /// the odometry reads `odometry` there. @throws InputError for options out of range.
  Navigator(const OccupancyGrid& map, const hal::Pose2d& start, const hal::Pose2d& odometry,
            const NavigationOptions& options = {});

  /// Plans the way from the current belief to `goal`; false (state no_path) when there is none.
  bool go_to(const hal::Pose2d& goal);
  /// One control cycle of `period` s: the odometry's pose now and, when a new one came, the
  /// laser's scan.
  NavigationStep step(const hal::Pose2d& odometry, const hal::LaserScan* scan, double period);

  hal::Pose2d belief() const { return localization_.estimate(); }
  NavigationState state() const { return state_; }
  /// m of path planned, over every plan.
  double planned_length() const { return planned_length_; }
  int replans() const { return replans_; }

 private:
  // why the way is blocked: something in the corridor ahead, or (nearest) something at arm's
  // length the base would drive nearer to
  struct Blockage {
    bool corridor = false;
    std::optional<library::Point2> near;
    bool any() const { return corridor || near.has_value(); }
  };
  Blockage blocked_by(const hal::LaserScan& scan, const hal::Pose2d& belief) const;
  hal::Twist2d step_back_from(const library::Point2& near, const hal::Pose2d& belief) const;
  std::vector<library::Point2> unmapped_returns(const hal::LaserScan& scan, const hal::Pose2d& belief) const;
  bool plan_around(const hal::LaserScan& scan, const hal::Pose2d& belief);

  const OccupancyGrid& map_;
  NavigationOptions options_;
  Localization localization_;
  hal::Pose2d last_odometry_;
  hal::Pose2d moved_since_update_;
  std::optional<hal::Pose2d> goal_;
  std::optional<PathFollower> follower_;
  NavigationState state_ = NavigationState::arrived;
  double blocked_for_ = 0.0;
  bool way_blocked_ = false;  // the last scan's verdict
  Blockage blockage_;         // and why
  double planned_length_ = 0.0;
  int replans_ = 0;
};

}  // namespace librarian::search

#pragma once
/// @file
/// People walking in the simulated library: each scene::Person's mocap body moved along its
/// path, step by step, on the simulation's side only.

#include <vector>

#include <mujoco/mujoco.h>
#include <Eigen/Core>

#include "librarian/scene/scene_description.h"

namespace librarian::sim {

/// Walks the people of a scene. The model must have their mocap bodies, `person<i>`
/// (scene::write_mjcf writes them).
class PeopleWalker {
 public:
  /// @throws InputError when the model lacks a person's mocap body.
  PeopleWalker(const mjModel* model, std::vector<scene::Person> people);

  /// Puts each person where it is now into `data`'s mocap poses.
  void place(mjData* data) const;
  /// Advances every person by `dt` seconds and places them. `base` is the robot base's centre
  /// on the map (m), which a person keeps away from.
  void step(mjData* data, double dt, const Eigen::Vector2d& base);

  std::size_t size() const { return walkers_.size(); }
  /// Where person `i` stands now (m, map x y).
  Eigen::Vector2d position(std::size_t i) const;

 private:
  struct Walker {
    scene::Person person;
    int mocap = -1;
    double length = 0.0;  // m, of the path
    double along = 0.0;   // m from the path's start
    double direction = 1.0;
    double pause_left = 0.0;  // s
    double waited = 0.0;      // s, waiting for the robot
  };
  static Eigen::Vector2d point_at(const scene::Person& person, double along);
  static void walk(Walker& w, double dt, const Eigen::Vector2d& base);

  std::vector<Walker> walkers_;
};

}  // namespace librarian::sim

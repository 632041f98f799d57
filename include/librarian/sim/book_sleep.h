#pragma once

#include <mujoco/mujoco.h>

#include <vector>

namespace librarian::sim {

/// Free books that sleep until something awake touches them.
///
/// A book asleep is held where it was generated and takes part in no contact but with what is
/// awake (the robot, a book awake), so MuJoCo spends nothing on the hundreds of books nothing
/// disturbs. A contact with a body that is awake wakes it; from the next step on it is a free
/// body like any other, for the rest of the run. A book that starts leaning on a neighbour
/// starts awake (its rest is the physics'), and so wakes the neighbour it leans on.
///
/// The model says which bodies sleep (written for scene::PhysicsSettings::sleep): each one's
/// body_user[0] numbers it 1..n and body_user[1] is 1 when it starts awake. The flags live in
/// the run's mjData::userdata ([0] a mark, [k] sleeper k asleep), so runs on one model sleep
/// apart and the filter that reads them needs nothing else.
class BookSleep {
 public:
  explicit BookSleep(const mjModel* model);

  /// False for a model with no sleepers: every call is then a no-op.
  bool enabled() const { return !sleepers_.empty(); }
  /// Sleepers asleep but those that start awake; after mj_makeData or mj_resetData.
  void reset(mjData* data) const;
  /// After a step: wakes each sleeper that touches a body awake, then holds the others where
  /// they were generated (at rest).
  void after_step(mjData* data) const;
  int asleep_count(const mjData* data) const;
  bool is_asleep(const mjData* data, int body) const;

 private:
  struct Sleeper {
    int body = 0;
    int qpos = 0;
    int dof = 0;
    bool starts_awake = false;
  };
  const mjModel* model_;
  std::vector<Sleeper> sleepers_;  ///< sleeper k is sleepers_[k - 1]
};

/// MuJoCo 2.2.2's contact filter (mjcb_contactfilter) with asleep bodies kept out of contact
/// with each other and with everything static. For a model with no sleepers it is MuJoCo's
/// built-in filter. Installed for the process by the first BookSleep of a model with sleepers;
/// throws RuntimeError when another contact filter is installed.
int sleep_contact_filter(const mjModel* model, mjData* data, int geom1, int geom2);

}  // namespace librarian::sim

#pragma once

#include <mujoco/mujoco.h>

#include <vector>

namespace librarian::sim {

/// Free books that sleep until something awake touches them.
///
/// A book asleep is held where it was generated and takes part in no contact but with what is
/// awake (the robot, a book awake), so MuJoCo spends nothing on the hundreds of books nothing
/// disturbs. A contact with a body that is awake wakes it at the start of that step, and it is
/// a free body like any other for the rest of the run. A book that starts leaning on a neighbour
/// starts awake (its rest is the physics'), and so wakes the neighbour it leans on.
///
/// A book asleep is held at its rest: where it was generated, sunk into its board as far as
/// MuJoCo's soft contacts sink a book at rest (the same for every book standing upright:
/// scene::kBookRestSink, where welded books stand too; the tests check it against
/// measure_rest_sink). Woken, it then bears on its board at once, as one that had been awake
/// all along.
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
  /// After mj_step1: wakes each sleeper touched by a body awake, and returns how many woke.
  /// While it returns more than 0, mj_step1 again: the woken then take their part (their
  /// board, their neighbours) in the step in which they are first touched.
  int wake_touched(mjData* data) const;
  /// After mj_step2: puts the sleepers still asleep back at their rest.
  void hold_asleep(mjData* data) const;
  /// The first half of a step: mj_step1, run again while wake_touched wakes a sleeper. The
  /// controls for the step are set after it.
  void step1(mjData* data) const;
  /// The second half: mj_step2, then hold_asleep.
  void step2(mjData* data) const;
  /// mj_step with the above, for runs with no control between mj_step1 and mj_step2.
  void step(mjData* data) const;
  int asleep_count(const mjData* data) const;
  bool is_asleep(const mjData* data, int body) const;
  /// m: how far the model's contacts sink a book upright into its board at rest, measured
  /// with the first upright sleeper alone awake for 0.3 s in a scratch run (what
  /// scene::kBookRestSink must agree with). @throws InputError with no upright sleeper,
  /// RuntimeError when the book does not come to rest on a board.
  double measure_rest_sink() const;

 private:
  void hold(mjData* data, std::size_t sleeper) const;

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

#include "librarian/sim/book_sleep.h"

#include <algorithm>
#include <memory>
#include <mutex>

#include <spdlog/spdlog.h>

#include "librarian/common/error.h"
#include "librarian/scene/mjcf_writer.h"

namespace librarian::sim {
namespace {

// userdata[0] of a run whose sleepers are set up: a filter reads flags only under it
constexpr mjtNum kSleepMark = 27182818.0;

int sleeper_number(const mjModel* m, int body) {
  return m->nuser_body >= 2 ? static_cast<int>(m->body_user[body * m->nuser_body]) : 0;
}

bool sleeping_run(const mjModel* m, const mjData* d) { return m->nuserdata > 0 && d->userdata[0] == kSleepMark; }

// asleep, or static: what an asleep body may not touch
bool idle(const mjModel* m, const mjData* d, int body) {
  const int weld = m->body_weldid[body];
  if (weld == 0) return true;
  const int k = sleeper_number(m, weld);
  return k > 0 && k < m->nuserdata && d->userdata[k] != 0.0;
}

// mj_contactFilter of MuJoCo 2.2.2 (engine_collision_driver.c), which a user filter replaces
bool builtin_rejects(const mjModel* m, int g1, int g2) {
  if (!(m->geom_contype[g1] & m->geom_conaffinity[g2]) && !(m->geom_contype[g2] & m->geom_conaffinity[g1])) {
    return true;
  }
  const int weld1 = m->body_weldid[m->geom_bodyid[g1]];
  const int weld2 = m->body_weldid[m->geom_bodyid[g2]];
  if (weld1 == weld2) return true;
  const bool filter_parent = !(m->opt.disableflags & mjDSBL_FILTERPARENT) && weld1 != 0 && weld2 != 0;
  const int parent1 = m->body_weldid[m->body_parentid[weld1]];
  const int parent2 = m->body_weldid[m->body_parentid[weld2]];
  return filter_parent && (weld1 == parent2 || weld2 == parent1);
}

void install_filter() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (mjcb_contactfilter != nullptr && mjcb_contactfilter != &sleep_contact_filter) {
      throw RuntimeError("sleeping books need MuJoCo's contact filter, and another one is installed");
    }
    mjcb_contactfilter = &sleep_contact_filter;
  });
}

}  // namespace

int sleep_contact_filter(const mjModel* m, mjData* d, int geom1, int geom2) {
  if (builtin_rejects(m, geom1, geom2)) return 1;
  if (!sleeping_run(m, d)) return 0;
  return idle(m, d, m->geom_bodyid[geom1]) && idle(m, d, m->geom_bodyid[geom2]) ? 1 : 0;
}

BookSleep::BookSleep(const mjModel* model) : model_(model) {
  const mjModel* m = model_;
  for (int b = 1; b < m->nbody; ++b) {
    const int k = sleeper_number(m, b);
    if (k <= 0) continue;
    if (k >= m->nuserdata || m->body_jntnum[b] != 1 || m->jnt_type[m->body_jntadr[b]] != mjJNT_FREE) {
      throw InputError("MuJoCo model: body '" + std::string(mj_id2name(m, mjOBJ_BODY, b)) +
                       "' is marked to sleep (user) but is not a free body with room in nuserdata");
    }
    Sleeper s;
    s.body = b;
    s.qpos = m->jnt_qposadr[m->body_jntadr[b]];
    s.dof = m->jnt_dofadr[m->body_jntadr[b]];
    s.starts_awake = m->body_user[b * m->nuser_body + 1] != 0.0;
    if (static_cast<int>(sleepers_.size()) < k) sleepers_.resize(static_cast<std::size_t>(k));
    sleepers_[static_cast<std::size_t>(k - 1)] = s;
  }
  for (std::size_t i = 0; i < sleepers_.size(); ++i) {
    if (sleepers_[i].body == 0) throw InputError("MuJoCo model: no body is sleeper " + std::to_string(i + 1));
  }
  if (enabled()) install_filter();
}

// one upright sleeper alone awake in a scratch run, everything else held where the model has
// it, until it rests on its board
double BookSleep::measure_rest_sink() const {
  const mjModel* m = model_;
  const auto upright =
      std::find_if(sleepers_.begin(), sleepers_.end(), [](const Sleeper& s) { return !s.starts_awake; });
  if (upright == sleepers_.end()) throw InputError("MuJoCo model: no upright book sleeps, none to rest");
  std::unique_ptr<mjData, void (*)(mjData*)> scratch(mj_makeData(m), mj_deleteData);
  mjData* d = scratch.get();
  reset(d);
  d->userdata[upright - sleepers_.begin() + 1] = 0.0;
  mj_forward(m, d);
  constexpr double kSettle = 0.3;  // s, some ten time constants of the default contact
  while (d->time < kSettle) {
    step(d);
    for (int i = 0; i < m->nq; ++i) {
      if (i < upright->qpos || i >= upright->qpos + 7) d->qpos[i] = m->qpos0[i];
    }
    for (int i = 0; i < m->nv; ++i) {
      if (i < upright->dof || i >= upright->dof + 6) d->qvel[i] = 0.0;
    }
  }
  const double sink = m->qpos0[upright->qpos + 2] - d->qpos[upright->qpos + 2];
  if (!(sink >= 0.0 && sink < 0.002)) {
    throw RuntimeError("MuJoCo model: a sleeping book sank " + std::to_string(sink * 1000.0) +
                       " mm into its board at rest; books must start resting on their boards");
  }
  return sink;
}

void BookSleep::hold(mjData* d, std::size_t i) const {
  const Sleeper& s = sleepers_[i];
  std::copy(model_->qpos0 + s.qpos, model_->qpos0 + s.qpos + 7, d->qpos + s.qpos);
  if (!s.starts_awake) d->qpos[s.qpos + 2] -= scene::kBookRestSink;
  std::fill(d->qvel + s.dof, d->qvel + s.dof + 6, 0.0);
}

void BookSleep::reset(mjData* d) const {
  if (!enabled()) return;
  d->userdata[0] = kSleepMark;
  for (std::size_t i = 0; i < sleepers_.size(); ++i) {
    d->userdata[i + 1] = sleepers_[i].starts_awake ? 0.0 : 1.0;
    if (!sleepers_[i].starts_awake) hold(d, i);
  }
}

int BookSleep::wake_touched(mjData* d) const {
  if (!enabled()) return 0;
  const mjModel* m = model_;
  // the filter let through only pairs with one awake: an asleep body in one is touched
  int woken = 0;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (c.exclude != 0) continue;  // in a gap: not touching
    const int b1 = m->body_weldid[m->geom_bodyid[c.geom1]];
    const int b2 = m->body_weldid[m->geom_bodyid[c.geom2]];
    for (const auto& [asleep, other] : {std::pair{b1, b2}, {b2, b1}}) {
      if (!is_asleep(d, asleep) || idle(m, d, other)) continue;
      d->userdata[sleeper_number(m, asleep)] = 0.0;
      ++woken;
      spdlog::debug("t {:.3f} s: {} wakes, touched by {}", d->time, mj_id2name(m, mjOBJ_BODY, asleep),
                    mj_id2name(m, mjOBJ_BODY, other));
    }
  }
  return woken;
}

void BookSleep::hold_asleep(mjData* d) const {
  if (!enabled()) return;
  for (std::size_t i = 0; i < sleepers_.size(); ++i) {
    if (d->userdata[i + 1] != 0.0) hold(d, i);
  }
}

void BookSleep::step1(mjData* d) const {
  mj_step1(model_, d);
  while (wake_touched(d) > 0) mj_step1(model_, d);
}

void BookSleep::step2(mjData* d) const {
  mj_step2(model_, d);
  hold_asleep(d);
}

void BookSleep::step(mjData* d) const {
  step1(d);
  step2(d);
}

int BookSleep::asleep_count(const mjData* d) const {
  if (!enabled() || !sleeping_run(model_, d)) return 0;
  int count = 0;
  for (std::size_t i = 0; i < sleepers_.size(); ++i) count += d->userdata[i + 1] != 0.0 ? 1 : 0;
  return count;
}

bool BookSleep::is_asleep(const mjData* d, int body) const {
  if (!enabled() || !sleeping_run(model_, d) || body <= 0 || body >= model_->nbody) return false;
  const int k = sleeper_number(model_, body);
  return k > 0 && d->userdata[k] != 0.0;
}

}  // namespace librarian::sim

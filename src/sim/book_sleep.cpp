#include "librarian/sim/book_sleep.h"

#include <algorithm>
#include <mutex>

#include "librarian/common/error.h"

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

void BookSleep::reset(mjData* d) const {
  if (!enabled()) return;
  d->userdata[0] = kSleepMark;
  for (std::size_t i = 0; i < sleepers_.size(); ++i) d->userdata[i + 1] = sleepers_[i].starts_awake ? 0.0 : 1.0;
}

void BookSleep::after_step(mjData* d) const {
  if (!enabled()) return;
  const mjModel* m = model_;
  // contacts of this step's start: an asleep body touching one awake wakes (the filter let
  // through only such pairs and pairs of awake bodies)
  std::vector<int> woken;
  for (int i = 0; i < d->ncon; ++i) {
    const int b1 = m->body_weldid[m->geom_bodyid[d->contact[i].geom1]];
    const int b2 = m->body_weldid[m->geom_bodyid[d->contact[i].geom2]];
    if (is_asleep(d, b1) && !idle(m, d, b2)) woken.push_back(sleeper_number(m, b1));
    if (is_asleep(d, b2) && !idle(m, d, b1)) woken.push_back(sleeper_number(m, b2));
  }
  for (std::size_t i = 0; i < sleepers_.size(); ++i) {
    if (d->userdata[i + 1] == 0.0) continue;
    const Sleeper& s = sleepers_[i];
    std::copy(m->qpos0 + s.qpos, m->qpos0 + s.qpos + 7, d->qpos + s.qpos);
    std::fill(d->qvel + s.dof, d->qvel + s.dof + 6, 0.0);
  }
  for (const int k : woken) d->userdata[k] = 0.0;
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

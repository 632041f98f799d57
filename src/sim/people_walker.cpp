#include "librarian/sim/people_walker.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "librarian/common/error.h"

namespace librarian::sim {

PeopleWalker::PeopleWalker(const mjModel* model, std::vector<scene::Person> people) {
  for (std::size_t i = 0; i < people.size(); ++i) {
    const std::string name = fmt::format("person{}", i);
    const int body = mj_name2id(model, mjOBJ_BODY, name.c_str());
    if (body < 0 || model->body_mocapid[body] < 0) {
      throw InputError(fmt::format("the world model has no mocap body '{}' for the scene's person {}", name, i));
    }
    Walker w;
    w.person = std::move(people[i]);
    w.mocap = model->body_mocapid[body];
    for (std::size_t k = 1; k < w.person.path.size(); ++k) {
      const auto& a = w.person.path[k - 1];
      const auto& b = w.person.path[k];
      w.length += std::hypot(b[0] - a[0], b[1] - a[1]);
    }
    w.along = std::clamp(w.person.start, 0.0, w.length);
    walkers_.push_back(std::move(w));
  }
}

Eigen::Vector2d PeopleWalker::point_at(const scene::Person& person, double along) {
  for (std::size_t k = 1; k < person.path.size(); ++k) {
    const Eigen::Vector2d a(person.path[k - 1][0], person.path[k - 1][1]);
    const Eigen::Vector2d b(person.path[k][0], person.path[k][1]);
    const double segment = (b - a).norm();
    if (along <= segment || k + 1 == person.path.size()) {
      return segment > 0.0 ? a + (b - a) * std::min(along / segment, 1.0) : a;
    }
    along -= segment;
  }
  return {person.path.back()[0], person.path.back()[1]};
}

Eigen::Vector2d PeopleWalker::position(std::size_t i) const { return point_at(walkers_[i].person, walkers_[i].along); }

void PeopleWalker::place(mjData* data) const {
  for (std::size_t i = 0; i < walkers_.size(); ++i) {
    const Eigen::Vector2d at = position(i);
    double* pos = data->mocap_pos + 3 * walkers_[i].mocap;
    pos[0] = at.x();
    pos[1] = at.y();
    pos[2] = 0.0;
  }
}

void PeopleWalker::walk(Walker& w, double dt, const Eigen::Vector2d& base) {
  if (w.pause_left > 0.0) {
    w.pause_left -= dt;
    return;
  }
  double next = w.along + w.direction * w.person.speed * dt;
  bool at_end = false;
  if (next <= 0.0 || next >= w.length) {
    next = std::clamp(next, 0.0, w.length);
    at_end = true;
  }
  // a polite person does not step toward the robot's base within keep_away: it waits, and
  // turns back when its patience runs out
  const double now_apart = (point_at(w.person, w.along) - base).norm();
  const double next_apart = (point_at(w.person, next) - base).norm();
  if (next_apart < w.person.keep_away && next_apart < now_apart) {
    w.waited += dt;
    if (w.waited > w.person.patience) {
      w.direction = -w.direction;
      w.waited = 0.0;
    }
    return;
  }
  w.waited = 0.0;
  w.along = next;
  if (at_end) {
    w.direction = next <= 0.0 ? 1.0 : -1.0;
    w.pause_left = w.person.pause;
  }
}

void PeopleWalker::step(mjData* data, double dt, const Eigen::Vector2d& base) {
  for (Walker& w : walkers_) walk(w, dt, base);
  place(data);
}

}  // namespace librarian::sim

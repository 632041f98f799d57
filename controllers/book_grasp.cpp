#include "librarian/controllers/book_grasp.h"

#include <algorithm>
#include <cmath>

#include "librarian/common/error.h"

namespace librarian::controllers {
namespace {

// force-controlled axes: the caller follows the twist without a position reference on them
Eigen::Matrix<double, 6, 1> compliant(std::initializer_list<int> axes) {
  Eigen::Matrix<double, 6, 1> mask = Eigen::Matrix<double, 6, 1>::Zero();
  for (int a : axes) mask[a] = 1.0;
  return mask;
}

void require(bool condition, const std::string& what) {
  if (!condition) throw InputError("grasp parameters: " + what);
}

// the ranges of GraspParameters, in the order they are checked
void check_forces_and_speeds(const GraspParameters& p) {
  require(p.right_nail.width_tolerance > 0.0, "right_nail.width_tolerance must be positive");
  require(p.right_nail.seam_zone >= 0.0 && p.right_nail.pre_open_margin >= p.right_nail.seam_zone,
          "right_nail.seam_zone must not be negative and right_nail.pre_open_margin must be at least as large");
  require(p.push.law.desired_force > 0.0 && p.push.law.gain > 0.0 && p.push.law.max_speed > 0.0,
          "push.law's force, gain and speed must be positive");
  require(p.push.free_force < p.push.blocked_force, "push.free_force must be below push.blocked_force");
  require(p.reach.contact_force > p.push.free_force, "reach.contact_force must be above push.free_force");
  require(p.push.blocked_force < p.push.law.desired_force, "push.blocked_force must be below the desired force");
  require(p.push.left_nail_depth > 0.0 && p.push.both_nails_depth > p.push.left_nail_depth,
          "the nail depths must be positive and increasing");
  require(p.slide.speed > 0.0 && p.extraction.lift_speed > 0.0 && p.right_nail.open_speed > 0.0 &&
              p.push.insert_speed > 0.0 && p.extraction.pull_speed > 0.0 && p.extraction.pull_out_speed > 0.0 &&
              p.extraction.close_speed > 0.0,
          "speeds must be positive");
  require(p.extraction.grip_force > 0.0 && p.limits.max_force > 0.0 && p.limits.max_torque > 0.0,
          "grip force and limits must be positive");
  require(p.limits.phase_timeout > 0.0 && p.extraction.settle_time > 0.0 && p.extraction.settle_speed > 0.0 &&
              p.extraction.hold_time >= 0.0,
          "timeouts and the settling speed must be positive");
  require(p.reach.free_speed >= p.push.law.max_speed && p.reach.servo_speed >= p.push.law.max_speed,
          "reach.free_speed and reach.servo_speed must be at least the force law's speed");
  require(p.reach.level_rate > 0.0 && p.reach.level_deceleration > 0.0 && p.reach.contact_cycles > 0,
          "levelling and contact counts must be positive");
}

void check_motions_and_slide(const GraspParameters& p) {
  const ExtractionParameters& x = p.extraction;
  require(x.first_pull > 0.0 && x.lift >= 0.0 && x.pull_out > 0.0 && x.retreat_distance > 0.0 && p.gripper.max_width > 0.0,
          "extraction distances and the gripper's width must be positive");
  require(p.limits.max_carry_torque > 0.0 && p.limits.max_payload > 0.0, "carrying limits must be positive");
  require(x.move_acceleration > 0.0 && x.regrasp_acceleration > 0.0 && x.pull_out_acceleration > 0.0 &&
              p.reach.deceleration > 0.0,
          "extraction.move_acceleration, regrasp_acceleration, pull_out_acceleration and reach.deceleration must be "
          "positive");
  require(p.push.acceleration > 0.0 && p.push.contact_zone >= 0.0 && p.push.contact_zone_speed > 0.0,
          "push.acceleration must be positive and push.contact_zone not negative");
  require(p.slide.max_side_force > 0.0 && p.slide.max_side_force < p.slide.speed / p.push.lateral_force_gain,
          "slide.max_side_force must be below the force at which the sideways admittance stops the slide");
  require(p.slide.first_dip_skip >= 0.0 && p.right_nail.drop_zone >= 0.0,
          "slide.first_dip_skip and right_nail.drop_zone must not be negative");
  require(p.right_nail.min_bare_strip > 0.0, "right_nail.min_bare_strip must be positive");
  require(p.slide.seam_speed > 0.0 && p.slide.seam_speed <= p.slide.speed && p.slide.seam_zone >= 0.0,
          "slide.seam_speed must be positive and at most slide.speed, slide.seam_zone not negative");
  require(p.slide.caught_force > 0.0 && p.slide.caught_force < p.slide.stall_force &&
              p.slide.stall_force < p.slide.max_side_force,
          "slide.caught_force must be positive and below slide.stall_force, and that below slide.max_side_force");
}

void check_wedge(const GraspParameters& p) {
  const WedgeParameters& w = p.wedge;
  require(p.push.gap_force > p.push.blocked_force && p.push.gap_force < w.max_force && p.push.gap_gain > 0.0,
          "push.gap_force must lie between the blocked force and the wedge's, and its gain be positive");
  require(w.max_force >= p.push.law.desired_force && w.max_force < p.limits.max_force && w.force_rate > 0.0 &&
              w.lean_force >= 0.0 && w.lean_force < p.slide.caught_force && w.depth > 0.0 && w.timeout > 0.0 &&
              w.max_side_force > p.slide.caught_force && w.parted_push > p.push.blocked_force && w.give_way > 0.0,
          "the wedge's force must lie between the force law's and the force limit, its lean below the seam's force");
}

}  // namespace

const char* to_string(GraspPhase phase) {
  switch (phase) {
    case GraspPhase::reach: return "reach";
    case GraspPhase::left_nail: return "left_nail";
    case GraspPhase::right_nail: return "right_nail";
    case GraspPhase::close: return "close";
    case GraspPhase::extract: return "extract";
    case GraspPhase::release: return "release";
    case GraspPhase::regrasp: return "regrasp";
    case GraspPhase::grip: return "grip";
    case GraspPhase::pull_out: return "pull_out";
    case GraspPhase::hold: return "hold";
    case GraspPhase::retreat: return "retreat";
    case GraspPhase::done: return "done";
    case GraspPhase::failed: return "failed";
  }
  return "unknown";
}

BookGrasp::BookGrasp(GraspParameters parameters, std::optional<double> recorded_width, std::optional<double> label_width)
    : p_(parameters), recorded_width_(recorded_width), max_slide_(parameters.slide.max_distance) {
  require(!recorded_width_ || (std::isfinite(*recorded_width_) && *recorded_width_ > 0.0),
          "the book's recorded width must be positive");
  require(!label_width || (std::isfinite(*label_width) && *label_width > 0.0), "the label's width must be positive");
  require(p_.slide.margin > 0.0, "slide.margin must be positive");
  check_forces_and_speeds(p_);
  check_motions_and_slide(p_);
  check_wedge(p_);
  if (recorded_width_ && label_width) {
    max_slide_ = std::min(max_slide_, std::max(*recorded_width_ - *label_width, 0.0) + p_.slide.margin);
    // the label is on the spine, about centred: its side is half the difference left of the
    // label's edge
    fast_slide_ = std::max(0.5 * (*recorded_width_ - *label_width) - p_.slide.seam_zone, 0.0);
    side_expected_ = true;
  }
  events_.push_back({0.0, GraspPhase::reach, "reach the book"});
}

double BookGrasp::toward_books(const GraspInputs& in, double speed, std::optional<double> expected_contact) {
  // in contact: the force law. Near where a spine was last felt, or where one is expected,
  // no faster than contact_zone_speed even when nothing pushes back; only clear of both at the
  // phase's speed. A nail that bounces off a spine must not come back at full speed, or the
  // push becomes a limit cycle of hard knocks that drives the book into the shelf
  if (push(in) > p_.push.blocked_force) blocked_z_ = std::max(blocked_z_.value_or(in.position.z()), in.position.z());
  const double z = in.position.z();
  const bool near_blocked = blocked_z_ && z < *blocked_z_ + p_.push.contact_zone;
  const bool near_expected = expected_contact && z > *expected_contact - p_.push.contact_zone &&
                             z < *expected_contact + p_.push.contact_zone;
  double v = near_blocked || near_expected ? std::min(speed, p_.push.contact_zone_speed) : speed;
  if (push(in) >= p_.push.free_force) {
    ForceLawParameters law = p_.push.law;
    law.max_speed = speed;
    v = force_law(push(in), law);
  }
  // and the speed toward the books rises at a bounded rate (it drops at once)
  return limit_z_speed(in, v, p_.push.acceleration, false);
}

namespace {

// toward a target `remaining` away at up to `speed`, braking at `deceleration` so it stops
// there (a proportional law's exponential tail took 0.8 s over the pull-out's last 5 cm)
double braking_speed(double remaining, double speed, double deceleration) {
  return std::copysign(std::min(speed, std::sqrt(2.0 * deceleration * std::abs(remaining))), remaining);
}

}  // namespace

double BookGrasp::limit_z_speed(const GraspInputs& in, double v, double acceleration, bool both_ways) {
  const double dt = in.time - forward_time_;
  const double step = acceleration * (dt > 0.0 && dt < 0.1 ? dt : 0.002);
  if (v > forward_speed_ + step) v = forward_speed_ + step;
  if (both_ways && v < forward_speed_ - step) v = forward_speed_ - step;
  forward_speed_ = v;
  forward_time_ = in.time;
  return v;
}

double BookGrasp::nail_lead() const {
  const double a = std::abs(contact_pitch_);
  return p_.gripper.left_nail_lead * std::cos(a) + p_.gripper.nail_half_height * std::sin(a);
}

void BookGrasp::level(const GraspInputs& in, Twist& twist) const {
  // w about the tool's x turns its axis toward the task's z; about the tip, the tcp also moves.
  // The tool's x and its down lie in the task's x-y plane, turned by the roll
  const Eigen::Vector3d tool_x(std::cos(in.roll), std::sin(in.roll), 0.0);
  const Eigen::Vector3d down(-std::sin(in.roll), std::cos(in.roll), 0.0);
  const Eigen::Vector3d w = braking_speed(in.pitch, p_.reach.level_rate, p_.reach.level_deceleration) * tool_x;
  const Eigen::Vector3d axis_of_tool = std::sin(in.pitch) * down + std::cos(in.pitch) * Eigen::Vector3d::UnitZ();
  twist.head<3>() += w.cross(-p_.gripper.left_nail_lead * axis_of_tool);
  twist[axis::wx] = w.x();
  twist[axis::wy] = w.y();
}

void BookGrasp::enter(GraspPhase phase, double time, std::string note) {
  phase_ = phase;
  push_offset_ = 0.0;
  phase_start_ = time;
  phase_fresh_ = true;
  settled_since_ = -1.0;
  opening_ = false;
  touching_cycles_ = 0;
  events_.push_back({time, phase, std::move(note)});
}

void BookGrasp::fail(const std::string& reason, double time) {
  if (failure_.empty()) failure_ = reason;
  enter(GraspPhase::retreat, time, reason);
}

void BookGrasp::abort(const std::string& reason, double time) {
  if (finished()) return;
  if (phase_ == GraspPhase::retreat) {
    if (failure_.empty()) failure_ = reason;
    enter(GraspPhase::failed, time, reason);
    return;
  }
  fail(reason, time);
}

bool BookGrasp::jaws_settled(const GraspInputs& in) {
  if (in.time - phase_start_ < p_.extraction.settle_time || std::abs(in.gripper_speed) > p_.extraction.settle_speed) {
    settled_since_ = -1.0;
    return false;
  }
  if (settled_since_ < 0.0) settled_since_ = in.time;
  return in.time - settled_since_ >= p_.extraction.settle_time;
}

GraspOutput BookGrasp::step(const GraspInputs& in) {
  if (finished()) return {};
  // safety: an excessive wrench or a phase that never ends stops the grasp
  if (phase_ != GraspPhase::retreat) {
    // once the book is lifted its weight hangs on the tool: that is a payload, not a contact
    const bool carrying = phase_ == GraspPhase::pull_out || phase_ == GraspPhase::hold;
    const Eigen::Vector3d contact(in.force.x(), carrying ? 0.0 : in.force.y(), in.force.z());
    if (carrying && in.force.y() > p_.limits.max_payload) {
      refused_ = true;
      fail("refused: the book weighs more than the gripper holds safely (" + std::to_string(in.force.y()) +
               " N > " + std::to_string(p_.limits.max_payload) + " N)",
           in.time);
    } else if (contact.norm() > p_.limits.max_force) {
      fail("force limit: " + std::to_string(contact.norm()) + " N > " + std::to_string(p_.limits.max_force) + " N in " +
               to_string(phase_),
           in.time);
    } else if (const double limit = carrying ? p_.limits.max_carry_torque : p_.limits.max_torque; in.torque.norm() > limit) {
      fail("torque limit: " + std::to_string(in.torque.norm()) + " N m > " + std::to_string(limit) + " N m in " +
               to_string(phase_),
           in.time);
    } else if (in.time - phase_start_ > p_.limits.phase_timeout) {
      fail(std::string("timeout in ") + to_string(phase_), in.time);
    }
  } else if (in.time - phase_start_ > p_.limits.phase_timeout) {
    enter(GraspPhase::failed, in.time, "retreat timed out");
    return {};
  }
  if (phase_fresh_) phase_entry_position_ = in.position;

  GraspOutput out;
  switch (phase_) {
    case GraspPhase::reach: out = reach(in); break;
    case GraspPhase::left_nail: out = left_nail(in); break;
    case GraspPhase::right_nail: out = right_nail(in); break;
    case GraspPhase::close: out = squeeze(in, GraspPhase::extract); break;
    case GraspPhase::extract: out = move_to_depth(in, grasp_z_ - p_.extraction.first_pull, p_.extraction.pull_speed, p_.extraction.move_acceleration, GraspPhase::release); break;
    case GraspPhase::release: out = release(in); break;
    case GraspPhase::regrasp: {
      // opened barely wider than the book and still centred on it, the nails slide back along
      // its sides into the gaps they came out of, so the pads reach deep enough into a first
      // pull short enough to leave a shallow book's centre of mass on the board
      // (contact_z_ is the tcp where the long nail's tip touched the spines)
      out = move_to_depth(in, *contact_z_ + p_.extraction.regrasp_reentry, p_.extraction.pull_speed, p_.extraction.regrasp_acceleration, GraspPhase::grip);
      // the book came out less than pulled, or stands proud: the pads stop where they touch
      // (the release's own jolt is not contact: the push must last, after some travel)
      touching_cycles_ = push(in) > p_.extraction.regrasp_force ? touching_cycles_ + 1 : 0;
      const bool travelled = in.position.z() - phase_entry_position_.z() > 0.005;
      if (phase_ == GraspPhase::regrasp && travelled && touching_cycles_ >= 2 * p_.reach.contact_cycles) {
        out.twist[axis::vz] = 0.0;
        enter(GraspPhase::grip, in.time, "pads stopped by contact");
      }
      break;
    }
    case GraspPhase::grip: out = squeeze(in, GraspPhase::pull_out); break;
    case GraspPhase::pull_out: out = pull_out(in); break;
    case GraspPhase::hold:
      if (in.time - phase_start_ >= p_.extraction.hold_time) enter(GraspPhase::done, in.time, "holding the book");
      break;
    case GraspPhase::retreat: out = retreat(in); break;
    case GraspPhase::done:
    case GraspPhase::failed: break;
  }
  // what was commanded along z, whichever phase chose it, is where the next bound starts
  forward_speed_ = out.twist[axis::vz];
  forward_time_ = in.time;
  return out;
}

GraspOutput BookGrasp::reach(const GraspInputs& in) {
  phase_fresh_ = false;
  GraspOutput out;
  out.wants_vision = true;
  if (in.awaiting_target) return out;
  const bool servoing = in.vision.has_value();
  // the TFF split (Figure 10): vision along the books (and their tilt), force toward them;
  // far from the books (by their plane) the force law may go faster, it has nothing to feel
  Twist force_twist = Twist::Zero();
  force_twist[axis::vz] = toward_books(in, p_.push.law.max_speed);
  const bool far = in.distance_to_books && *in.distance_to_books > p_.reach.slow_down_distance;
  if (far && push(in) < p_.push.blocked_force * 4.0) {
    // a guarded move: nothing to feel yet, so go faster, slowing to the force law's speed
    // while the servo has not converged the approach leaves it time to
    const double fastest = in.vision_converged ? p_.reach.free_speed : p_.reach.servo_speed;
    force_twist[axis::vz] = std::min(
        p_.push.law.max_speed + braking_speed(*in.distance_to_books - p_.reach.slow_down_distance, fastest, p_.reach.deceleration),
        fastest);
  }
  Twist vision_twist = servoing ? *in.vision : Twist::Zero();
  if (!servoing && in.drift_per_forward) vision_twist[axis::vx] = *in.drift_per_forward * force_twist[axis::vz];
  out.twist = hybrid_twist(selection_matrix({axis::vx, axis::wz}), vision_twist, force_twist);
  // vision done: the nails go level for the insertion
  const bool levelling = !servoing && in.vision_converged;
  if (levelling) level(in, out.twist);
  out.compliant = compliant({axis::vz});
  // far from the books (by their plane) a push is the tool's own inertia, not contact
  touching_cycles_ = push(in) >= p_.reach.contact_force && !far ? touching_cycles_ + 1 : 0;
  const bool touching = touching_cycles_ >= p_.reach.contact_cycles;
  if (touching && !contact_time_) {
    contact_time_ = in.time;
    events_.push_back({in.time, GraspPhase::reach, "first contact"});
  }
  // both laws converged, the nails level: vision is dropped, force alone goes on; depths
  // are counted from here
  if (touching && in.vision_converged && std::abs(in.pitch) < p_.reach.level_tolerance) {
    contact_z_ = in.position.z();
    contact_pitch_ = in.pitch;
    contact_roll_ = in.roll;
    enter(GraspPhase::left_nail, in.time,
          "contact made, visual servo converged, tool " + std::to_string(in.pitch * 180.0 / M_PI) + " deg off level, rolled " +
              std::to_string(in.roll * 180.0 / M_PI) + " deg");
    blocked_z_ = in.position.z();
    slide_start_x_ = in.position.x();
  }
  return out;
}

double BookGrasp::press_in_gap(const GraspInputs& in) {
  const double v = std::clamp(p_.push.gap_gain * (p_.push.gap_force - push(in)), -p_.push.insert_speed, p_.push.insert_speed);
  return limit_z_speed(in, v, p_.push.acceleration, false);
}

double BookGrasp::press(const GraspInputs& in, double force, double speed) {
  ForceLawParameters law = p_.push.law;
  law.desired_force = force;
  law.max_speed = speed;
  return limit_z_speed(in, force_law(push(in), law), p_.push.acceleration, false);
}

GraspOutput BookGrasp::left_nail(const GraspInputs& in) {
  if (wedge_start_) return wedge_left_nail(in);
  if (left_returning_) return return_left_nail(in);
  phase_fresh_ = false;
  GraspOutput out;
  // 3 mm past the contact depth the nail is in its gap: what it feels then is the books'
  // sides dragging, not a spine to follow or to stop at
  const bool in_gap = in.position.z() > *contact_z_ + p_.wedge.depth;
  // the nail dropped off the spine's edge and is blocked again further in, short of its gap:
  // it may be on a neighbour standing back from the book, past the seam at the book's side
  if (!in_gap && !left_drop_z_ && push(in) < p_.push.free_force) {
    left_drop_z_ = in.position.z();
    left_drop_x_ = in.position.x();
    left_side_x_ = left_nail_x(in);
  } else if (!in_gap && left_drop_z_ && !left_returned_ && push(in) > p_.push.blocked_force) {
    if (in.position.z() > *left_drop_z_ + p_.push.recess_step) {
      left_returning_ = true;
      events_.push_back({in.time, GraspPhase::left_nail,
                         "on a neighbour " + std::to_string((in.position.z() - *left_drop_z_) * 1000.0) +
                             " mm behind the spine: back to the book's side"});
      return return_left_nail(in);
    }
    // the push only dipped: still on the spine, or on a neighbour flush with it (within
    // recess_step). The first dip of the slow slide is kept: should no gap follow, the seam
    // beside such a neighbour was there
    // (not the push's bounce off the spine right after the first contact, within
    // first_dip_skip of the slide's start)
    const double slid = slide_start_x_ - left_drop_x_;
    if (!flush_seam_x_ && side_expected_ && slid >= std::max(fast_slide_, p_.slide.first_dip_skip)) flush_seam_x_ = left_drop_x_;
    left_drop_z_.reset();
  }
  out.twist[axis::vz] = in_gap ? press_in_gap(in) : toward_books(in, p_.push.insert_speed);
  // blocked by the spine: follow it to the left, slowly where its side is expected
  // (an admittance sideways: if the spine drags, the slide gives way rather than pushing the
  // books along)
  // anything ahead that is not clearly free is a spine to follow: a push between the free and
  // the blocked force is a book that yields (turns) under the nail
  const bool blocked = push(in) > p_.push.free_force;
  const bool fast = slide_start_x_ - in.position.x() < fast_slide_;
  // the slow slide stalls at seam_stall_force sideways, so that a seam's hold can be felt
  const double speed = fast ? p_.slide.speed : p_.slide.seam_speed;
  const double gain = fast ? p_.push.lateral_force_gain : p_.slide.seam_speed / p_.slide.stall_force;
  if (blocked && !in_gap) out.twist[axis::vx] = -speed + gain * in.force.x();
  if (in_gap) out.twist[axis::vx] += pre_open(in, out);
  out.compliant = compliant({axis::vx, axis::vz});
  // held sideways by a neighbour's side, or by its corner with the wedge's edge sunk into the
  // seam: a gap narrower than the nail, to be parted
  if (in.force.x() > p_.slide.caught_force && slide_start_x_ - in.position.x() <= max_slide_) {
    start_left_wedge(in, "caught in a seam " + std::to_string((slide_start_x_ - in.position.x()) * 1000.0) +
                             " mm along the spine: wedging");
    return out;
  }
  if (std::abs(in.force.x()) > p_.slide.max_side_force) {
    // the nail drags the neighbours along instead of dropping into a gap: stop before they move
    fail("no gap at the left of the book: the nail pushes the books aside (" + std::to_string(in.force.x()) +
             " N sideways)",
         in.time);
  } else if (slide_start_x_ - in.position.x() > max_slide_ && flush_seam_x_ && !left_returned_) {
    // no gap: the books are pressed, and the neighbour's spine is flush with the book's. The
    // seam is where the push first dipped: back there, until the book's side holds the nail,
    // and wedge
    left_returning_ = true;
    flush_returning_ = true;
    left_drop_x_ = *flush_seam_x_;
    flush_seam_x_.reset();
    events_.push_back({in.time, GraspPhase::left_nail,
                       "no gap within " + std::to_string(max_slide_ * 1000.0) + " mm: back to the first dip, " +
                           std::to_string((slide_start_x_ - left_drop_x_) * 1000.0) +
                           " mm along the spine, a seam beside a flush neighbour"});
  } else if (slide_start_x_ - in.position.x() > max_slide_) {
    fail("no gap at the left of the book within " + std::to_string(max_slide_ * 1000.0) + " mm", in.time);
  } else if (in.position.z() >= *contact_z_ + p_.push.left_nail_depth) {
    enter(GraspPhase::right_nail, in.time, "left nail in");
  }
  return out;
}

GraspOutput BookGrasp::return_left_nail(const GraspInputs& in) {
  GraspOutput out;
  // back to the right along the neighbour, lightly pressed, until the book's side holds the
  // nail: its edge then lies over the seam, and the wedge parts the neighbour from there
  out.twist[axis::vz] = press(in, p_.push.law.desired_force, p_.push.contact_zone_speed);
  // (fast while still a seam zone short of the drop: from the slide's bound, back to a flush
  // seam; a hold met on the way is another book's seam, not this one's side)
  const bool near_drop = in.position.x() >= left_drop_x_ - p_.slide.seam_zone;
  out.twist[axis::vx] = (near_drop ? p_.slide.seam_speed : p_.slide.speed) +
                        p_.slide.seam_speed / p_.slide.stall_force * in.force.x();
  out.compliant = compliant({axis::vx, axis::vz});
  if (in.force.x() < -p_.slide.caught_force && near_drop) {
    left_returning_ = false;
    start_left_wedge(in, "at the book's side, " + std::to_string((in.position.x() - left_drop_x_) * 1000.0) +
                             " mm right of the drop: wedging");
  } else if (in.position.x() > left_drop_x_ + p_.slide.seam_zone) {
    // no side: the drop was the book itself turning or giving way (a light narrow book does),
    // not a neighbour standing back; the slide goes on to the left, and does not come back again
    left_returning_ = false;
    left_returned_ = true;
    left_drop_z_.reset();
    if (flush_returning_) {
      // the slide has been to its bound already: there is no gap
      fail("no gap at the left of the book within " + std::to_string(max_slide_ * 1000.0) +
               " mm, nor a side at its first dip",
           in.time);
      return out;
    }
    events_.push_back({in.time, GraspPhase::left_nail, "no side within the seam zone: on along the spine"});
  }
  return out;
}

BookGrasp::WedgeStatus BookGrasp::wedge(const GraspInputs& in, double start, double entry_z, const std::string& side,
                                         GraspOutput& out) {
  // push harder, a little at a time; once in, the books squeeze the nail and the same push
  // carries it on
  const double force = wedge_push(in, start);
  // parted, the nail goes on under the in-gap law's gain: under the approach's (2 mm/s per N)
  // the squeezed nail crept its last 17 mm at about 1 cm/s
  const double parted_speed = std::clamp(p_.push.gap_gain * (force - push(in)), 0.0, p_.push.insert_speed);
  out.twist[axis::vz] = wedged_in_ ? limit_z_speed(in, parted_speed, p_.push.acceleration, false)
                                   : press(in, force, p_.push.contact_zone_speed);
  if (!wedged_in_ && in.position.z() > entry_z + p_.wedge.depth && push(in) < p_.wedge.parted_push) {
    wedged_in_ = true;
    events_.push_back({in.time, phase_, "the wedge parted the books"});
  }
  if (!wedged_in_ && in.position.z() > entry_z + p_.wedge.depth + p_.wedge.give_way) {
    fail("no gap at the " + side + " of the book: it slides back under the wedge (" +
             std::to_string((in.position.z() - entry_z) * 1000.0) + " mm in, still pushing " + std::to_string(push(in)) +
             " N)",
         in.time);
    return WedgeStatus::failed;
  }
  if (std::abs(in.force.x()) > p_.wedge.max_side_force) {
    fail("no gap at the " + side + " of the book: parting it moves the books aside (" + std::to_string(in.force.x()) +
             " N sideways)",
         in.time);
    return WedgeStatus::failed;
  }
  if (!wedged_in_ && in.time - start > p_.wedge.timeout) return WedgeStatus::timed_out;
  return WedgeStatus::going;
}

double BookGrasp::wedge_push(const GraspInputs& in, double start) const {
  return std::min(p_.wedge.max_force, p_.push.law.desired_force + p_.wedge.force_rate * (in.time - start));
}

void BookGrasp::fail_unparted(const GraspInputs& in, double start, const std::string& side) {
  fail("no gap at the " + side + " of the book: the books do not part at " + std::to_string(wedge_push(in, start)) + " N",
       in.time);
}

GraspOutput BookGrasp::wedge_left_nail(const GraspInputs& in) {
  phase_fresh_ = false;
  GraspOutput out;
  // the lean holds the nail on the neighbour's side, so its edge stays in the seam; a
  // neighbour that gives way is not chased
  const double lean = wedged_in_ || in.force.x() < 0.5 * p_.wedge.lean_force ? 0.0 : p_.wedge.lean_force;
  out.twist[axis::vx] = in.force.x() > 0.0 || wedged_in_ ? p_.push.lateral_force_gain * (in.force.x() - lean) : 0.0;
  out.compliant = compliant({axis::vx, axis::vz});
  const WedgeStatus status = wedge(in, *wedge_start_, wedge_z_, "left", out);
  if (status == WedgeStatus::timed_out) {
    fail_unparted(in, *wedge_start_, "left");
  } else if (status == WedgeStatus::going && in.position.z() >= *contact_z_ + p_.push.left_nail_depth) {
    enter(GraspPhase::right_nail, in.time, wedged_in_ ? "left nail in, wedged" : "left nail in");
  }
  return out;
}

GraspOutput BookGrasp::right_nail(const GraspInputs& in) {
  GraspOutput out;
  phase_fresh_ = false;
  // the right nail's tip is the left one's lead behind it: it meets the spine there. Until
  // it is near, the push is the left nail's drag between the books (a wedged nail's is up to
  // 1 N), which the rest of the phase does not count as the right nail's
  const double right_contact_z = *contact_z_ + nail_lead();
  if (in.position.z() < right_contact_z - p_.push.contact_zone && !opening_) {
    drag_sum_ += std::max(-in.force.z(), 0.0);
    ++drag_cycles_;
    push_offset_ = drag_sum_ / drag_cycles_;
  }
  if (right_wedge_start_) return wedge_right_nail(in, right_contact_z);
  const double pre_open_follow = pre_open(in, out);
  // as for the left nail: past the spine by wedge_depth, the right nail is in its gap too
  const bool in_gap = !opening_ && in.position.z() > right_contact_z + p_.wedge.depth;
  out.twist[axis::vz] = in_gap ? press_in_gap(in) : toward_books(in, p_.push.insert_speed, right_contact_z);
  // the right nail meets the spine only once the jaws have stopped pre-opening: met while
  // they still open at open_speed, its knock on the spine and their sweep along it read as a
  // seam's hold, and the wedge then pushes on the spine's face, which never parts
  const bool jaws_sweeping = pre_opening_ && !opening_ && in.gripper_speed > p_.slide.seam_speed;
  const double wait_z = right_contact_z - p_.push.contact_zone;
  if (!in_gap && jaws_sweeping && push(in) <= p_.push.blocked_force && in.position.z() < wait_z + 1e-4) {
    out.twist[axis::vz] = std::min(out.twist[axis::vz], braking_speed(wait_z - in.position.z(), p_.push.insert_speed, p_.extraction.move_acceleration));
  }
  // the lateral force is minimised; while opening, the tool also follows half the opening
  // so that the inserted left nail stays where it is
  out.twist[axis::vx] = p_.push.lateral_force_gain * in.force.x();
  const bool blocked = push(in) > p_.push.blocked_force;
  // near the recorded width the right nail's edge is near the book's side: open slowly there
  const bool near_side = recorded_width_ && in.gripper_width > *recorded_width_ - p_.right_nail.seam_zone;
  const double speed = near_side ? p_.slide.seam_speed : p_.right_nail.open_speed;
  if (opening_ && in.force.x() < -p_.slide.caught_force) {
    // a neighbour's side or corner holds the right nail: a gap narrower than the nail
    start_right_wedge(in, "caught in a seam at " + std::to_string(in.gripper_width * 1000.0) + " mm: wedging");
    out.gripper = hal::GripperCommand{std::min(in.gripper_width + 0.002, p_.gripper.max_width), p_.slide.seam_speed,
                                      p_.wedge.grip_force};
    return out;
  }
  const double past_side = right_side_known() ? in.gripper_width - right_side_width(in) : 0.0;
  if (opening_ && blocked && past_side > p_.right_nail.past_side_margin) {
    // past the book's side and still blocked: the nail presses a neighbour's side, which gives
    // way (a neighbour standing proud of the book), and opening on would push it along
    start_right_wedge(in, "blocked " + std::to_string(past_side * 1000.0) + " mm past the book's right side: wedging");
    out.gripper = hal::GripperCommand{in.gripper_width, p_.slide.seam_speed, p_.wedge.grip_force};
    return out;
  }
  if (blocked && dropped_z_ && in.position.z() > *dropped_z_ + p_.push.recess_step) {
    // the nail dropped off the spine's edge and met another spine further in: a neighbour
    // standing back from the book. The seam is at the book's side, behind the nail: close
    // onto the side, gently, and part the neighbour from there (or, should it not part, grip
    // the strip of side it leaves bare)
    start_right_wedge(in, "on a neighbour " + std::to_string((in.position.z() - *dropped_z_) * 1000.0) +
                              " mm behind the spine: back to the book's side and wedging");
    returning_ = true;
    right_return_target_ = std::max(in.gripper_width - 0.003, 0.0);
    out.gripper = hal::GripperCommand{right_return_target_, p_.slide.seam_speed, p_.wedge.grip_force};
    return out;
  }
  if (!opening_ && blocked) {
    opening_ = true;
    opening_speed_ = speed;
    out.gripper = hal::GripperCommand{p_.gripper.max_width, speed, 20.0};
  } else if (opening_ && push(in) < p_.push.free_force && !short_of_right_side(in)) {
    // the nail dropped off the spine's edge: into the gap, or onto a neighbour further in
    opening_ = false;
    dropped_z_ = in.position.z();
    out.gripper = hal::GripperCommand{in.gripper_width, p_.right_nail.open_speed, 20.0};
  } else if (opening_ && speed != opening_speed_) {
    opening_speed_ = speed;
    out.gripper = hal::GripperCommand{p_.gripper.max_width, speed, 20.0};
  }
  if (opening_) out.twist[axis::vx] += 0.5 * opening_speed_;
  out.twist[axis::vx] += pre_open_follow;
  out.compliant = compliant({axis::vx, axis::vz});
  if (in.gripper_width >= p_.gripper.max_width - 0.002) {
    fail("the book is wider than the gripper opens", in.time);
  } else if (opening_ && recorded_width_ && in.gripper_width > *recorded_width_ + p_.right_nail.width_tolerance) {
    fail("no gap at the right of the book: the jaws are " +
             std::to_string((in.gripper_width - *recorded_width_) * 1000.0) +
             " mm wider than its recorded width and the right nail is still blocked",
         in.time);
  } else if (in.position.z() >= *contact_z_ + p_.push.both_nails_depth) {
    out.gripper = hal::GripperCommand{in.gripper_width, p_.right_nail.open_speed, 20.0};
    enter(GraspPhase::close, in.time, "both nails in");
  }
  return out;
}

double BookGrasp::left_nail_x(const GraspInputs& in) { return in.position.x() - 0.5 * in.gripper_width; }

bool BookGrasp::right_side_known() const { return recorded_width_ && left_side_x_; }

bool BookGrasp::short_of_right_side(const GraspInputs& in) const {
  // a push that falls with the jaws well short of the book's right side is not the spine's
  // edge: a light touch on the spine, or the book giving way under it
  return right_side_known() && in.gripper_width < right_side_width(in) - p_.right_nail.drop_zone;
}

double BookGrasp::right_side_width(const GraspInputs& in) const {
  // the left nail stands at the left side, or left of it by what it moved since it found it
  return *recorded_width_ + std::max(0.0, *left_side_x_ - left_nail_x(in));
}

double BookGrasp::pre_open(const GraspInputs& in, GraspOutput& out) {
  // once the left nail is in its gap and while the right nail is short of the spine, the jaws
  // open toward the book's recorded width; the tool follows half the opening so that the
  // inserted left nail stays where it is
  const bool short_of_spine = in.position.z() < *contact_z_ + nail_lead() - p_.push.contact_zone;
  // a leaning book's right nail goes past its right side, not onto its spine: opening against
  // the spine drags it upright (under 0.7 N of push a 0.35 kg book leaning 6 degrees stood up as
  // the jaws opened 4 mm, and came with the nail)
  const double target = leaning() && right_side_known() ? right_side_width(in) + p_.right_nail.lean_clearance
                                                        : (recorded_width_ ? *recorded_width_ - p_.right_nail.pre_open_margin : 0.0);
  if (recorded_width_ && short_of_spine && !pre_opening_ && !opening_ && !dropped_z_ && target > in.gripper_width + 0.0005) {
    pre_opening_ = true;
    out.gripper = hal::GripperCommand{target, p_.right_nail.open_speed, 20.0};
  }
  return pre_opening_ && !opening_ ? 0.5 * std::max(in.gripper_speed, 0.0) : 0.0;
}

void BookGrasp::start_left_wedge(const GraspInputs& in, std::string note) {
  // the nail's edge is over the seam: the book's left side is there
  wedge_start_ = in.time;
  wedge_z_ = in.position.z();
  left_side_x_ = left_nail_x(in);
  events_.push_back({in.time, GraspPhase::left_nail, std::move(note)});
}

void BookGrasp::start_right_wedge(const GraspInputs& in, std::string note) {
  right_wedge_start_ = in.time;
  wedge_z_ = in.position.z();
  wedged_in_ = false;
  opening_ = false;
  events_.push_back({in.time, GraspPhase::right_nail, std::move(note)});
}

GraspOutput BookGrasp::wedge_right_nail(const GraspInputs& in, double right_contact_z) {
  GraspOutput out;
  // the jaws lean the nail on the seam with a small force (the command given when the wedge
  // started); the tool gives way sideways; the push rises as for the left nail
  out.twist[axis::vx] = p_.push.lateral_force_gain * in.force.x();
  out.compliant = compliant({axis::vx, axis::vz});
  if (returning_) {
    // back to the book's side: the nail barely touches the neighbour's spine, or its friction
    // holds the gently closing jaws; the wedge starts once they stop on the side
    out.twist[axis::vz] = press(in, p_.push.free_force, p_.push.contact_zone_speed);
    if (in.time - *right_wedge_start_ > p_.extraction.settle_time && jaws_settled(in)) {
      returning_ = false;
      // stopped well short of where they were sent: on the book's side, not on nothing
      right_side_met_ = in.gripper_width > right_return_target_ + kSideStopMargin;
      right_wedge_start_ = in.time;
      wedge_z_ = in.position.z();
      events_.push_back({in.time, GraspPhase::right_nail,
                         "at the book's side, " + std::to_string(in.gripper_width * 1000.0) + " mm: wedging"});
    }
    return out;
  }
  if (easing_) {
    ease_onto_bare_strip(in, out);
    return out;
  }
  const WedgeStatus status = wedge(in, *right_wedge_start_, std::max(wedge_z_, right_contact_z), "right", out);
  if (status == WedgeStatus::failed) return out;
  if (status == WedgeStatus::timed_out) {
    // a neighbour standing back leaves the book's side bare in front of its spine, and the
    // right nail lies on that strip: deep enough, the nails pull the book out by it (the
    // first pull), and the pads then regrasp it
    if (!right_side_met_) {
      fail_unparted(in, *right_wedge_start_, "right");
      return out;
    }
    easing_ = true;
    out.twist[axis::vz] = press(in, p_.push.free_force, p_.push.contact_zone_speed);
    return out;
  }
  if (recorded_width_ && in.gripper_width > *recorded_width_ + p_.right_nail.width_tolerance) {
    fail("no gap at the right of the book: the jaws are " +
             std::to_string((in.gripper_width - *recorded_width_) * 1000.0) + " mm wider than its recorded width",
         in.time);
  } else if (in.position.z() >= *contact_z_ + p_.push.both_nails_depth) {
    out.gripper = hal::GripperCommand{in.gripper_width, p_.right_nail.open_speed, 20.0};
    enter(GraspPhase::close, in.time, wedged_in_ ? "both nails in, wedged" : "both nails in");
  }
  return out;
}

void BookGrasp::ease_onto_bare_strip(const GraspInputs& in, GraspOutput& out) {
  // the wedge's push eases off the neighbour before the nails close on the strip
  out.twist[axis::vz] = press(in, p_.push.free_force, p_.push.contact_zone_speed);
  if (push(in) >= p_.push.blocked_force) return;
  // the strip is as deep as the nail now stands past its drop off the spine's edge (the wedge
  // may have pushed the neighbour back, baring more)
  const double strip = in.position.z() - *dropped_z_;
  if (strip < p_.right_nail.min_bare_strip) {
    fail("no gap at the right of the book: the books do not part, and the recessed neighbour leaves only " +
             std::to_string(strip * 1000.0) + " mm of its side bare",
         in.time);
    return;
  }
  out.gripper = hal::GripperCommand{in.gripper_width, p_.right_nail.open_speed, 20.0};
  enter(GraspPhase::close, in.time,
        "the recessed neighbour does not part: the nails grip the book by the " + std::to_string(strip * 1000.0) +
            " mm of its side left bare");
}

GraspOutput BookGrasp::squeeze(const GraspInputs& in, GraspPhase next) {
  GraspOutput out;
  if (phase_fresh_) {
    out.gripper = hal::GripperCommand{0.0, p_.extraction.close_speed, p_.extraction.grip_force};
    phase_fresh_ = false;
  }
  // the jaws centre themselves on the book: give way to the lateral force
  out.twist[axis::vx] = p_.push.lateral_force_gain * in.force.x();
  out.compliant = compliant({axis::vx});
  if (!jaws_settled(in)) return out;
  if (in.gripper_width < p_.extraction.empty_width) {
    fail(std::string(phase_ == GraspPhase::grip ? "the pads" : "the nails") + " closed on nothing", in.time);
    return out;
  }
  if (phase_ == GraspPhase::close && recorded_width_ && in.gripper_width > *recorded_width_ + p_.right_nail.width_tolerance) {
    fail("the nails hold more than the book: " + std::to_string(in.gripper_width * 1000.0) + " mm against its recorded " +
             std::to_string(*recorded_width_ * 1000.0) + " mm",
         in.time);
    return out;
  }
  if (phase_ == GraspPhase::close) {
    held_width_ = in.gripper_width;
    grasp_z_ = in.position.z();
    enter(next, in.time, "book held by the nails");
  } else {
    gripped_time_ = in.time;
    enter(next, in.time, "book held by the pads");
  }
  return out;
}

GraspOutput BookGrasp::move_to_depth(const GraspInputs& in, double target_z, double speed, double acceleration,
                                     GraspPhase next) {
  phase_fresh_ = false;
  GraspOutput out;
  const double remaining = target_z - in.position.z();
  // start, and brake onto the target, at a bounded acceleration, or a held book's inertia
  // slips it out of the grip
  out.twist[axis::vz] = limit_z_speed(in, braking_speed(remaining, speed, acceleration), acceleration, true);
  if (std::abs(remaining) < 0.0015) enter(next, in.time);
  return out;
}

GraspOutput BookGrasp::release(const GraspInputs& in) {
  GraspOutput out;
  const double target = std::min(held_width_ + p_.extraction.release_clearance, p_.gripper.max_width);
  if (phase_fresh_) {
    out.gripper = hal::GripperCommand{target, 0.05, 20.0};
    phase_fresh_ = false;
  }
  if (in.gripper_width >= target - 0.001 || jaws_settled(in)) enter(GraspPhase::regrasp, in.time);
  return out;
}

GraspOutput BookGrasp::pull_out(const GraspInputs& in) {
  phase_fresh_ = false;
  GraspOutput out;
  if (!lifted_) {
    const double remaining = (phase_entry_position_.y() - p_.extraction.lift) - in.position.y();
    out.twist[axis::vy] = braking_speed(remaining, p_.extraction.lift_speed, p_.extraction.move_acceleration);
    if (std::abs(remaining) < 0.0005) lifted_ = true;
    return out;
  }
  const double remaining = (phase_entry_position_.z() - p_.extraction.pull_out) - in.position.z();
  out.twist[axis::vz] = limit_z_speed(in, braking_speed(remaining, p_.extraction.pull_out_speed, p_.extraction.pull_out_acceleration),
                                      p_.extraction.pull_out_acceleration, true);
  if (std::abs(remaining) < 0.002) {
    clear_time_ = in.time;
    enter(GraspPhase::hold, in.time, "book clear of the shelf");
  }
  return out;
}

GraspOutput BookGrasp::retreat(const GraspInputs& in) {
  GraspOutput out;
  if (phase_fresh_) {
    out.gripper = hal::GripperCommand{std::min(in.gripper_width + 0.01, p_.gripper.max_width), 0.05, 20.0};
    phase_fresh_ = false;
  }
  const double remaining = (phase_entry_position_.z() - p_.extraction.retreat_distance) - in.position.z();
  out.twist[axis::vz] = std::clamp(4.0 * remaining, -0.03, 0.03);
  if (std::abs(remaining) < 0.002) enter(GraspPhase::failed, in.time, failure_);
  return out;
}

}  // namespace librarian::controllers

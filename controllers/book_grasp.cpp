#include "librarian/controllers/book_grasp.h"

#include "librarian/controllers/grasp_limits.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "librarian/common/error.h"
#include "librarian/common/units.h"

namespace librarian::controllers {
namespace {

// force-controlled axes: the caller follows the twist without a position reference on them
Eigen::Matrix<double, 6, 1> compliant(std::initializer_list<int> axes) {
  Eigen::Matrix<double, 6, 1> mask = Eigen::Matrix<double, 6, 1>::Zero();
  for (int a : axes) mask[a] = 1.0;
  return mask;
}

constexpr double kGravity = 9.81;  // m/s^2, as grasp_limits takes it

std::string fixed(double value, int decimals) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

void require(bool condition, const std::string& what) {
  if (!condition) throw InputError("grasp parameters: " + what);
}

// toward a target `remaining` away at up to `speed`, braking at `deceleration` so it stops
// there (rather than on a proportional law's exponential tail)
double braking_speed(double remaining, double speed, double deceleration) {
  return std::copysign(std::min(speed, std::sqrt(2.0 * deceleration * std::abs(remaining))), remaining);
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
  require(
      x.first_pull > 0.0 && x.lift >= 0.0 && x.pull_out > 0.0 && x.retreat_distance > 0.0 && p.gripper.max_width > 0.0,
      "extraction distances and the gripper's width must be positive");
  require(p.limits.max_carry_torque > 0.0 && p.limits.max_payload > 0.0, "carrying limits must be positive");
  require(x.weigh_settle >= 0.0 && (x.hold_time == 0.0 || x.weigh_settle < x.hold_time) && x.put_back_force > 0.0,
          "extraction.weigh_settle must be in [0, hold_time) and put_back_force positive");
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
    case GraspPhase::reach:
      return "reach";
    case GraspPhase::left_nail:
      return "left_nail";
    case GraspPhase::right_nail:
      return "right_nail";
    case GraspPhase::close:
      return "close";
    case GraspPhase::extract:
      return "extract";
    case GraspPhase::release:
      return "release";
    case GraspPhase::regrasp:
      return "regrasp";
    case GraspPhase::grip:
      return "grip";
    case GraspPhase::pull_out:
      return "pull_out";
    case GraspPhase::hold:
      return "hold";
    case GraspPhase::put_back:
      return "put_back";
    case GraspPhase::retreat:
      return "retreat";
    case GraspPhase::done:
      return "done";
    case GraspPhase::failed:
      return "failed";
  }
  return "unknown";
}

BookGrasp::BookGrasp(GraspParameters parameters, std::optional<double> seen_width, std::optional<double> label_width,
                     double seen_width_uncertainty)
    : p_(parameters),
      seen_width_(seen_width),
      width_uncertainty_(seen_width_uncertainty),
      max_slide_(parameters.slide.max_distance),
      max_book_mass_(grasp_limits(parameters).max_mass) {
  require(!seen_width_ || (std::isfinite(*seen_width_) && *seen_width_ > 0.0),
          "the spine's seen width must be positive");
  require(!label_width || (std::isfinite(*label_width) && *label_width > 0.0), "the label's width must be positive");
  require(std::isfinite(seen_width_uncertainty) && seen_width_uncertainty >= 0.0 && seen_width_uncertainty < 0.01,
          "the seen width's uncertainty must be in [0, 10) mm");
  require(p_.slide.margin > 0.0, "slide.margin must be positive");
  check_forces_and_speeds(p_);
  check_motions_and_slide(p_);
  check_wedge(p_);
  if (seen_width_ && label_width) {
    max_slide_ =
        std::min(max_slide_, std::max(*seen_width_ - *label_width, 0.0) + p_.slide.margin + width_uncertainty_);
    // the label is on the spine, about centred: its side is half the difference left of the
    // label's edge
    fast_slide_ = std::max(0.5 * (*seen_width_ - *label_width) - p_.slide.seam_zone, 0.0);
    side_expected_ = true;
  }
  events_.push_back({0.0, GraspPhase::reach, "reach the book"});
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

// phases and their bookkeeping

void BookGrasp::enter(GraspPhase phase, double time, std::string note) {
  phase_ = phase;
  push_offset_ = 0.0;
  phase_start_ = time;
  phase_fresh_ = true;
  settled_since_ = -1.0;
  // a phase starts with the jaws not opening against a spine
  if (opening()) right_step_ = RightApproach{};
  touching_cycles_ = 0;
  events_.push_back({time, phase, std::move(note)});
}

void BookGrasp::fail(GraspFailure failure, const std::string& reason, double time) {
  if (failure_.empty()) {
    failure_ = reason;
    failure_code_ = failure;
  }
  enter(GraspPhase::retreat, time, reason);
}

void BookGrasp::abort(GraspFailure failure, const std::string& reason, double time) {
  if (finished()) return;
  if (phase_ == GraspPhase::retreat) {
    if (failure_.empty()) {
      failure_ = reason;
      failure_code_ = failure;
    }
    enter(GraspPhase::failed, time, reason);
    return;
  }
  fail(failure, reason, time);
}

bool BookGrasp::jaws_settled(const GraspInputs& in) {
  const ExtractionParameters& x = p_.extraction;
  if (in.time - phase_start_ < x.settle_time || std::abs(in.gripper_speed) > x.settle_speed) {
    settled_since_ = -1.0;
    return false;
  }
  if (settled_since_ < 0.0) settled_since_ = in.time;
  return in.time - settled_since_ >= x.settle_time;
}

GraspOutput BookGrasp::step(const GraspInputs& in) {
  if (finished()) return {};
  if (!check_limits(in)) return {};
  if (phase_fresh_) phase_entry_position_ = in.position;
  const GraspOutput out = step_phase(in);
  // what was commanded along z, whichever phase chose it, is where the next bound starts
  forward_speed_ = out.twist[axis::vz];
  forward_time_ = in.time;
  return out;
}

bool BookGrasp::check_limits(const GraspInputs& in) {
  const SafetyLimits& limits = p_.limits;
  if (phase_ == GraspPhase::retreat) {
    if (in.time - phase_start_ > limits.phase_timeout) {
      enter(GraspPhase::failed, in.time, "retreat timed out");
      return false;
    }
    return true;
  }
  // once the book is lifted its weight hangs on the tool: that is a payload, not a contact
  const bool carrying = phase_ == GraspPhase::pull_out || phase_ == GraspPhase::hold || phase_ == GraspPhase::put_back;
  const Eigen::Vector3d contact(in.force.x(), carrying ? 0.0 : in.force.y(), in.force.z());
  if (carrying && phase_ != GraspPhase::put_back && in.force.y() > limits.max_payload) {
    // too heavy to carry: back where it came from
    start_put_back(in, "more than " + fixed(limits.max_payload / kGravity, 2));
  } else if (contact.norm() > limits.max_force) {
    fail(GraspFailure::force_limit,
         "force limit: " + std::to_string(contact.norm()) + " N > " + std::to_string(limits.max_force) + " N in " +
             to_string(phase_),
         in.time);
  } else if (const double limit = carrying ? limits.max_carry_torque : limits.max_torque; in.torque.norm() > limit) {
    fail(GraspFailure::torque_limit,
         "torque limit: " + std::to_string(in.torque.norm()) + " N m > " + std::to_string(limit) + " N m in " +
             to_string(phase_),
         in.time);
  } else if (in.time - phase_start_ > limits.phase_timeout) {
    fail(GraspFailure::phase_timeout, std::string("timeout in ") + to_string(phase_), in.time);
  }
  return true;
}

GraspOutput BookGrasp::step_phase(const GraspInputs& in) {
  const ExtractionParameters& x = p_.extraction;
  switch (phase_) {
    case GraspPhase::reach:
      return reach(in);
    case GraspPhase::left_nail:
      return left_nail(in);
    case GraspPhase::right_nail:
      return right_nail(in);
    case GraspPhase::close:
      return squeeze(in, GraspPhase::extract);
    case GraspPhase::extract:
      return move_to_depth(in, grasp_z_ - x.first_pull, x.pull_speed, x.move_acceleration, GraspPhase::release);
    case GraspPhase::release:
      return release(in);
    case GraspPhase::regrasp:
      return regrasp(in);
    case GraspPhase::grip:
      return squeeze(in, GraspPhase::pull_out);
    case GraspPhase::pull_out:
      return pull_out(in);
    case GraspPhase::hold:
      return hold(in);
    case GraspPhase::put_back:
      return put_back(in);
    case GraspPhase::retreat:
      return retreat(in);
    case GraspPhase::done:
    case GraspPhase::failed:
      break;
  }
  return {};
}

// the push and the speed toward the books

double BookGrasp::toward_books(const GraspInputs& in, double speed, std::optional<double> expected_contact) {
  // in contact: the force law. Near where a spine was last felt, or where one is expected,
  // no faster than contact_zone_speed even when nothing pushes back; only clear of both at the
  // phase's speed. A nail that bounces off a spine must not come back at full speed, or the
  // push becomes a limit cycle of hard knocks that drives the book into the shelf
  const PushParameters& q = p_.push;
  if (push(in) > q.blocked_force) blocked_z_ = std::max(blocked_z_.value_or(in.position.z()), in.position.z());
  const double z = in.position.z();
  const bool near_blocked = blocked_z_ && z < *blocked_z_ + q.contact_zone;
  const bool near_expected =
      expected_contact && z > *expected_contact - q.contact_zone && z < *expected_contact + q.contact_zone;
  double v = near_blocked || near_expected ? std::min(speed, q.contact_zone_speed) : speed;
  if (push(in) >= q.free_force) {
    ForceLawParameters law = q.law;
    law.max_speed = speed;
    v = force_law(push(in), law);
  }
  // and the speed toward the books rises at a bounded rate (it drops at once)
  return limit_z_speed(in, v, q.acceleration, false);
}

double BookGrasp::limit_z_speed(const GraspInputs& in, double v, double acceleration, bool both_ways) {
  const double dt = in.time - forward_time_;
  const double step = acceleration * (dt > 0.0 && dt < 0.1 ? dt : 0.002);
  if (v > forward_speed_ + step) v = forward_speed_ + step;
  if (both_ways && v < forward_speed_ - step) v = forward_speed_ - step;
  forward_speed_ = v;
  forward_time_ = in.time;
  return v;
}

double BookGrasp::press_in_gap(const GraspInputs& in) {
  const PushParameters& q = p_.push;
  const double v = std::clamp(q.gap_gain * (q.gap_force - push(in)), -q.insert_speed, q.insert_speed);
  return limit_z_speed(in, v, q.acceleration, false);
}

double BookGrasp::press(const GraspInputs& in, double force, double speed) {
  ForceLawParameters law = p_.push.law;
  law.desired_force = force;
  law.max_speed = speed;
  return limit_z_speed(in, force_law(push(in), law), p_.push.acceleration, false);
}

// the reach

GraspOutput BookGrasp::reach(const GraspInputs& in) {
  phase_fresh_ = false;
  GraspOutput out;
  out.wants_vision = true;
  if (in.awaiting_target) return out;
  const ReachParameters& r = p_.reach;
  const bool servoing = in.vision.has_value();
  // the TFF split (Figure 10): vision along the books (and their tilt), force toward them;
  // far from the books (by their plane) the force law may go faster, it has nothing to feel
  Twist force_twist = Twist::Zero();
  force_twist[axis::vz] = toward_books(in, p_.push.law.max_speed);
  const bool far = in.distance_to_books && *in.distance_to_books > r.slow_down_distance;
  force_twist[axis::vz] = guarded_speed(in, force_twist[axis::vz], far);
  Twist vision_twist = servoing ? *in.vision : Twist::Zero();
  if (!servoing && in.drift_per_forward) vision_twist[axis::vx] = *in.drift_per_forward * force_twist[axis::vz];
  out.twist = hybrid_twist(selection_matrix({axis::vx, axis::wz}), vision_twist, force_twist);
  // vision done: the nails go level for the insertion
  const bool levelling = !servoing && in.vision_converged;
  if (levelling) level(in, out.twist);
  out.compliant = compliant({axis::vz});
  // far from the books (by their plane) a push is the tool's own inertia, not contact
  touching_cycles_ = push(in) >= r.contact_force && !far ? touching_cycles_ + 1 : 0;
  const bool touching = touching_cycles_ >= r.contact_cycles;
  if (touching && !contact_time_) {
    contact_time_ = in.time;
    events_.push_back({in.time, GraspPhase::reach, "first contact"});
  }
  // both laws converged, the nails level: vision is dropped, force alone goes on; depths
  // are counted from here
  if (touching && in.vision_converged && std::abs(in.pitch) < r.level_tolerance) {
    contact_z_ = in.position.z();
    contact_pitch_ = in.pitch;
    contact_roll_ = in.roll;
    enter(GraspPhase::left_nail, in.time,
          "contact made, visual servo converged, tool " + std::to_string(units::degrees(in.pitch)) +
              " deg off level, rolled " + std::to_string(units::degrees(in.roll)) + " deg");
    blocked_z_ = in.position.z();
    slide_start_x_ = in.position.x();
  }
  return out;
}

double BookGrasp::guarded_speed(const GraspInputs& in, double force_law_speed, bool far) const {
  const ReachParameters& r = p_.reach;
  if (!(far && push(in) < p_.push.blocked_force * 4.0)) return force_law_speed;
  // a guarded move: nothing to feel yet, so go faster, slowing to the force law's speed;
  // while the servo has not converged the approach leaves it time to
  const double fastest = in.vision_converged ? r.free_speed : r.servo_speed;
  return std::min(
      p_.push.law.max_speed + braking_speed(*in.distance_to_books - r.slow_down_distance, fastest, r.deceleration),
      fastest);
}

// the left nail

GraspOutput BookGrasp::left_nail(const GraspInputs& in) {
  if (auto* wedging = std::get_if<Wedge>(&left_step_)) return wedge_left_nail(in, *wedging);
  if (const auto* to_side = std::get_if<LeftReturnToSide>(&left_step_))
    return return_left_nail(in, to_side->drop_x, false);
  if (const auto* to_seam = std::get_if<LeftReturnToFlushSeam>(&left_step_))
    return return_left_nail(in, to_seam->seam_x, true);
  return slide_left_nail(in, std::get<LeftSlide>(left_step_));
}

GraspOutput BookGrasp::slide_left_nail(const GraspInputs& in, LeftSlide& slide) {
  phase_fresh_ = false;
  if (track_left_drop(in, slide)) {
    const double drop_z = *slide.drop_z;
    const double drop_x = slide.drop_x;
    left_step_ = LeftReturnToSide{drop_x};
    events_.push_back({in.time, GraspPhase::left_nail,
                       "on a neighbour " + std::to_string((in.position.z() - drop_z) * 1000.0) +
                           " mm behind the spine: back to the book's side"});
    return return_left_nail(in, drop_x, false);
  }
  GraspOutput out;
  const PushParameters& q = p_.push;
  const SlideParameters& s = p_.slide;
  const bool in_gap = in.position.z() > *contact_z_ + p_.wedge.depth;
  out.twist[axis::vz] = in_gap ? press_in_gap(in) : toward_books(in, q.insert_speed);
  // blocked by the spine: follow it to the left, slowly where its side is expected (an
  // admittance sideways: if the spine drags, the slide gives way rather than pushing the
  // books along). Anything ahead that is not clearly free is a spine to follow: a push between
  // the free and the blocked force is a book that yields (turns) under the nail
  const bool blocked = push(in) > q.free_force;
  const bool fast = slide_start_x_ - in.position.x() < fast_slide_;
  // the slow slide stalls at stall_force sideways, so that a seam's hold can be felt
  const double speed = fast ? s.speed : s.seam_speed;
  const double gain = fast ? q.lateral_force_gain : s.seam_speed / s.stall_force;
  if (blocked && !in_gap) out.twist[axis::vx] = -speed + gain * in.force.x();
  if (in_gap) out.twist[axis::vx] += pre_open(in, out);
  out.compliant = compliant({axis::vx, axis::vz});
  end_slide_step(in, slide);
  return out;
}

bool BookGrasp::track_left_drop(const GraspInputs& in, LeftSlide& slide) {
  // wedge.depth past the contact depth the nail is in its gap: what it feels then is the
  // books' sides dragging, not a spine to follow or to stop at
  const bool in_gap = in.position.z() > *contact_z_ + p_.wedge.depth;
  // the nail dropped off the spine's edge and is blocked again further in, short of its gap:
  // it may be on a neighbour standing back from the book, past the seam at the book's side
  if (!in_gap && !slide.drop_z && push(in) < p_.push.free_force) {
    slide.drop_z = in.position.z();
    slide.drop_x = in.position.x();
    left_side_x_ = left_nail_x(in);
  } else if (!in_gap && slide.drop_z && !slide.after_return && push(in) > p_.push.blocked_force) {
    if (in.position.z() > *slide.drop_z + p_.push.recess_step) return true;
    // the push only dipped: still on the spine, or on a neighbour flush with it (within
    // recess_step). The first dip of the slow slide is kept: should no gap follow, the seam
    // beside such a neighbour was there (not the push's bounce off the spine right after the
    // first contact, within first_dip_skip of the slide's start)
    const double slid = slide_start_x_ - slide.drop_x;
    if (!slide.flush_seam_x && side_expected_ && slid >= std::max(fast_slide_, p_.slide.first_dip_skip)) {
      slide.flush_seam_x = slide.drop_x;
    }
    slide.drop_z.reset();
  }
  return false;
}

void BookGrasp::end_slide_step(const GraspInputs& in, LeftSlide& slide) {
  const SlideParameters& s = p_.slide;
  const double slid = slide_start_x_ - in.position.x();
  // held sideways by a neighbour's side, or by its corner with the wedge's edge sunk into the
  // seam: a gap narrower than the nail, to be parted
  if (in.force.x() > s.caught_force && slid <= max_slide_) {
    start_left_wedge(in, "caught in a seam " + std::to_string(slid * 1000.0) + " mm along the spine: wedging");
    return;
  }
  if (std::abs(in.force.x()) > s.max_side_force) {
    // the nail drags the neighbours along instead of dropping into a gap: stop before they move
    fail(GraspFailure::books_pushed_aside,
         "no gap at the left of the book: the nail pushes the books aside (" + std::to_string(in.force.x()) +
             " N sideways)",
         in.time);
  } else if (slid > max_slide_ && slide.flush_seam_x && !slide.after_return) {
    // no gap: the books are pressed, and the neighbour's spine is flush with the book's. The
    // seam is where the push first dipped: back there, until the book's side holds the nail,
    // and wedge
    const double seam_x = *slide.flush_seam_x;
    left_step_ = LeftReturnToFlushSeam{seam_x};
    events_.push_back({in.time, GraspPhase::left_nail,
                       "no gap within " + std::to_string(max_slide_ * 1000.0) + " mm: back to the first dip, " +
                           std::to_string((slide_start_x_ - seam_x) * 1000.0) +
                           " mm along the spine, a seam beside a flush neighbour"});
  } else if (slid > max_slide_) {
    fail(GraspFailure::no_gap, "no gap at the left of the book within " + std::to_string(max_slide_ * 1000.0) + " mm",
         in.time);
  } else if (in.position.z() >= *contact_z_ + p_.push.left_nail_depth) {
    enter(GraspPhase::right_nail, in.time, "left nail in");
  }
}

GraspOutput BookGrasp::return_left_nail(const GraspInputs& in, double target_x, bool to_flush_seam) {
  GraspOutput out;
  const SlideParameters& s = p_.slide;
  // back to the right along the neighbour, lightly pressed, until the book's side holds the
  // nail: its edge then lies over the seam, and the wedge parts the neighbour from there
  out.twist[axis::vz] = press(in, p_.push.law.desired_force, p_.push.contact_zone_speed);
  // (fast while still a seam zone short of the target: from the slide's bound, back to a flush
  // seam; a hold met on the way is another book's seam, not this one's side)
  const bool near_drop = in.position.x() >= target_x - s.seam_zone;
  out.twist[axis::vx] = (near_drop ? s.seam_speed : s.speed) + s.seam_speed / s.stall_force * in.force.x();
  out.compliant = compliant({axis::vx, axis::vz});
  if (in.force.x() < -s.caught_force && near_drop) {
    start_left_wedge(in, "at the book's side, " + std::to_string((in.position.x() - target_x) * 1000.0) +
                             " mm right of the drop: wedging");
  } else if (in.position.x() > target_x + s.seam_zone) {
    // no side: the drop was the book itself turning or giving way, not a neighbour standing
    // back; the slide goes on to the left, and does not come back again
    if (to_flush_seam) {
      // the slide has been to its bound already: there is no gap
      fail(GraspFailure::no_gap,
           "no gap at the left of the book within " + std::to_string(max_slide_ * 1000.0) +
               " mm, nor a side at its first dip",
           in.time);
      return out;
    }
    LeftSlide slide_on;
    slide_on.after_return = true;
    left_step_ = slide_on;
    events_.push_back({in.time, GraspPhase::left_nail, "no side within the seam zone: on along the spine"});
  }
  return out;
}

void BookGrasp::start_left_wedge(const GraspInputs& in, std::string note) {
  // the nail's edge is over the seam: the book's left side is there
  left_step_ = Wedge{in.time, in.position.z(), false};
  left_side_x_ = left_nail_x(in);
  events_.push_back({in.time, GraspPhase::left_nail, std::move(note)});
}

GraspOutput BookGrasp::wedge_left_nail(const GraspInputs& in, Wedge& wedging) {
  phase_fresh_ = false;
  GraspOutput out;
  const WedgeParameters& w = p_.wedge;
  // the lean holds the nail on the neighbour's side, so its edge stays in the seam; a
  // neighbour that gives way is not chased
  const double lean = wedging.parted || in.force.x() < 0.5 * w.lean_force ? 0.0 : w.lean_force;
  out.twist[axis::vx] = in.force.x() > 0.0 || wedging.parted ? p_.push.lateral_force_gain * (in.force.x() - lean) : 0.0;
  out.compliant = compliant({axis::vx, axis::vz});
  const WedgeStatus status = wedge(in, wedging, wedging.caught_z, "left", out);
  if (status == WedgeStatus::timed_out) {
    fail_unparted(in, wedging.start, "left");
  } else if (status == WedgeStatus::going && in.position.z() >= *contact_z_ + p_.push.left_nail_depth) {
    enter(GraspPhase::right_nail, in.time, wedging.parted ? "left nail in, wedged" : "left nail in");
  }
  return out;
}

// either nail's wedge

BookGrasp::WedgeStatus BookGrasp::wedge(const GraspInputs& in, Wedge& wedging, double entry_z, const std::string& side,
                                        GraspOutput& out) {
  const WedgeParameters& w = p_.wedge;
  // push harder, a little at a time; once in, the books squeeze the nail and the same push
  // carries it on
  const double force = wedge_push(in, wedging.start);
  // parted, the nail goes on under the in-gap law's gain
  const double parted_speed = std::clamp(p_.push.gap_gain * (force - push(in)), 0.0, p_.push.insert_speed);
  out.twist[axis::vz] = wedging.parted ? limit_z_speed(in, parted_speed, p_.push.acceleration, false)
                                       : press(in, force, p_.push.contact_zone_speed);
  if (!wedging.parted && in.position.z() > entry_z + w.depth && push(in) < w.parted_push) {
    wedging.parted = true;
    events_.push_back({in.time, phase_, "the wedge parted the books"});
  }
  if (!wedging.parted && in.position.z() > entry_z + w.depth + w.give_way) {
    fail(GraspFailure::book_slides_back,
         "no gap at the " + side + " of the book: it slides back under the wedge (" +
             std::to_string((in.position.z() - entry_z) * 1000.0) + " mm in, still pushing " +
             std::to_string(push(in)) + " N)",
         in.time);
    return WedgeStatus::failed;
  }
  if (std::abs(in.force.x()) > w.max_side_force) {
    fail(GraspFailure::books_pushed_aside,
         "no gap at the " + side + " of the book: parting it moves the books aside (" + std::to_string(in.force.x()) +
             " N sideways)",
         in.time);
    return WedgeStatus::failed;
  }
  if (!wedging.parted && in.time - wedging.start > w.timeout) return WedgeStatus::timed_out;
  return WedgeStatus::going;
}

double BookGrasp::wedge_push(const GraspInputs& in, double start) const {
  return std::min(p_.wedge.max_force, p_.push.law.desired_force + p_.wedge.force_rate * (in.time - start));
}

void BookGrasp::fail_unparted(const GraspInputs& in, double start, const std::string& side) {
  fail(GraspFailure::books_do_not_part,
       "no gap at the " + side + " of the book: the books do not part at " + std::to_string(wedge_push(in, start)) +
           " N",
       in.time);
}

// the right nail

GraspOutput BookGrasp::right_nail(const GraspInputs& in) {
  phase_fresh_ = false;
  // the right nail's tip is the left one's lead behind it: it meets the spine there
  const double right_contact_z = *contact_z_ + nail_lead();
  measure_left_drag(in, right_contact_z);
  if (std::holds_alternative<RightApproach>(right_step_) || opening()) return approach_right_nail(in, right_contact_z);
  return wedge_right_nail(in, right_contact_z);
}

void BookGrasp::measure_left_drag(const GraspInputs& in, double right_contact_z) {
  // until the right nail is near its spine, the push is the left nail's drag between the
  // books, which the rest of the phase does not count as the right nail's
  if (in.position.z() < right_contact_z - p_.push.contact_zone && !opening()) {
    drag_sum_ += std::max(-in.force.z(), 0.0);
    ++drag_cycles_;
    push_offset_ = drag_sum_ / drag_cycles_;
  }
}

GraspOutput BookGrasp::approach_right_nail(const GraspInputs& in, double right_contact_z) {
  GraspOutput out;
  const PushParameters& q = p_.push;
  const double pre_open_follow = pre_open(in, out);
  // as for the left nail: past the spine by wedge.depth, the right nail is in its gap too
  const bool in_gap = !opening() && in.position.z() > right_contact_z + p_.wedge.depth;
  out.twist[axis::vz] = in_gap ? press_in_gap(in) : toward_books(in, q.insert_speed, right_contact_z);
  // the right nail meets the spine only once the jaws have stopped pre-opening: met while
  // they still open at open_speed, its knock on the spine and their sweep along it read as a
  // seam's hold, and the wedge then pushes on the spine's face, which never parts
  const bool jaws_sweeping = pre_opened_ && !opening() && in.gripper_speed > p_.slide.seam_speed;
  const double wait_z = right_contact_z - q.contact_zone;
  if (!in_gap && jaws_sweeping && push(in) <= q.blocked_force && in.position.z() < wait_z + 1e-4) {
    out.twist[axis::vz] = std::min(
        out.twist[axis::vz], braking_speed(wait_z - in.position.z(), q.insert_speed, p_.extraction.move_acceleration));
  }
  // the lateral force is minimised; while opening, the tool also follows half the opening
  // so that the inserted left nail stays where it is
  out.twist[axis::vx] = q.lateral_force_gain * in.force.x();
  const bool blocked = push(in) > q.blocked_force;
  // near the seen width the right nail's edge is near the book's side: open slowly there
  const bool near_side = seen_width_ && in.gripper_width > *seen_width_ - p_.right_nail.seam_zone;
  const double speed = near_side ? p_.slide.seam_speed : p_.right_nail.open_speed;
  if (start_right_wedge_if_held(in, blocked, out)) return out;
  open_or_drop(in, blocked, speed, out);
  if (const auto* opening_jaws = std::get_if<RightOpening>(&right_step_))
    out.twist[axis::vx] += 0.5 * opening_jaws->speed;
  out.twist[axis::vx] += pre_open_follow;
  out.compliant = compliant({axis::vx, axis::vz});
  end_right_step(in, out);
  return out;
}

bool BookGrasp::start_right_wedge_if_held(const GraspInputs& in, bool blocked, GraspOutput& out) {
  const double seam_speed = p_.slide.seam_speed;
  const double grip = p_.wedge.grip_force;
  if (opening() && in.force.x() < -p_.slide.caught_force) {
    // a neighbour's side or corner holds the right nail: a gap narrower than the nail
    start_right_wedge(in, "caught in a seam at " + std::to_string(in.gripper_width * 1000.0) + " mm: wedging");
    out.gripper = hal::GripperCommand{std::min(in.gripper_width + 0.002, p_.gripper.max_width), seam_speed, grip};
    return true;
  }
  const double past_side = right_side_known() ? in.gripper_width - right_side_width(in) : 0.0;
  if (opening() && blocked && past_side > p_.right_nail.past_side_margin + width_uncertainty_) {
    // past the book's side and still blocked: the nail presses a neighbour's side, which gives
    // way (a neighbour standing proud of the book), and opening on would push it along
    start_right_wedge(in, "blocked " + std::to_string(past_side * 1000.0) + " mm past the book's right side: wedging");
    out.gripper = hal::GripperCommand{in.gripper_width, seam_speed, grip};
    return true;
  }
  if (blocked && right_drop_z_ && in.position.z() > *right_drop_z_ + p_.push.recess_step) {
    // the nail dropped off the spine's edge and met another spine further in: a neighbour
    // standing back from the book. The seam is at the book's side, behind the nail: close
    // onto the side, gently, and part the neighbour from there (or, should it not part, grip
    // the strip of side it leaves bare)
    const double target = std::max(in.gripper_width - 0.003, 0.0);
    right_step_ = RightReturnToSide{in.time, target};
    events_.push_back({in.time, GraspPhase::right_nail,
                       "on a neighbour " + std::to_string((in.position.z() - *right_drop_z_) * 1000.0) +
                           " mm behind the spine: back to the book's side and wedging"});
    out.gripper = hal::GripperCommand{target, seam_speed, grip};
    return true;
  }
  return false;
}

void BookGrasp::start_right_wedge(const GraspInputs& in, std::string note) {
  right_step_ = RightWedge{Wedge{in.time, in.position.z(), false}, false};
  events_.push_back({in.time, GraspPhase::right_nail, std::move(note)});
}

void BookGrasp::open_or_drop(const GraspInputs& in, bool blocked, double speed, GraspOutput& out) {
  RightOpening* const opening_jaws = std::get_if<RightOpening>(&right_step_);
  if (!opening_jaws && blocked) {
    right_step_ = RightOpening{speed};
    out.gripper = hal::GripperCommand{p_.gripper.max_width, speed, 20.0};
  } else if (opening_jaws && push(in) < p_.push.free_force && !short_of_right_side(in)) {
    // the nail dropped off the spine's edge: into the gap, or onto a neighbour further in
    right_step_ = RightApproach{};
    right_drop_z_ = in.position.z();
    out.gripper = hal::GripperCommand{in.gripper_width, p_.right_nail.open_speed, 20.0};
  } else if (opening_jaws && speed != opening_jaws->speed) {
    opening_jaws->speed = speed;
    out.gripper = hal::GripperCommand{p_.gripper.max_width, speed, 20.0};
  }
}

void BookGrasp::end_right_step(const GraspInputs& in, GraspOutput& out) {
  if (in.gripper_width >= p_.gripper.max_width - 0.002) {
    fail(GraspFailure::wider_than_jaws, "the book is wider than the gripper opens", in.time);
  } else if (opening() && seen_width_ && in.gripper_width > *seen_width_ + p_.right_nail.width_tolerance) {
    fail(GraspFailure::no_gap,
         "no gap at the right of the book: the jaws are " + std::to_string((in.gripper_width - *seen_width_) * 1000.0) +
             " mm wider than its spine was seen and the right nail is still blocked",
         in.time);
  } else if (in.position.z() >= *contact_z_ + p_.push.both_nails_depth) {
    out.gripper = hal::GripperCommand{in.gripper_width, p_.right_nail.open_speed, 20.0};
    enter(GraspPhase::close, in.time, "both nails in");
  }
}

double BookGrasp::left_nail_x(const GraspInputs& in) { return in.position.x() - 0.5 * in.gripper_width; }

bool BookGrasp::right_side_known() const { return seen_width_ && left_side_x_; }

bool BookGrasp::short_of_right_side(const GraspInputs& in) const {
  // a push that falls with the jaws well short of the book's right side is not the spine's
  // edge: a light touch on the spine, or the book giving way under it
  return right_side_known() && in.gripper_width < right_side_width(in) - p_.right_nail.drop_zone - width_uncertainty_;
}

double BookGrasp::right_side_width(const GraspInputs& in) const {
  // the left nail stands at the left side, or left of it by what it moved since it found it
  return *seen_width_ + std::max(0.0, *left_side_x_ - left_nail_x(in));
}

double BookGrasp::pre_open(const GraspInputs& in, GraspOutput& out) {
  // once the left nail is in its gap and while the right nail is short of the spine, the jaws
  // open toward the spine's seen width; the tool follows half the opening so that the
  // inserted left nail stays where it is
  const RightNailParameters& r = p_.right_nail;
  const bool short_of_spine = in.position.z() < *contact_z_ + nail_lead() - p_.push.contact_zone;
  // a leaning book's right nail goes past its right side, not onto its spine: opening against
  // the spine drags the book upright
  const double target = leaning() && right_side_known() ? right_side_width(in) + r.lean_clearance
                                                        : (seen_width_ ? *seen_width_ - r.pre_open_margin : 0.0);
  if (seen_width_ && short_of_spine && !pre_opened_ && !opening() && !right_drop_z_ &&
      target > in.gripper_width + 0.0005) {
    pre_opened_ = true;
    out.gripper = hal::GripperCommand{target, r.open_speed, 20.0};
  }
  return pre_opened_ && !opening() ? 0.5 * std::max(in.gripper_speed, 0.0) : 0.0;
}

GraspOutput BookGrasp::wedge_right_nail(const GraspInputs& in, double right_contact_z) {
  GraspOutput out;
  // the jaws lean the nail on the seam with a small force (the command given when the wedge
  // started); the tool gives way sideways; the push rises as for the left nail
  out.twist[axis::vx] = p_.push.lateral_force_gain * in.force.x();
  out.compliant = compliant({axis::vx, axis::vz});
  if (const auto* back = std::get_if<RightReturnToSide>(&right_step_)) {
    return_right_nail(in, *back, out);
    return out;
  }
  if (std::holds_alternative<RightEase>(right_step_)) {
    ease_onto_bare_strip(in, out);
    return out;
  }
  RightWedge& wedging = std::get<RightWedge>(right_step_);
  const WedgeStatus status = wedge(in, wedging.wedge, std::max(wedging.wedge.caught_z, right_contact_z), "right", out);
  if (status == WedgeStatus::failed) return out;
  if (status == WedgeStatus::timed_out) {
    // a neighbour standing back leaves the book's side bare in front of its spine, and the
    // right nail lies on that strip: deep enough, the nails pull the book out by it (the
    // first pull), and the pads then regrasp it
    if (!wedging.side_met) {
      fail_unparted(in, wedging.wedge.start, "right");
      return out;
    }
    right_step_ = RightEase{};
    out.twist[axis::vz] = press(in, p_.push.free_force, p_.push.contact_zone_speed);
    return out;
  }
  if (seen_width_ && in.gripper_width > *seen_width_ + p_.right_nail.width_tolerance) {
    fail(GraspFailure::no_gap,
         "no gap at the right of the book: the jaws are " + std::to_string((in.gripper_width - *seen_width_) * 1000.0) +
             " mm wider than its spine was seen",
         in.time);
  } else if (in.position.z() >= *contact_z_ + p_.push.both_nails_depth) {
    out.gripper = hal::GripperCommand{in.gripper_width, p_.right_nail.open_speed, 20.0};
    enter(GraspPhase::close, in.time, wedging.wedge.parted ? "both nails in, wedged" : "both nails in");
  }
  return out;
}

void BookGrasp::return_right_nail(const GraspInputs& in, RightReturnToSide back, GraspOutput& out) {
  // back to the book's side: the nail barely touches the neighbour's spine, or its friction
  // holds the gently closing jaws; the wedge starts once they stop on the side
  out.twist[axis::vz] = press(in, p_.push.free_force, p_.push.contact_zone_speed);
  if (in.time - back.start > p_.extraction.settle_time && jaws_settled(in)) {
    // stopped well short of where they were sent: on the book's side, not on nothing
    const bool side_met = in.gripper_width > back.target_width + kSideStopMargin;
    right_step_ = RightWedge{Wedge{in.time, in.position.z(), false}, side_met};
    events_.push_back({in.time, GraspPhase::right_nail,
                       "at the book's side, " + std::to_string(in.gripper_width * 1000.0) + " mm: wedging"});
  }
}

void BookGrasp::ease_onto_bare_strip(const GraspInputs& in, GraspOutput& out) {
  // the wedge's push eases off the neighbour before the nails close on the strip
  out.twist[axis::vz] = press(in, p_.push.free_force, p_.push.contact_zone_speed);
  if (push(in) >= p_.push.blocked_force) return;
  // the strip is as deep as the nail now stands past its drop off the spine's edge (the wedge
  // may have pushed the neighbour back, baring more)
  const double strip = in.position.z() - *right_drop_z_;
  if (strip < p_.right_nail.min_bare_strip) {
    fail(GraspFailure::books_do_not_part,
         "no gap at the right of the book: the books do not part, and the recessed neighbour leaves only " +
             std::to_string(strip * 1000.0) + " mm of its side bare",
         in.time);
    return;
  }
  out.gripper = hal::GripperCommand{in.gripper_width, p_.right_nail.open_speed, 20.0};
  enter(GraspPhase::close, in.time,
        "the recessed neighbour does not part: the nails grip the book by the " + std::to_string(strip * 1000.0) +
            " mm of its side left bare");
}

// the extraction

GraspOutput BookGrasp::squeeze(const GraspInputs& in, GraspPhase next) {
  const ExtractionParameters& x = p_.extraction;
  GraspOutput out;
  if (phase_fresh_) {
    out.gripper = hal::GripperCommand{0.0, x.close_speed, x.grip_force};
    phase_fresh_ = false;
  }
  // the jaws centre themselves on the book: give way to the lateral force
  out.twist[axis::vx] = p_.push.lateral_force_gain * in.force.x();
  out.compliant = compliant({axis::vx});
  if (!jaws_settled(in)) return out;
  if (in.gripper_width < x.empty_width) {
    fail(GraspFailure::closed_on_nothing,
         std::string(phase_ == GraspPhase::grip ? "the pads" : "the nails") + " closed on nothing", in.time);
    return out;
  }
  if (phase_ == GraspPhase::close && seen_width_ && in.gripper_width > *seen_width_ + p_.right_nail.width_tolerance) {
    fail(GraspFailure::holds_more_than_book,
         "the nails hold more than the book: " + std::to_string(in.gripper_width * 1000.0) +
             " mm against its spine seen " + std::to_string(*seen_width_ * 1000.0) + " mm",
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
    drawn_ = grasp_z_ - in.position.z();
    out.gripper = hal::GripperCommand{target, 0.05, 20.0};
    phase_fresh_ = false;
  }
  if (in.gripper_width >= target - 0.001 || jaws_settled(in)) enter(GraspPhase::regrasp, in.time);
  return out;
}

GraspOutput BookGrasp::regrasp(const GraspInputs& in) {
  const ExtractionParameters& x = p_.extraction;
  // opened barely wider than the book and still centred on it, the nails slide back along
  // its sides into the gaps they came out of, so the pads reach deep enough into a first
  // pull short enough to leave a shallow book's centre of mass on the board
  // (contact_z_ is the tcp where the long nail's tip touched the spines)
  GraspOutput out =
      move_to_depth(in, *contact_z_ + x.regrasp_reentry, x.pull_speed, x.regrasp_acceleration, GraspPhase::grip);
  // the book came out less than pulled, or stands proud: the pads stop where they touch
  // (the release's own jolt is not contact: the push must last, after some travel)
  touching_cycles_ = push(in) > x.regrasp_force ? touching_cycles_ + 1 : 0;
  const bool travelled = in.position.z() - phase_entry_position_.z() > 0.005;
  if (phase_ == GraspPhase::regrasp && travelled && touching_cycles_ >= 2 * p_.reach.contact_cycles) {
    out.twist[axis::vz] = 0.0;
    enter(GraspPhase::grip, in.time, "pads stopped by contact");
  }
  return out;
}

GraspOutput BookGrasp::pull_out(const GraspInputs& in) {
  const ExtractionParameters& x = p_.extraction;
  if (phase_fresh_) pull_out_start_ = in.position;
  phase_fresh_ = false;
  GraspOutput out;
  if (pull_out_step_ == PullOutStep::lift) {
    const double remaining = (phase_entry_position_.y() - x.lift) - in.position.y();
    out.twist[axis::vy] = braking_speed(remaining, x.lift_speed, x.move_acceleration);
    if (std::abs(remaining) < 0.0005) pull_out_step_ = PullOutStep::draw;
    return out;
  }
  const double remaining = (phase_entry_position_.z() - x.pull_out) - in.position.z();
  out.twist[axis::vz] = limit_z_speed(in, braking_speed(remaining, x.pull_out_speed, x.pull_out_acceleration),
                                      x.pull_out_acceleration, true);
  if (std::abs(remaining) < 0.002) {
    clear_time_ = in.time;
    enter(GraspPhase::hold, in.time, "book clear of the shelf");
  }
  return out;
}

GraspOutput BookGrasp::hold(const GraspInputs& in) {
  // clear of the shelf, the book hangs on the pads: once the draw's braking has died out its
  // weight is the force down, averaged to the hold's end
  const ExtractionParameters& x = p_.extraction;
  if (in.time - phase_start_ >= x.weigh_settle) {
    weight_sum_ += in.force.y();
    ++weight_cycles_;
  }
  if (in.time - phase_start_ < x.hold_time) return {};
  if (weight_cycles_ == 0) {
    enter(GraspPhase::done, in.time, "holding the book");
    return {};
  }
  const double mass = weight_sum_ / weight_cycles_ / kGravity;
  weighed_mass_ = mass;
  if (mass > max_book_mass_) {
    start_put_back(in, fixed(mass, 2));
  } else {
    enter(GraspPhase::done, in.time, "holding the book, weighed " + fixed(mass, 2) + " kg");
  }
  return {};
}

void BookGrasp::start_put_back(const GraspInputs& in, const std::string& weight) {
  put_back_reason_ = "refused: the book weighs " + weight + " kg on the wrist sensor, the grip holds at most " +
                     fixed(max_book_mass_, 2) + " kg; put back";
  enter(GraspPhase::put_back, in.time, "weighed " + weight + " kg, more than the grip holds: putting it back");
}

GraspOutput BookGrasp::put_back(const GraspInputs& in) {
  // the pull-out backwards: in to where it started, down onto the board; then the first
  // pull's draw pushed back, until the book stands against its old place
  const ExtractionParameters& x = p_.extraction;
  phase_fresh_ = false;
  GraspOutput out;
  if (put_back_step_ == PutBackStep::back_in) {
    const double remaining = pull_out_start_.z() - in.position.z();
    out.twist[axis::vz] =
        limit_z_speed(in, braking_speed(remaining, x.pull_speed, x.move_acceleration), x.move_acceleration, true);
    // a book that slipped out in the grip meets its old place before the tool is back: home
    // (only near the end: a heavy book swinging in the pads pushes and pulls on the way)
    const bool home = remaining < x.first_pull && push(in) > x.put_back_force;
    if (home) drawn_ = 0.0;
    if (std::abs(remaining) < 0.0015 || home) {
      out.twist[axis::vz] = 0.0;
      put_back_step_ = PutBackStep::lower;
    }
    return out;
  }
  if (put_back_step_ == PutBackStep::lower) {
    const double remaining = pull_out_start_.y() - in.position.y();
    out.twist[axis::vy] = braking_speed(remaining, x.lift_speed, x.move_acceleration);
    if (std::abs(remaining) < 0.0005) {
      put_back_step_ = PutBackStep::push;
      push_start_z_ = in.position.z();
    }
    return out;
  }
  const double remaining = push_start_z_ + drawn_ - in.position.z();
  out.twist[axis::vz] =
      limit_z_speed(in, braking_speed(remaining, x.pull_speed, x.move_acceleration), x.move_acceleration, true);
  if (std::abs(remaining) < 0.0015 || push(in) > x.put_back_force) {
    out.twist[axis::vz] = 0.0;
    fail(GraspFailure::refused_too_heavy, put_back_reason_, in.time);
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

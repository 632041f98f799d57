#include "librarian/evaluation/grasp_referee.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "librarian/common/error.h"
#include "librarian/common/seed_streams.h"
#include "librarian/common/units.h"
#include "librarian/controllers/grasp_episode.h"
#include "librarian/kinematics/inverse_kinematics.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian/lcc/call_number.h"
#include "librarian/tasks/reach_planning.h"
#include "librarian/tasks/robot_session.h"

namespace librarian::evaluation {
namespace {

Eigen::Vector3d vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

// the base stands square to the books, the arm's mount `standoff` behind the tcp
Eigen::Vector3d base_pose_for(const Eigen::Isometry3d& world_T_tcp, const BookFrame& f, double standoff,
                              double mount_forward) {
  const Eigen::Vector3d centre = world_T_tcp.translation() - (standoff + mount_forward) * f.z;
  return {centre.x(), centre.y(), std::atan2(f.z.y(), f.z.x())};
}

Eigen::Isometry3d world_T_base(const Eigen::Vector3d& pose) { return tasks::planar_pose(pose.x(), pose.y(), pose.z()); }

int body_of(const sim::RobotWorld& world, const scene::GeneratedBook& book) {
  return world.model().id(mjOBJ_BODY, "book_" + std::to_string(book.id));
}

// the left nail's left face, where the simulation has it
Eigen::Vector3d true_left_nail_face(const sim::RobotWorld& world) {
  const int geom = world.model().id(mjOBJ_GEOM, "nail_left");
  const mjData* d = world.data().get();
  const Eigen::Vector3d centre(d->geom_xpos[3 * geom], d->geom_xpos[3 * geom + 1], d->geom_xpos[3 * geom + 2]);
  const Eigen::Vector3d x_axis(d->geom_xmat[9 * geom], d->geom_xmat[9 * geom + 3], d->geom_xmat[9 * geom + 6]);
  return centre - world.model().get()->geom_size[3 * geom] * x_axis;
}

// what the gripper's geoms touch, for trace logs
void log_gripper_contacts(const sim::RobotWorld& world) {
  const mjModel* m = world.model().get();
  const mjData* d = world.data().get();
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& contact = d->contact[c];
    if (contact.exclude != 0) continue;  // near, in a sleeping book's margin, not touching
    const char* a = mj_id2name(m, mjOBJ_GEOM, contact.geom1);
    const char* b = mj_id2name(m, mjOBJ_GEOM, contact.geom2);
    const std::string names = std::string(a ? a : "?") + " " + (b ? b : "?");
    if (names.find("nail") == std::string::npos && names.find("finger") == std::string::npos) continue;
    spdlog::trace("  contact {} at {:.1f} {:.1f} {:.1f} mm, normal {:.2f} {:.2f} {:.2f}, depth {:.2f} mm", names,
                  contact.pos[0] * 1000.0, contact.pos[1] * 1000.0, contact.pos[2] * 1000.0, contact.frame[0],
                  contact.frame[1], contact.frame[2], -contact.dist * 1000.0);
  }
}

std::string scored_reason(ScoredFailure failure, double slip_deg) {
  switch (failure) {
    case ScoredFailure::not_clear_of_shelf:
      return "the book is not clear of the shelf";
    case ScoredFailure::dropped:
      return "the book was dropped";
    case ScoredFailure::turned_in_grip:
      return fmt::format("the book turned {:.0f} degrees in the grip", slip_deg);
    case ScoredFailure::neighbour_moved:
      return "a neighbouring book moved more than 1 cm";
    case ScoredFailure::none:
    case ScoredFailure::error:
      break;
  }
  return {};
}

}  // namespace

const char* to_string(ScoredFailure failure) {
  switch (failure) {
    case ScoredFailure::none:
      return "none";
    case ScoredFailure::not_clear_of_shelf:
      return "not_clear_of_shelf";
    case ScoredFailure::dropped:
      return "dropped";
    case ScoredFailure::turned_in_grip:
      return "turned_in_grip";
    case ScoredFailure::neighbour_moved:
      return "neighbour_moved";
    case ScoredFailure::error:
      return "error";
  }
  return "unknown";
}

Eigen::Matrix3d BookFrame::axes() const {
  Eigen::Matrix3d r;
  r << x, y, z;
  return r;
}

BookFrame book_frame(const scene::GeneratedBook& book) {
  // the book's depth axis, toward its back: a tilted book's centre is off its label sideways
  // (the label is low on the spine), so the line from one to the other is not square to the
  // shelf
  const std::array<double, 4>& q = book.quaternion;
  Eigen::Vector3d into = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix().col(1);
  const Eigen::Vector3d label = 0.25 * (vec(book.label_corners[0]) + vec(book.label_corners[1]) +
                                        vec(book.label_corners[2]) + vec(book.label_corners[3]));
  if (into.dot(vec(book.position) - label) < 0.0) into = -into;
  into.z() = 0.0;
  BookFrame f;
  f.z = into.normalized();
  f.x = f.z.cross(Eigen::Vector3d::UnitZ()).normalized();
  f.y = f.z.cross(f.x);
  f.edge = 0.5 * (vec(book.label_corners[0]) + vec(book.label_corners[3]));
  return f;
}

int catalog_height_cm(const scene::GeneratedBook& book) {
  return static_cast<int>(std::ceil(book.size[2] * 100.0 - 1e-9));
}

tasks::Catalog library_catalog(const scene::GeneratedLibrary& library) {
  std::vector<tasks::CatalogRecord> records;
  records.reserve(library.books.size());
  for (const scene::GeneratedBook& book : library.books) {
    // what a catalog records: the year of the call number's date, the height rounded up to
    // the centimetre (MARC 300); not the thickness or the mass
    const lcc::ParseResult parsed = lcc::parse(book.call_number);
    std::optional<int> year;
    if (parsed.ok() && parsed.value->year.size() >= 4) year = std::stoi(parsed.value->year.substr(0, 4));
    records.push_back({book.call_number, book.title, book.author, year, catalog_height_cm(book)});
  }
  return tasks::Catalog(std::move(records));
}

const scene::GeneratedBook& find_shelved_book(const scene::GeneratedLibrary& library, const std::string& code) {
  const lcc::ParseResult parsed = lcc::parse(code);
  if (!parsed.ok()) throw lcc::InvalidCallNumber(code, parsed.error);
  const std::string canonical = parsed.value->canonical();
  for (const scene::GeneratedBook& book : library.books) {
    if (book.call_number == canonical && !book.flags.missing) return book;
  }
  throw InputError("book '" + canonical + "' is not on any shelf of this scene and seed");
}

const scene::GeneratedBook& find_book(const scene::GeneratedLibrary& library, const std::string& code) {
  const scene::GeneratedBook& book = find_shelved_book(library, code);
  if (!book.dynamic) {
    throw InputError("book '" + book.call_number +
                     "' is welded to its shelf in this scene (physics.dynamic_radius): it cannot be grasped");
  }
  return book;
}

double setup_offset(std::uint64_t seed, double setup_error) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> off(-setup_error, setup_error);
  return off(random);
}

Eigen::Vector4d arrival_error(std::uint64_t seed, const scene::ArrivalErrors& errors) {
  std::mt19937_64 random(stream_seed(seed, streams::kArrival));
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double x = unit(random), y = unit(random), yaw = unit(random), height = unit(random);
  return {errors.position * x, errors.position * y, errors.yaw * yaw, errors.camera_height * height};
}

void place_robot(sim::SimSession& session, const scene::GeneratedBook& book, const Eigen::Isometry3d& world_T_goal,
                 const std::string& frame, double width, const Eigen::Vector3d& base_error,
                 const StandPlacement& stand) {
  const BookFrame f = book_frame(book);
  controllers::ApproachGeometry geometry;
  geometry.pitch = stand.approach_pitch;
  geometry.tip_above_label = stand.tip_above_label;
  geometry.start_gap = stand.start_gap;
  const Eigen::Vector3d base = base_pose_for(controllers::approach_pose(f.axes(), f.edge, width, geometry), f,
                                             stand.standoff, stand.mount_forward);
  // the arm in its vertical plane, elbow up (S2 cannot reach an elbow-down posture): the
  // wrist then bends up (W1 < 0) and levelling the pitched tool bends it further, away from
  // W1 = 0, where E2 and W2 align
  kinematics::IkOptions ik_options;
  ik_options.posture = tasks::grasp_posture();
  ik_options.posture_gain = 0.5;
  const kinematics::IkResult ik = kinematics::solve_ik(session.arm_model(), world_T_base(base).inverse() * world_T_goal,
                                                       frame, tasks::grasp_posture(), ik_options);
  if (!ik.converged) {
    throw OutOfReachError(
        fmt::format("book '{}': the start pose in front of it is out of the arm's reach ({:.1f} mm off)",
                    book.call_number, ik.position_error * 1000.0));
  }
  spdlog::debug("set-up posture: {}", fmt::join(std::vector<double>(ik.q.data(), ik.q.data() + ik.q.size()), " "));
  // the arm where the robot meant it, the base where it truly stopped
  session.set_start(base + base_error, ik.q, width, base);
}

GraspReferee::GraspReferee(std::shared_ptr<sim::SimSession> session, const std::string& book)
    : session_(std::move(session)),
      book_(&find_book(session_->ground_truth().library, book)),
      frame_(book_frame(*book_)) {}

void GraspReferee::place_at_reading_view(double offset, const tasks::ReachOptions& reach) {
  const Eigen::Vector4d error = arrival_error(session_->options().seed, session_->options().scene.robot.arrival);
  // the stand for the label's height, as the library map gives a search its shelf
  const std::optional<tasks::ShelfStand> stand = tasks::plan_shelf_stand(
      session_->arm_model(), frame_.edge.z(), book_->label_size[0], catalog_height_cm(*book_) / 100.0, reach);
  if (!stand) {
    throw OutOfReachError(fmt::format("book '{}': no stand of the base reaches its label, {:.2f} m above the floor",
                                      book_->call_number, frame_.edge.z()));
  }
  spdlog::debug(
      "stand: view tilted {:.0f} degrees, approach pitched {:.0f} with the tip {:.0f} mm above the label and "
      "{:.2f} m from the spines, mount {:.2f} m behind it{}",
      units::degrees(stand->view_tilt), units::degrees(stand->approach_pitch), stand->tip_above_label * 1000.0,
      stand->start_gap, stand->standoff, stand->with_margin ? "" : " (without the margin for the arrival's error)");
  const Eigen::Vector3d label = frame_.edge + 0.5 * book_->label_size[0] * frame_.x;
  const Eigen::Isometry3d pose =
      tasks::reading_camera_pose(frame_.axes(), label + offset * frame_.x + error[3] * Eigen::Vector3d::UnitZ(),
                                 stand->view_tilt, reach.reading_distance);
  place_robot(*session_, *book_, pose, kinematics::frames::kCamera, 0.01, error.head<3>(),
              {stand->standoff, stand->approach_pitch, stand->tip_above_label, stand->start_gap, reach.mount_forward});
}

void GraspReferee::on_approach_planned(const vision::PlaneEstimate& plane, const Eigen::Isometry3d& base_T_task) {
  const sim::RobotWorld& world = session_->world();
  const Eigen::Vector3d z_world = world_T_base(world.base_pose()).linear() * base_T_task.linear().col(2);
  spdlog::debug(
      "plane: {} inliers; into the books (world) {:.4f} {:.4f} {:.4f}; the book's own {:.4f} {:.4f} {:.4f}: {:.2f} "
      "degrees apart",
      plane.inliers, z_world.x(), z_world.y(), z_world.z(), frame_.z.x(), frame_.z.y(), frame_.z.z(),
      units::degrees(std::acos(std::clamp(z_world.dot(frame_.z), -1.0, 1.0))));
}

void GraspReferee::on_approach_reached() {
  // the scene must be at rest: a book that tipped or slid since it was generated (a lean its
  // neighbour did not hold) makes the set-up's view stale and the ground truth wrong. A book
  // that settles a degree is at rest enough
  const sim::RobotWorld& world = session_->world();
  for (const scene::GeneratedBook& b : session_->ground_truth().library.books) {
    if (!b.dynamic || b.flags.missing) continue;
    const Eigen::Isometry3d now = world.body_pose(body_of(world, b));
    const Eigen::Quaterniond generated(b.quaternion[0], b.quaternion[1], b.quaternion[2], b.quaternion[3]);
    const double turned =
        Eigen::AngleAxisd(generated.normalized().toRotationMatrix().transpose() * now.linear()).angle();
    const double moved = (now.translation() - vec(b.position)).norm();
    if (turned > units::radians(2.0) || moved > 0.005) {
      spdlog::warn(
          "the scene is not at rest: '{}' has turned {:.1f} degrees and moved {:.1f} mm since it was generated",
          b.call_number, units::degrees(turned), moved * 1000.0);
      unsettled_books_.push_back(b.call_number);
    }
  }
}

void GraspReferee::on_grasp_start(const cv::Mat&) {
  // the ground truth the score needs: every other free book, and the target
  const sim::RobotWorld& world = session_->world();
  target_body_ = body_of(world, *book_);
  for (const scene::GeneratedBook& b : session_->ground_truth().library.books) {
    if (b.id == book_->id || !b.dynamic || b.flags.missing) continue;
    const int id = body_of(world, b);
    others_.emplace_back(id, world.body_pose(id).translation());
  }
  for (const scene::GeneratedBook& b : session_->ground_truth().library.books) {
    if (b.dynamic || !b.touchable || b.flags.missing) continue;
    welded_geoms_[world.model().id(mjOBJ_GEOM, "book_" + std::to_string(b.id))] = &b;
  }
  tcp_site_ = world.model().id(mjOBJ_SITE, "tcp");
}

void GraspReferee::note_welded_contacts() {
  // moving: the robot, or a free book awake at more than 5 mm/s (one at rest may lean on a
  // welded one, as on any book)
  constexpr double kMovingSpeed = 0.005;  // m/s
  const sim::RobotWorld& world = session_->world();
  const mjModel* m = world.model().get();
  const mjData* d = world.data().get();
  const auto moving = [&](int geom) {
    const int body = m->body_weldid[m->geom_bodyid[geom]];
    if (body == 0 || world.is_asleep(body)) return false;
    const int joint = m->body_jntadr[body];
    if (m->body_jntnum[body] != 1 || m->jnt_type[joint] != mjJNT_FREE) return true;  // the robot
    const mjtNum* v = d->qvel + m->jnt_dofadr[joint];
    return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) > kMovingSpeed;
  };
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& contact = d->contact[c];
    if (contact.exclude != 0) continue;
    for (const auto& [welded, other] : {std::pair{contact.geom1, contact.geom2}, {contact.geom2, contact.geom1}}) {
      const auto found = welded_geoms_.find(welded);
      if (found != welded_geoms_.end() && moving(other) && welded_touched_.insert(found->second->call_number).second) {
        spdlog::warn("'{}' is welded to its shelf (physics.dynamic_radius) and something moving touched it",
                     found->second->call_number);
      }
    }
  }
}

void GraspReferee::log_servo_against_truth(const controllers::GraspSample& s) const {
  const sim::RobotWorld& world = session_->world();
  const kinematics::ArmModel& arm = session_->arm_model();
  const hal::StereoCalibration& calibration = session_->camera_calibration();
  const Eigen::Isometry3d world_T_left = world_T_base(world.base_pose()) *
                                         arm.forward(world.arm_position(), calibration.end_effector_frame) *
                                         calibration.ee_T_left;
  const Eigen::Vector3d edge_true = world_T_left.inverse() * book_frame(*book_).edge;
  const Eigen::Matrix3d book_axes = world.body_pose(target_body_).linear();
  const double true_lean = std::atan2(book_axes.col(2).dot(frame_.x), -book_axes.col(2).dot(frame_.y));
  spdlog::debug(
      "t {:.3f} servo: s {:.4f} (true {:.4f}) s* {:.4f} lateral error {:+.2f} mm, depth {:.4f} (true {:.4f}) X {:.4f} "
      "(true {:.4f}); lean {:+.2f} deg (true {:+.2f}), roll {:+.2f} deg",
      s.time, *s.feature, edge_true.x() / edge_true.z(), *s.desired_feature, *s.lateral_error * 1000.0,
      *s.feature_depth, edge_true.z(), *s.feature * *s.feature_depth, edge_true.x(),
      s.lean ? units::degrees(*s.lean) : 0.0, units::degrees(true_lean), units::degrees(s.roll));
}

void GraspReferee::record_contact() {
  // in the book's own frame: its label's left edge against the nail's left face
  const sim::RobotWorld& world = session_->world();
  contact_seen_ = true;
  const Eigen::Vector3d face = world.body_pose(target_body_).inverse() * true_left_nail_face(world);
  const double label_left = book_->label_centre_in_book[0] - 0.5 * book_->label_size[0];
  lateral_error_at_contact_mm_ = (face.x() - label_left - controllers::ApproachGeometry{}.nail_inside_label) * 1000.0;
  // the book's lean and the tool's roll, both as the turn of their x axes from the shelf's
  const auto turn_of = [&](const Eigen::Vector3d& x) { return std::atan2(x.dot(frame_.y), x.dot(frame_.x)); };
  const double lean = turn_of(world.body_pose(target_body_).linear().col(0));
  book_lean_deg_ = units::degrees(lean);
  roll_error_at_contact_deg_ = units::degrees(turn_of(world.site_pose(tcp_site_).linear().col(0)) - lean);
}

// where the nails really are against the book's sides and spine
void GraspReferee::log_nails_against_truth(const controllers::GraspSample& s) const {
  const sim::RobotWorld& world = session_->world();
  const scene::GeneratedBook& book = *book_;
  const Eigen::Isometry3d book_pose = world.body_pose(target_body_);
  const Eigen::Vector3d centre = book_pose.translation();
  const Eigen::Vector3d left_face = true_left_nail_face(world);
  const int right_geom = world.model().id(mjOBJ_GEOM, "nail_right");
  const mjData* d = world.data().get();
  const Eigen::Vector3d right_centre(d->geom_xpos[3 * right_geom], d->geom_xpos[3 * right_geom + 1],
                                     d->geom_xpos[3 * right_geom + 2]);
  // the sides in the book's own frame: a book turned by a degree has its spine's corners
  // millimetres off where its centre and width put them
  const Eigen::Isometry3d book_pose_inverse = book_pose.inverse();
  const double left_of_side = (book_pose_inverse * left_face).x() + 0.5 * book.size[0];
  const double right_of_side = (book_pose_inverse * right_centre).x() - 0.5 * book.size[0];
  const double spine = (centre - frame_.edge).dot(frame_.z) - 0.5 * book.size[1];
  spdlog::debug(
      "t {:.2f} {}: left nail face {:+.1f} mm from the book's left side, right nail centre {:+.1f} mm from its right "
      "side; tcp {:+.1f} mm past the spine (spine moved {:+.1f} mm, turned {:+.2f} deg, leaning {:+.2f} deg); push "
      "{:.2f} N lateral {:.2f} N down {:.2f} N width {:.1f} mm; task x {:.1f} mm scale {:.2f}",
      s.time, controllers::to_string(s.phase), left_of_side * 1000.0, right_of_side * 1000.0,
      ((world.site_pose(tcp_site_).translation() - frame_.edge).dot(frame_.z) - spine) * 1000.0, spine * 1000.0,
      units::degrees(std::atan2(book_pose.linear().col(0).dot(frame_.z), book_pose.linear().col(0).dot(frame_.x))),
      units::degrees(std::atan2(book_pose.linear().col(2).dot(frame_.x), -book_pose.linear().col(2).dot(frame_.y))),
      -s.force.z(), s.force.x(), s.force.y(), s.gripper_width * 1000.0, s.position.x() * 1000.0, s.velocity_scale);
  if (spdlog::should_log(spdlog::level::trace)) log_gripper_contacts(world);
}

void GraspReferee::on_cycle(const controllers::GraspSample& s, const cv::Mat*) {
  note_welded_contacts();
  if (s.lateral_error) log_servo_against_truth(s);
  if (!contact_seen_ && s.phase == controllers::GraspPhase::left_nail) record_contact();
  if (spdlog::should_log(spdlog::level::debug) && (s.phase != last_phase_ || cycle_ % 25 == 0)) {
    log_nails_against_truth(s);
  }
  if (s.phase != last_phase_) {
    if (s.phase == controllers::GraspPhase::pull_out) {
      const sim::RobotWorld& world = session_->world();
      tcp_T_book_gripped_ = world.site_pose(tcp_site_).inverse() * world.body_pose(target_body_);
    }
    last_phase_ = s.phase;
  }
  ++cycle_;
}

GraspReport GraspReferee::score(const tasks::GraspTaskResult& episode) const {
  const scene::GeneratedBook& book = *book_;
  GraspReport report;
  report.episode = episode;
  report.reason = episode.reason;
  report.book_width_cm = book.size[0] * 100.0;
  report.book_mass_kg = book.mass;
  report.unsettled_books = unsettled_books_;
  report.welded_books_touched.assign(welded_touched_.begin(), welded_touched_.end());
  if (!episode.grasp_ran) return report;

  // the score, from the ground truth
  const sim::RobotWorld& world = session_->world();
  report.s_per_cm = report.book_width_cm > 0.0 ? episode.time_s / report.book_width_cm : 0.0;
  report.lateral_error_at_contact_mm = lateral_error_at_contact_mm_;
  report.book_lean_deg = book_lean_deg_;
  report.roll_error_at_contact_deg = roll_error_at_contact_deg_;
  for (const auto& [id, start] : others_) {
    report.neighbour_displacement_mm =
        std::max(report.neighbour_displacement_mm, (world.body_pose(id).translation() - start).norm() * 1000.0);
  }
  const Eigen::Isometry3d world_T_book = world.body_pose(target_body_);
  const Eigen::Isometry3d world_T_tcp = world.site_pose(tcp_site_);
  report.book_displacement_mm = (world_T_book.translation() - vec(book.position)).norm() * 1000.0;
  if (tcp_T_book_gripped_) {
    // the book's point that was at the tcp when the pads closed: where is it now, in the tcp's frame
    const Eigen::Vector3d grip_point = tcp_T_book_gripped_->inverse().translation();
    report.slip_mm = ((world_T_tcp.inverse() * world_T_book) * grip_point).norm() * 1000.0;
    const Eigen::AngleAxisd turn((world_T_tcp.inverse() * world_T_book).linear() *
                                 tcp_T_book_gripped_->linear().transpose());
    report.slip_deg = units::degrees(turn.angle());
  }
  const double rear = (world_T_book.translation() - frame_.edge).dot(frame_.z) + 0.5 * book.size[1];
  const bool clear = rear < -0.01;
  const bool held = (world_T_book.translation() - world_T_tcp.translation()).norm() < 0.25;
  // a book that swung round in the grip is not held as a fetch needs it
  const bool firm = report.slip_deg <= kMaxTurnInGrip;
  report.success = episode.success && clear && held && firm && report.neighbour_displacement_mm <= 10.0;
  if (episode.success && !report.success) {
    report.scored_failure = !clear  ? ScoredFailure::not_clear_of_shelf
                            : !held ? ScoredFailure::dropped
                            : !firm ? ScoredFailure::turned_in_grip
                                    : ScoredFailure::neighbour_moved;
    report.reason = scored_reason(report.scored_failure, report.slip_deg);
  }
  return report;
}

nlohmann::json to_json(const GraspReport& r) {
  const auto optional = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); };
  nlohmann::json j = tasks::to_json(r.episode);
  j["success"] = r.success;
  j["reason"] = r.reason;
  if (r.scored_failure != ScoredFailure::none) j["failure"] = to_string(r.scored_failure);
  j["s_per_cm"] = r.s_per_cm;
  j["book_width_cm"] = r.book_width_cm;
  j["book_mass_kg"] = r.book_mass_kg;
  j["slip_mm"] = r.slip_mm;
  j["slip_deg"] = r.slip_deg;
  j["neighbour_displacement_mm"] = r.neighbour_displacement_mm;
  j["book_displacement_mm"] = r.book_displacement_mm ? nlohmann::json(*r.book_displacement_mm) : nlohmann::json();
  j["lateral_error_at_contact_mm"] = optional(r.lateral_error_at_contact_mm);
  j["book_lean_deg"] = optional(r.book_lean_deg);
  j["roll_error_at_contact_deg"] = optional(r.roll_error_at_contact_deg);
  j["unsettled_books"] = r.unsettled_books;
  j["welded_books_touched"] = r.welded_books_touched;
  j["beyond_limits"] = r.beyond_limits;
  j["simulation"] = to_json(r.simulation);
  return j;
}

}  // namespace librarian::evaluation

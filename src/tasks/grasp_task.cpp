#include "librarian/tasks/grasp_task.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "librarian/common/error.h"
#include "librarian/common/units.h"
#include "librarian/controllers/grasp_limits.h"
#include "librarian/controllers/joint_motion.h"
#include "librarian/controllers/wrench_processing.h"
#include "librarian/kinematics/inverse_kinematics.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian/lcc/call_number.h"
#include "librarian/tasks/reach_planning.h"
#include "librarian/tasks/stereo_capture.h"
#include "librarian/tasks/target_identification.h"
#include "librarian/vision/label_reader.h"
#include "librarian/vision/plane_estimation.h"
#include "librarian/vision/spine_measurement.h"

namespace librarian::tasks {
namespace {

using controllers::GraspFailure;

// the episode's state between its stages
struct Episode {
  hal::Robot& robot;
  const kinematics::ArmModel& arm;
  const GraspTaskOptions& options;
  GraspTaskObserver& observer;
  hal::StereoCalibration calibration;
  std::optional<double> book_height;  // m, the catalog's
  GraspTaskResult result;

  // ends the episode with `failure` (a refusal when it is one); false, for the stage to return
  bool fail(GraspFailure failure, std::string reason) {
    result.refused = controllers::is_refusal(failure);
    result.failure = failure;
    result.reason = std::move(reason);
    return false;
  }
};

// the view the episode starts from: its labels and the books' plane
struct ReadingView {
  StereoPair images;
  std::vector<vision::LabelQuad> labels;
  vision::PlaneEstimate plane;
};

// the approach's start, planned on the books' plane from the target's label
struct ApproachPlan {
  std::size_t target = 0;
  Eigen::Isometry3d base_T_left_reading = Eigen::Isometry3d::Identity();
  Eigen::Vector3d edge_left = Eigen::Vector3d::Zero();  // the label's edge on the plane, left optical frame
  double label_width = 0.0;                             // m, as seen
  std::optional<double> spine_width;                    // m, as seen, when both sides were found
  double spine_width_uncertainty = 0.0;                 // m, how far the seen width may be off
  double width = 0.0;                                   // m, the approach's opening
  Eigen::VectorXd q;                                    // the posture that reaches the start
};

// the band of the image the labels occupy, a little wider
cv::Rect label_row(const std::vector<vision::LabelQuad>& labels, cv::Size size) {
  if (labels.empty()) return {};
  float top = static_cast<float>(size.height), bottom = 0.0F;
  for (const vision::LabelQuad& label : labels) {
    for (const cv::Point2f& c : label.corners) {
      top = std::min(top, c.y);
      bottom = std::max(bottom, c.y);
    }
  }
  const int margin = 8;
  const int y0 = std::max(0, static_cast<int>(top) - margin);
  const int y1 = std::min(size.height, static_cast<int>(bottom) + margin);
  return {0, y0, size.width, std::max(1, y1 - y0)};
}

bool look_at_books(Episode& e, ReadingView& view) {
  view.images = capture_pair(e.robot);
  view.labels = vision::segment_labels(view.images.left);
  vision::PlaneParameters plane_parameters;
  plane_parameters.seed = e.options.plane_seed;
  plane_parameters.region = label_row(view.labels, view.images.left.size());
  view.plane = vision::estimate_plane(view.images.left, view.images.right, e.calibration, plane_parameters);
  spdlog::debug("reading view: {} labels, the plane from {} correspondences, {} inliers", view.labels.size(),
                view.plane.correspondences, view.plane.inliers);
  if (!view.plane.valid) return e.fail(GraspFailure::no_plane, "no plane estimate of the books in the reading view");
  return true;
}

bool identify(Episode& e, const ReadingView& view, const Catalog& catalog, vision::OcrEngine& engine,
              std::size_t& target) {
  vision::LabelReader reader(engine);
  reader.set_catalog(&catalog.index());
  std::string seen;
  std::vector<std::string> texts;
  const std::optional<std::size_t> found =
      read_until_target(view.labels, view.images.left, e.result.book, catalog.in_shelf_order(), reader, seen, &texts);
  if (!found) {
    return e.fail(GraspFailure::target_not_identified,
                  "the target's label was not identified in view (read: " + (seen.empty() ? "nothing" : seen) + ")");
  }
  target = *found;
  e.observer.on_target_identified(view.images.left, view.labels, texts, target);
  return true;
}

// the target's label and spine on the books' plane: the label's edge and width, the spine's
// width between its sides (vision::measure_spine, looked for as far as the jaws open). A
// spine seen wider than the jaws take is a refusal before anything touches it
bool measure_book(Episode& e, const ReadingView& view, ApproachPlan& plan) {
  const Eigen::Matrix3d& k = e.calibration.left.K;
  const vision::LabelQuad& label = view.labels[plan.target];
  const std::optional<Eigen::Vector3d> edge_left =
      controllers::point_on_plane(view.plane, k, controllers::edge_centre(label));
  if (!edge_left) return e.fail(GraspFailure::label_off_plane, "the target's label is not on the books' plane");
  plan.edge_left = *edge_left;
  const double metres_per_pixel = edge_left->z() / k(0, 0);
  plan.label_width = vision::label_width(label) * metres_per_pixel;
  const controllers::GraspLimits limits = controllers::grasp_limits(e.options.grasp.grasp);
  vision::SpineParameters spine = e.options.spine;
  spine.reach = limits.max_width / metres_per_pixel;
  // a side past a neighbour's label is that neighbour's (docs/grasp.md, the spine's width)
  const vision::SpineSides sides = vision::without_sides_past_labels(
      vision::measure_spine(view.images.left, label, spine), view.labels, plan.target, spine.reach);
  if (sides.width()) plan.spine_width = *sides.width() * metres_per_pixel;
  plan.spine_width_uncertainty = e.options.spine_width_uncertainty * metres_per_pixel;
  e.result.seen_width_m = plan.spine_width;
  if (sides.left_past_reach || sides.right_past_reach) {
    return e.fail(GraspFailure::refused_too_wide,
                  fmt::format("refused before touching: the spine goes on past {:.0f} mm beside its label, the "
                              "gripper takes at most {:.0f} mm",
                              limits.max_width * 1000.0, limits.max_width * 1000.0));
  }
  if (plan.spine_width && *plan.spine_width > limits.max_width) {
    return e.fail(GraspFailure::refused_too_wide,
                  fmt::format("refused before touching: the spine is seen {:.0f} mm wide, the gripper takes at most "
                              "{:.0f} mm",
                              *plan.spine_width * 1000.0, limits.max_width * 1000.0));
  }
  spdlog::debug(
      "the target's label seen {:.1f} mm wide, its spine {}", plan.label_width * 1000.0,
      plan.spine_width ? fmt::format("{:.1f} mm", *plan.spine_width * 1000.0) : std::string("with a side not found"));
  return true;
}

// the approach's start, from what was seen: the label's edge on the plane, the opening a
// little under the label's width so the right nail lands on the spine, off sideways by the
// options' error
bool plan_approach(Episode& e, const ReadingView& view, ApproachPlan& plan) {
  plan.base_T_left_reading =
      e.arm.forward(e.robot.arm->joint_state().position, e.calibration.end_effector_frame) * e.calibration.ee_T_left;
  plan.width = std::clamp(plan.label_width - 0.003, 0.002, 0.09);
  const Eigen::Vector3d edge_base = plan.base_T_left_reading * plan.edge_left;
  const Eigen::Isometry3d task_axes =
      controllers::books_task_frame(view.plane, plan.base_T_left_reading, Eigen::Vector3d::Zero());
  e.observer.on_approach_planned(view.plane, Eigen::Translation3d(edge_base) * task_axes);
  // the first start pitch from which the arm reaches the whole approach, from where it stands;
  // the way the stand for this height takes first, as it was chosen with a margin for the
  // base's arrival (the library map's stand, which a search would have come to)
  const std::optional<ShelfStand> stand =
      plan_shelf_stand(e.arm, edge_base.z(), plan.label_width, e.book_height, e.options.reach);
  const std::optional<ApproachReach> reach =
      plan_approach_reach(e.arm, task_axes.linear(), edge_base + e.options.approach_offset * task_axes.linear().col(0),
                          plan.width, e.robot.arm->joint_state().position, e.book_height,
                          stand ? preferring(e.options.reach, *stand) : e.options.reach);
  if (!reach) {
    // an answer, not an error: the book is where this arm, from where it stands, cannot go
    return e.fail(GraspFailure::refused_out_of_reach,
                  fmt::format("out of reach: from where the base stands, no approach's start pitch reaches the "
                              "label {:.2f} m above the floor with the nails level",
                              edge_base.z()));
  }
  spdlog::debug(
      "approach pitched {:.0f} degrees, the tip {:.0f} mm above the label and {:.2f} m from the spines, "
      "posture: {}",
      units::degrees(reach->pitch), reach->tip_above_label * 1000.0, reach->start_gap,
      fmt::join(std::vector<double>(reach->start.data(), reach->start.data() + reach->start.size()), " "));
  plan.q = reach->start;
  return true;
}

bool reach_approach(Episode& e, const ApproachPlan& plan) {
  const controllers::LoopResult move = controllers::move_arm_to(e.robot, plan.q);
  if (!move.ok()) {
    return e.fail(GraspFailure::approach_move_failed, std::string("the move to the approach failed: ") +
                                                          controllers::to_string(move.outcome) + " " + move.detail);
  }
  e.observer.on_approach_reached();
  return true;
}

void log_start_target(const controllers::StartTarget& at_start, const std::vector<vision::LabelQuad>& labels) {
  if (at_start.seen) {
    spdlog::debug("the target's label found again at the approach's start, {:.1f} px from where it must be",
                  at_start.miss);
    return;
  }
  // the nearest quad of the label's height (follow_label's choice with no distance bound), to
  // tell a prediction that missed from a label not segmented
  const cv::Point2d expected = controllers::edge_centre(at_start.quad);
  std::optional<double> nearest;
  if (const auto i = controllers::follow_label(labels, at_start.quad, std::numeric_limits<double>::infinity())) {
    const cv::Point2d d = controllers::edge_centre(labels[*i]) - expected;
    nearest = std::hypot(d.x, d.y);
  }
  spdlog::debug(
      "the target's label is not found alone at the approach's start (its edge expected at ({:.1f}, {:.1f}) px, {}, "
      "{:.1f} px allowed): the servo starts from where it must be",
      expected.x, expected.y,
      nearest ? fmt::format("the nearest quad of its height {:.1f} px away", *nearest)
              : std::string("no quad of its height"),
      controllers::start_match_bound(at_start.quad));
}

// there, the label again: where the plane and the arm's motion say it must be. The arm is
// still, so the label is there to a pixel or two; where this view's segmentation has no quad
// there, the servo starts from the prediction and the reach waits for a frame that has one
bool set_up_grasp(Episode& e, const ReadingView& view, const ApproachPlan& plan, controllers::GraspSetup& setup,
                  cv::Mat& first_view) {
  const Eigen::Matrix3d& k = e.calibration.left.K;
  const Eigen::VectorXd q0 = e.robot.arm->joint_state().position;
  const Eigen::Isometry3d base_T_tcp = e.arm.forward(q0, kinematics::frames::kTcp);
  const Eigen::Isometry3d base_T_left = base_T_tcp * e.calibration.ee_T_left;
  const Eigen::Isometry3d now_T_reading = base_T_left.inverse() * plan.base_T_left_reading;
  const Eigen::Vector3d predicted = now_T_reading * plan.edge_left;
  const StereoPair approach_view = capture_pair(e.robot);
  const std::vector<vision::LabelQuad> approach_labels = vision::segment_labels(approach_view.left);
  if (!(predicted.z() > 0.0)) {
    return e.fail(GraspFailure::label_behind_camera, "the target's label is behind the camera at the approach's start");
  }
  const controllers::StartTarget at_start = controllers::find_label_at_start(
      approach_labels, view.labels[plan.target],
      {k(0, 0) * predicted.x() / predicted.z() + k(0, 2), k(1, 1) * predicted.y() / predicted.z() + k(1, 2)},
      plan.edge_left.z(), predicted.z());
  log_start_target(at_start, approach_labels);

  setup.base_T_task = controllers::books_task_frame(view.plane, plan.base_T_left_reading, base_T_tcp.translation());
  setup.target = at_start.quad;
  setup.plane = controllers::move_plane(view.plane, now_T_reading);
  setup.initial_width = plan.width;
  setup.seen_width = plan.spine_width;
  setup.seen_width_uncertainty = plan.spine_width_uncertainty;
  setup.label_width = plan.label_width;
  // s* moves by half the change of opening: the left nail is half the opening off the centre
  const FeatureCalibration& c = e.options.feature;
  const double lateral = c.x * c.depth - 0.5 * (setup.initial_width - c.width);
  setup.feature_target = {lateral / c.depth, c.depth};
  first_view = approach_view.left;
  return true;
}

// the grasp itself; the servo's errors are kept for the fit of its time constant
void grasp(Episode& e, const controllers::GraspSetup& setup, const cv::Mat& first_view) {
  e.observer.on_grasp_start(first_view);
  std::vector<std::pair<double, double>> errors;
  const controllers::GraspObserver on_cycle = [&](const controllers::GraspSample& s, const cv::Mat* frame) {
    if (s.lateral_error) errors.emplace_back(s.time, *s.lateral_error);
    e.observer.on_cycle(s, frame);
  };
  const controllers::GraspOutcome outcome =
      controllers::run_book_grasp(e.robot, e.arm, setup, e.options.grasp, on_cycle);
  GraspTaskResult& r = e.result;
  r.grasp_ran = true;
  r.success = outcome.success;
  r.refused = outcome.refused;
  r.failure = outcome.failure;
  r.reason = outcome.reason;
  // a grasp ends with the book clear of the shelf; the hold after it only checks the grip
  r.time_s = outcome.success && outcome.clear_time ? *outcome.clear_time : outcome.duration;
  if (outcome.contact_time && outcome.gripped_time) r.grasp_time_s = *outcome.gripped_time - *outcome.contact_time;
  r.peak_force_n = outcome.peak_force;
  r.payload_kg = outcome.payload.mass;
  r.events = outcome.events;
  const double tau = fit_time_constant(errors);
  if (tau > 0.0) r.servo_time_constant_s = tau;
}

const CatalogRecord& record_of(const Catalog& catalog, const std::string& book) {
  const lcc::ParseResult parsed = lcc::parse(book);
  if (!parsed.ok()) throw lcc::InvalidCallNumber(book, parsed.error);
  const CatalogRecord* record = catalog.find(parsed.value->canonical());
  if (record == nullptr) throw InputError("book '" + parsed.value->canonical() + "' is not in the catalog");
  return *record;
}

}  // namespace

Eigen::VectorXd grasp_posture() {
  Eigen::VectorXd q(7);
  q << 0.0, 0.3, 0.0, 1.9, 0.0, -0.9, 0.0;
  return q;
}

GraspTaskOptions default_grasp_task_options() {
  GraspTaskOptions options;
  options.grasp.wrench.tool = controllers::librarian_tool_load();
  options.grasp.posture = grasp_posture();
  return options;
}

void GraspTaskObservers::add(GraspTaskObserver* observer) {
  if (observer != nullptr) observers_.push_back(observer);
}
void GraspTaskObservers::on_target_identified(const cv::Mat& view, const std::vector<vision::LabelQuad>& labels,
                                              const std::vector<std::string>& readings, std::size_t target) {
  for (GraspTaskObserver* o : observers_) o->on_target_identified(view, labels, readings, target);
}
void GraspTaskObservers::on_approach_planned(const vision::PlaneEstimate& plane, const Eigen::Isometry3d& base_T_task) {
  for (GraspTaskObserver* o : observers_) o->on_approach_planned(plane, base_T_task);
}
void GraspTaskObservers::on_approach_reached() {
  for (GraspTaskObserver* o : observers_) o->on_approach_reached();
}
void GraspTaskObservers::on_grasp_start(const cv::Mat& first_view) {
  for (GraspTaskObserver* o : observers_) o->on_grasp_start(first_view);
}
void GraspTaskObservers::on_cycle(const controllers::GraspSample& sample, const cv::Mat* frame) {
  for (GraspTaskObserver* o : observers_) o->on_cycle(sample, frame);
}

GraspTaskResult refused_before_moving(const std::string& book, GraspFailure refusal, const std::string& reason) {
  GraspTaskResult result;
  result.book = book;
  result.refused = true;
  result.failure = refusal;
  result.reason = reason;
  result.events.push_back({0.0, controllers::GraspPhase::failed, reason});
  return result;
}

GraspTaskResult run_grasp_task(hal::Robot& robot, const kinematics::ArmModel& arm, const Catalog& catalog,
                               const std::string& book, vision::OcrEngine& engine, const GraspTaskOptions& options,
                               GraspTaskObserver* observer) {
  if (!(std::abs(options.approach_offset) <= 0.03))
    throw InputError("grasp task: the approach offset must be in [-0.03, 0.03] m");
  if (!(options.spine_width_uncertainty >= 0.0 && options.spine_width_uncertainty <= 20.0))
    throw InputError("grasp task: the spine width's uncertainty must be in [0, 20] px");
  if (!(options.feature.depth > 0.0))
    throw InputError("the grasp's feature calibration is missing: run calibrate-grasp");
  check_reach_options(options.reach);
  const CatalogRecord& record = record_of(catalog, book);
  GraspTaskObserver none;
  Episode e{robot, arm, options, observer != nullptr ? *observer : none, robot.camera->calibration(), {}, {}};
  if (record.height_cm) e.book_height = 0.01 * *record.height_cm;
  e.result.book = record.call_number;
  ReadingView view;
  ApproachPlan plan;
  controllers::GraspSetup setup;
  cv::Mat first_view;
  if (look_at_books(e, view) && identify(e, view, catalog, engine, plan.target) && measure_book(e, view, plan) &&
      plan_approach(e, view, plan) && reach_approach(e, plan) && set_up_grasp(e, view, plan, setup, first_view)) {
    grasp(e, setup, first_view);
  }
  return e.result;
}

nlohmann::json to_json(const GraspTaskResult& r) {
  nlohmann::json events = nlohmann::json::array();
  for (const controllers::GraspEvent& ev : r.events) {
    events.push_back({{"t", ev.time}, {"phase", controllers::to_string(ev.phase)}, {"note", ev.note}});
  }
  return {
      {"book", r.book},
      {"success", r.success},
      {"refused", r.refused},
      {"failure", controllers::to_string(r.failure)},
      {"reason", r.reason},
      {"time_s", r.time_s},
      {"grasp_time_s", r.grasp_time_s},
      {"peak_force_n", r.peak_force_n},
      {"payload_kg", r.payload_kg},
      {"seen_width_mm", r.seen_width_m ? nlohmann::json(*r.seen_width_m * 1000.0) : nlohmann::json()},
      {"servo_time_constant_s", r.servo_time_constant_s ? nlohmann::json(*r.servo_time_constant_s) : nlohmann::json()},
      {"events", events}};
}

double fit_time_constant(const std::vector<std::pair<double, double>>& errors) {
  // least squares of log|e| against t over the decay, from the first sample until the error
  // reaches the noise floor (0.3 mm)
  std::vector<std::pair<double, double>> use;
  for (const auto& [t, e] : errors) {
    if (std::abs(e) < 3e-4) break;
    use.emplace_back(t, std::log(std::abs(e)));
  }
  if (use.size() < 3) return 0.0;
  double st = 0, sl = 0, stt = 0, stl = 0;
  for (const auto& [t, l] : use) {
    st += t;
    sl += l;
    stt += t * t;
    stl += t * l;
  }
  const double n = static_cast<double>(use.size());
  const double slope = (n * stl - st * sl) / (n * stt - st * st);
  return slope < 0.0 ? -1.0 / slope : 0.0;
}

}  // namespace librarian::tasks

#include "librarian/evaluation/vision_evaluation.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <set>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "librarian/common/error.h"
#include "librarian/common/units.h"
#include "librarian/controllers/joint_motion.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian/lcc/catalog_index.h"
#include "librarian/scene/mjcf_writer.h"
#include "librarian/scene/scene_description.h"
#include "librarian/sim/sim_backend.h"
#include "librarian/tasks/camera_motion.h"
#include "librarian/tasks/robot_session.h"
#include "librarian/tasks/shelf_reading.h"
#include "librarian/vision/vision_pipeline.h"

namespace librarian::evaluation {
namespace {

using Quad = std::vector<cv::Point2f>;

ScoredReading scored(std::uint64_t seed, const std::string& mode, const std::string& truth,
                     const vision::LabelReading& reading, const std::string& text, bool right) {
  ScoredReading out;
  out.seed = seed;
  out.mode = mode;
  out.truth = truth;
  out.text = text;
  out.right = right;
  out.confidence = reading.confidence;
  out.probability = reading.probability;
  out.evidence = vision::evidence_of(reading);
  return out;
}

// a book's label as the left camera sees it
struct TruthLabel {
  std::size_t book = 0;
  Quad corners;
};

double iou(const Quad& a, const Quad& b) {
  Quad intersection;
  const double overlap = cv::intersectConvexConvex(a, b, intersection);
  const double both = cv::contourArea(a) + cv::contourArea(b) - overlap;
  return both > 0.0 ? overlap / both : 0.0;
}

Quad corners_of(const vision::LabelQuad& label) { return Quad(label.corners.begin(), label.corners.end()); }

std::vector<TruthLabel> visible_labels(const scene::GeneratedLibrary& library, const Eigen::Isometry3d& world_T_camera,
                                       const hal::CameraIntrinsics& camera, double margin) {
  const Eigen::Isometry3d camera_T_world = world_T_camera.inverse();
  std::vector<TruthLabel> labels;
  for (std::size_t b = 0; b < library.books.size(); ++b) {
    const scene::GeneratedBook& book = library.books[b];
    if (book.flags.missing) continue;
    TruthLabel label{b, {}};
    bool inside = true;
    for (const auto& corner : book.label_corners) {
      const Eigen::Vector3d p = camera_T_world * Eigen::Vector3d(corner[0], corner[1], corner[2]);
      if (p.z() <= 0.05) {
        inside = false;
        break;
      }
      const Eigen::Vector2d uv = camera.project(p);
      if (uv.x() < margin || uv.y() < margin || uv.x() > camera.width - 1 - margin ||
          uv.y() > camera.height - 1 - margin)
        inside = false;
      label.corners.emplace_back(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
    }
    if (inside) labels.push_back(std::move(label));
  }
  return labels;
}

// the books' front, toward the camera: the mean normal of the labels in view
Eigen::Vector3d true_book_normal(const scene::GeneratedLibrary& library, const std::vector<TruthLabel>& labels) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const TruthLabel& label : labels) {
    const auto& c = library.books[label.book].label_corners;
    const Eigen::Vector3d a(c[0][0], c[0][1], c[0][2]), b(c[1][0], c[1][1], c[1][2]), d(c[3][0], c[3][1], c[3][2]);
    sum -= (b - a).cross(d - a).normalized();
  }
  return sum.normalized();
}

int best_match(const Quad& found, const std::vector<TruthLabel>& truth, double threshold) {
  int best = -1;
  double best_iou = threshold;
  for (std::size_t t = 0; t < truth.size(); ++t) {
    const double v = iou(found, truth[t].corners);
    if (v >= best_iou) {
      best_iou = v;
      best = static_cast<int>(t);
    }
  }
  return best;
}

// the scene's view target raised or lowered to the labels' row nearest to it, so that the
// closer reading view has the labels in the middle of the image
Eigen::Vector3d label_row_target(const scene::GeneratedLibrary& library, const scene::SceneDescription& scene) {
  Eigen::Vector3d target(scene.robot.view.target[0], scene.robot.view.target[1], scene.robot.view.target[2]);
  double nearest = std::numeric_limits<double>::infinity();
  double row_height = target.z();
  for (const scene::GeneratedBook& book : library.books) {
    if (book.flags.missing) continue;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto& c : book.label_corners) centre += 0.25 * Eigen::Vector3d(c[0], c[1], c[2]);
    const double distance = (centre - target).norm();
    if (distance < nearest) {
      nearest = distance;
      row_height = centre.z();
    }
  }
  target.z() = row_height;
  return target;
}

double mean(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v;
  return values.empty() ? 0.0 : sum / static_cast<double>(values.size());
}

double maximum(const std::vector<double>& values) {
  return values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
}

// writes the views a seed grabbed, named by seed and view
void save_view(const std::filesystem::path& folder, std::uint64_t seed, const std::string& what, const cv::Mat& image) {
  const std::filesystem::path file = folder / ("seed" + std::to_string(seed) + "_" + what + "_left.png");
  if (!cv::imwrite(file.string(), image)) throw RuntimeError("cannot write " + file.string());
}

// the referee of one seed: it watches the reading through the task's observer and scores it
// against the generated library
class VisionReferee final : public tasks::ShelfReadingObserver {
 public:
  VisionReferee(sim::SimSession& sim, const kinematics::ArmModel& arm, std::uint64_t seed,
                const VisionEvaluationOptions& options, VisionEvaluation& e)
      : sim_(sim),
        library_(sim.ground_truth().library),
        arm_(arm),
        calibration_(sim.camera_calibration()),
        seed_(seed),
        tag_(fmt::format("seed {}: ", seed)),
        options_(options),
        e_(e) {}

  const std::string& tag() const { return tag_; }

  // the camera where the set-up put it: false, with a note, when it sees no label
  bool sees_labels() {
    arrival_labels_ = visible_labels(library_, world_T_left(), calibration_.left, 0.0);
    if (arrival_labels_.empty()) e_.notes.push_back(tag_ + "no label in view where the camera arrived");
    return !arrival_labels_.empty();
  }

  void on_view(const std::string& name, const cv::Mat& left) override {
    if (options_.save_views) save_view(*options_.save_views, seed_, name, left);
  }

  void on_arrival(const tasks::RobotReadings&, const vision::PlaneEstimate& plane) override {
    const Eigen::Isometry3d world_T_arrival = world_T_left();
    normal_world_ = true_book_normal(library_, arrival_labels_);
    const Eigen::Vector3d normal_camera = world_T_arrival.linear().transpose() * normal_world_;
    e_.plane_errors.push_back(std::acos(std::clamp(plane.normal.dot(normal_camera), -1.0, 1.0)) *
                              units::kDegreesPerRadian);
    spdlog::debug(
        "{}plane {:.2f} deg off the truth, rows {}-{}, {} of {} matches on it ({} on labels), rms {:.1f} mm; normal "
        "({:.4f}, {:.4f}, {:.4f}), true ({:.4f}, {:.4f}, {:.4f})",
        tag_, e_.plane_errors.back(), plane.region.y, plane.region.y + plane.region.height, plane.inliers,
        plane.correspondences, plane.patch_points, plane.rms_residual * 1000.0, plane.normal.x(), plane.normal.y(),
        plane.normal.z(), normal_camera.x(), normal_camera.y(), normal_camera.z());
  }

  void on_aligned(const tasks::RobotReadings&) override {
    world_T_aligned_ = world_T_left();
    e_.aligned_tilts.push_back(std::acos(std::clamp(-world_T_aligned_.linear().col(2).dot(normal_world_), -1.0, 1.0)) *
                               units::kDegreesPerRadian);
  }

  void on_sweep_frame(int frame, const tasks::RobotReadings&,
                      const std::vector<vision::TrackedLabel>& tracked) override {
    const std::vector<TruthLabel> in_view = visible_labels(library_, world_T_left(), calibration_.left, 4.0);
    for (const TruthLabel& label : in_view) {
      swept_.insert(label.book);
      ++frames_in_view_[label.book];
    }
    for (const vision::TrackedLabel& label : tracked) {
      const int t = best_match(corners_of(label.track.label), in_view, 0.5);
      if (t < 0) continue;
      auto& ids = ids_of_book_[in_view[static_cast<std::size_t>(t)].book];
      if (!ids.empty() && !ids.count(label.track.id)) {
        spdlog::debug("{}frame {}: '{}' now under id {} (state {}, seen {}, at {:.1f},{:.1f} {:.1f}x{:.1f})", tag_,
                      frame, library_.books[in_view[static_cast<std::size_t>(t)].book].call_number, label.track.id,
                      static_cast<int>(label.track.state), label.track.frames_seen, label.track.label.corners[0].x,
                      label.track.label.corners[0].y, label.track.label.corners[1].x - label.track.label.corners[0].x,
                      label.track.label.corners[3].y - label.track.label.corners[0].y);
      }
      ids.insert(label.track.id);
    }
  }

  const Eigen::Isometry3d& world_T_aligned() const { return world_T_aligned_; }
  void score_reading(const tasks::ShelfReading& reading);
  void score_sweep(const std::map<int, vision::TrackedLabel>& history);

 private:
  // where the left camera truly is: the robot's odometry drifts and its calibration errs
  Eigen::Isometry3d world_T_left() const {
    tasks::RobotReadings truth;
    truth.joints.position = sim_.world().arm_position();
    const Eigen::Vector3d base = sim_.world().base_pose();
    truth.odometry.pose = {base[0], base[1], base[2]};
    return tasks::world_T_frame(truth, arm_, calibration_.end_effector_frame, calibration_.ee_T_left);
  }
  void score_label(const vision::LabelQuad& label, const tasks::ShelfReading& reading, std::size_t i,
                   const std::vector<TruthLabel>& labels, const std::vector<TruthLabel>& at_edge,
                   std::vector<bool>& used);

  sim::SimSession& sim_;
  const scene::GeneratedLibrary& library_;
  const kinematics::ArmModel& arm_;
  const hal::StereoCalibration& calibration_;  // the truth
  std::uint64_t seed_;
  std::string tag_;
  const VisionEvaluationOptions& options_;
  VisionEvaluation& e_;
  std::vector<TruthLabel> arrival_labels_;
  Eigen::Vector3d normal_world_ = Eigen::Vector3d::Zero();
  Eigen::Isometry3d world_T_aligned_ = Eigen::Isometry3d::Identity();
  std::map<std::size_t, std::set<int>> ids_of_book_;
  std::map<std::size_t, int> frames_in_view_;
  std::set<std::size_t> swept_;
};

void VisionReferee::score_label(const vision::LabelQuad& label, const tasks::ShelfReading& reading, std::size_t i,
                                const std::vector<TruthLabel>& labels, const std::vector<TruthLabel>& at_edge,
                                std::vector<bool>& used) {
  const int t = best_match(corners_of(label), labels, 0.7);
  if (t < 0 && best_match(corners_of(label), at_edge, 0.7) >= 0) {
    spdlog::debug("{}segmented label at ({:.0f}, {:.0f}) is a label at the image's edge: not scored", tag_,
                  label.corners[0].x, label.corners[0].y);
    --e_.segmented;
    return;
  }
  if (t < 0 || used[static_cast<std::size_t>(t)]) {
    spdlog::debug("{}segmented label at ({:.0f}, {:.0f}) matches no true label", tag_, label.corners[0].x,
                  label.corners[0].y);
    return;
  }
  used[static_cast<std::size_t>(t)] = true;
  ++e_.matched;
  const vision::LabelReading& with_catalog = reading.with_catalog[i];
  const vision::LabelReading& plain = reading.as_read[i];
  const std::optional<std::string>& placed = reading.by_shelf_order[i];
  const std::string& true_text = library_.books[labels[static_cast<std::size_t>(t)].book].call_number;
  const std::string& identified = placed ? *placed : with_catalog.text();
  spdlog::debug(
      "{}label at ({:.0f}, {:.0f}): true '{}', read '{}' (lines '{}'), catalog '{}' (from '{}'), confidence {:.2f} (as "
      "read {:.2f}), text {:.1f} px in the image read{}",
      tag_, label.corners[0].x, label.corners[0].y, true_text, plain.as_read(), fmt::join(plain.lines, "|"),
      with_catalog.catalog_entry.value_or("-"), with_catalog.as_read(), with_catalog.confidence, plain.confidence,
      plain.text_height,
      placed != with_catalog.catalog_entry ? ", by the shelf order '" + identified + "'" : std::string());
  const int plain_errors = character_errors(plain.as_read(), true_text);
  const int catalog_errors = character_errors(with_catalog.text(), true_text);
  e_.as_read.add(plain_errors);
  e_.with_catalog.add(catalog_errors);
  e_.as_read_confidence.emplace_back(plain.confidence, plain_errors == 0);
  e_.with_catalog_confidence.emplace_back(with_catalog.confidence, catalog_errors == 0);
  e_.scored_readings.push_back(scored(seed_, "as_read", true_text, plain, plain.as_read(), plain_errors == 0));
  e_.scored_readings.push_back(
      scored(seed_, "with_catalog", true_text, with_catalog, with_catalog.text(), catalog_errors == 0));
  e_.with_shelf_order.add(character_errors(identified, true_text));
}

void VisionReferee::score_reading(const tasks::ShelfReading& reading) {
  const std::vector<TruthLabel> labels = visible_labels(library_, world_T_aligned_, calibration_.left, 1.0);
  // labels in the image but within a pixel of its edge are neither wanted nor wrong: a quad
  // found on one is left out of the score (a benchmark's "don't care")
  std::vector<TruthLabel> at_edge;
  for (TruthLabel& label : visible_labels(library_, world_T_aligned_, calibration_.left, 0.0)) {
    const bool scored =
        std::any_of(labels.begin(), labels.end(), [&](const TruthLabel& l) { return l.book == label.book; });
    if (!scored) at_edge.push_back(std::move(label));
  }
  std::vector<bool> used(labels.size(), false);
  e_.true_labels += static_cast<int>(labels.size());
  e_.segmented += static_cast<int>(reading.labels.size());
  for (std::size_t i = 0; i < reading.labels.size(); ++i)
    score_label(reading.labels[i], reading, i, labels, at_edge, used);
  for (std::size_t t = 0; t < labels.size(); ++t) {
    if (!used[t]) {
      spdlog::debug("{}missed the label of '{}' at ({:.0f}, {:.0f})", tag_, library_.books[labels[t].book].call_number,
                    labels[t].corners[0].x, labels[t].corners[0].y);
    }
  }
}

void VisionReferee::score_sweep(const std::map<int, vision::TrackedLabel>& history) {
  e_.swept_books += static_cast<int>(swept_.size());
  for (std::size_t book : swept_) {
    const std::string& call_number = library_.books[book].call_number;
    const auto ids = ids_of_book_.find(book);
    if (ids == ids_of_book_.end()) {
      spdlog::debug("{}sweep: never located '{}' ({} frames in view)", tag_, call_number, frames_in_view_[book]);
      continue;
    }
    ++e_.located;
    if (ids->second.size() != 1) {
      spdlog::debug("{}sweep: '{}' ({} frames in view) under ids {}", tag_, call_number, frames_in_view_[book],
                    fmt::join(ids->second, ","));
      continue;
    }
    ++e_.tracked;
    const auto label = history.find(*ids->second.begin());
    e_.sweep.add(label == history.end() || !label->second.reading
                     ? static_cast<int>(call_number.size())
                     : character_errors(label->second.reading->text(), call_number));
  }
}

// the set-up, standing in for the search: the camera at the working distance from the
// labels' row nearest the view target, turned off parallel by a seeded angle
bool arrive_off_parallel(hal::Robot& robot, const kinematics::ArmModel& arm, const scene::GeneratedLibrary& library,
                         const scene::SceneDescription& scene, const VisionEvaluationOptions& options,
                         std::uint64_t seed, VisionReferee& referee, VisionEvaluation& e) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> off(-options.misalignment, options.misalignment);
  const double yaw = off(random) / units::kDegreesPerRadian, pitch = off(random) / units::kDegreesPerRadian;
  const Eigen::Vector3d target = label_row_target(library, scene);
  const Eigen::Isometry3d camera_goal =
      controllers::look_at_from_base(target, options.working_distance, robot.base->odometry().pose) *
      Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX());
  const tasks::MoveResult move = tasks::move_frame_to(robot, arm, camera_goal, kinematics::frames::kCamera);
  if (!move.ok) {
    e.notes.push_back(referee.tag() + move.why);
    return false;
  }
  return referee.sees_labels();
}

void add_stats(const tasks::ReadingStats& stats, const std::string& tag, VisionEvaluation& e) {
  e.ocr_labels += stats.ocr_labels;
  e.ocr_milliseconds += stats.ocr_milliseconds;
  e.plain_ocr_labels += stats.plain_ocr_labels;
  e.plain_ocr_milliseconds += stats.plain_ocr_milliseconds;
  e.closer_looks += stats.closer_looks;
  e.closer_looks_missed += stats.closer_looks_missed;
  e.closer_tie_looks += stats.closer_tie_looks;
  for (const std::string& note : stats.notes) e.notes.push_back(tag + note);
}

// one seed: arrive off parallel (the set-up), then the task aligns, reads and sweeps along
// the shelf while the referee scores it
void evaluate_seed(const RobotMaker& make_robot, const scene::SceneDescription& scene,
                   const VisionEvaluationOptions& options, std::uint64_t seed, vision::OcrEngine& engine,
                   VisionEvaluation& e) {
  tasks::RobotSession session(make_robot(RobotRequest{options.scene, seed, std::nullopt}));
  hal::Robot& robot = session.robot();
  const std::shared_ptr<sim::SimSession> sim = sim::find_session(robot);
  if (!sim)
    throw InputError("eval-vision needs the simulator (its referee reads the ground truth): choose --driver sim");
  const scene::GeneratedLibrary& library = sim->ground_truth().library;
  tasks::start_robot(robot);
  const SimulationCost start = cost_so_far(*sim);
  // the cost is counted however the seed ends
  struct CostOnExit {
    const sim::SimSession& session;
    const SimulationCost& start;
    VisionEvaluation& e;
    ~CostOnExit() { e.simulation += cost_since(start, session); }
  } cost_on_exit{*sim, start, e};
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  VisionReferee referee(*sim, arm, seed, options, e);
  if (!arrive_off_parallel(robot, arm, library, scene, options, seed, referee, e)) return;

  tasks::ShelfReadingOptions reading_options;
  reading_options.working_distance = options.working_distance;
  reading_options.reading_readout = options.reading_readout;
  reading_options.closer_looks = options.closer_looks;
  reading_options.closer_look = options.closer_look;
  reading_options.plane_seed = seed;
  tasks::ReadingStats stats;
  const bool aligned = tasks::align_to_books(robot, arm, reading_options, stats, referee).has_value();
  if (aligned) {
    const tasks::Catalog catalog = library_catalog(library);
    const tasks::ShelfReading reading =
        tasks::read_shelf_view(robot, arm, catalog, engine, reading_options, stats, referee);
    referee.score_reading(reading);
    if (options.sweep_seconds > 0.0 && reading.arm_back) {
      // the tracking experiment: the base carries the camera along the shelf
      vision::VisionPipeline pipeline(engine);
      pipeline.set_catalog(&catalog.index());
      // along the shelf as the robot sees it aligned: its own readings and calibration
      const hal::StereoCalibration& told = robot.camera->calibration();
      const Eigen::Vector3d along =
          tasks::world_T_frame(tasks::readings_of(robot), arm, told.end_effector_frame, told.ee_T_left).linear().col(0);
      tasks::SweepOptions sweep{options.sweep_seconds, options.sweep_speed, options.frame_rate, along};
      const tasks::SweepResult swept = tasks::sweep_shelf(robot, pipeline, sweep, stats, referee);
      e.frames += swept.frames;
      e.segmentation_tracking_milliseconds += swept.segmentation_tracking_milliseconds;
      referee.score_sweep(pipeline.history());
    }
  }
  add_stats(stats, referee.tag(), e);
}

}  // namespace

void OcrScore::add(int errors) {
  ++read;
  wrong_characters += errors;
  if (errors == 0) {
    ++read_fully;
  } else if (errors <= 2) {
    ++one_or_two_wrong;
  } else {
    ++more_wrong;
  }
}

nlohmann::json OcrScore::to_json() const {
  const auto share = [&](int part) { return read ? static_cast<double>(part) / read : 0.0; };
  return {{"labels", read},
          {"read_fully", share(read_fully)},
          {"one_or_two_wrong", share(one_or_two_wrong)},
          {"more_wrong", share(more_wrong)},
          {"wrong_characters_per_label", read ? static_cast<double>(wrong_characters) / read : 0.0}};
}

int character_errors(const std::string& read, const std::string& truth) {
  // the plain edit distance: every confusion costs a whole character here
  return static_cast<int>(std::lround(lcc::ocr_edit_cost(read, truth, 1.0)));
}

VisionEvaluation evaluate_vision(const RobotMaker& make_robot, const VisionEvaluationOptions& options) {
  if (options.last_seed < options.first_seed) throw InputError("--seeds: the range A..B must have A <= B");
  if (!(options.working_distance > 0.1 && options.working_distance < 1.5))
    throw InputError("--distance must be in (0.1, 1.5) m");
  if (options.sweep_seconds > 0.0 && !(options.frame_rate > 0.0 && options.frame_rate <= 100.0)) {
    throw InputError("--fps must be in (0, 100]");
  }
  const scene::SceneDescription scene = scene::load_scene_or_default(options.scene);
  if (options.save_views) {
    std::error_code error;
    std::filesystem::create_directories(*options.save_views, error);
    if (error || !std::filesystem::is_directory(*options.save_views, error)) {
      throw InputError(options.save_views->string() + ": --save-views cannot be made a folder (" + error.message() +
                       ")");
    }
  }
  const std::unique_ptr<vision::OcrEngine> engine = vision::make_ocr_engine(options.engine);
  VisionEvaluation evaluation;
  for (std::uint64_t seed = options.first_seed; seed <= options.last_seed; ++seed) {
    spdlog::info("eval-vision: seed {}", seed);
    evaluate_seed(make_robot, scene, options, seed, *engine, evaluation);
  }
  return evaluation;
}

std::vector<ReliabilityBin> reliability_table(const std::vector<std::pair<double, bool>>& readings) {
  std::vector<ReliabilityBin> bins(10);
  for (std::size_t i = 0; i < bins.size(); ++i) {
    bins[i].low = 0.1 * static_cast<double>(i);
    bins[i].high = 0.1 * static_cast<double>(i + 1);
  }
  for (const auto& [confidence, right] : readings) {
    const int bin = std::clamp(static_cast<int>(std::floor(confidence * 10.0)), 0, 9);
    ++bins[static_cast<std::size_t>(bin)].readings;
    bins[static_cast<std::size_t>(bin)].right += right ? 1 : 0;
  }
  return bins;
}

ConfidentReadings confident_readings(const std::vector<std::pair<double, bool>>& readings, double threshold) {
  ConfidentReadings out;
  for (const auto& [confidence, right] : readings) {
    if (confidence < threshold) continue;
    ++out.readings;
    out.right += right ? 1 : 0;
  }
  return out;
}

nlohmann::json ScoredReading::to_json() const {
  return {{"seed", seed},
          {"mode", mode},
          {"truth", truth},
          {"text", text},
          {"right", right},
          {"confidence", confidence},
          {"probability", probability},
          {"engine_confidence", evidence.engine_confidence},
          {"least_character_confidence", evidence.least_character_confidence},
          {"repair_cost", evidence.repair_cost},
          {"readings_taken", evidence.readings_taken},
          {"readings_agreeing", evidence.readings_agreeing},
          {"text_height", evidence.text_height},
          {"catalog_cost", evidence.catalog_cost},
          {"catalog_matched", evidence.catalog_matched}};
}

ScoredReading ScoredReading::from_json(const nlohmann::json& j) {
  ScoredReading r;
  r.seed = j.at("seed").get<std::uint64_t>();
  r.mode = j.at("mode").get<std::string>();
  r.truth = j.at("truth").get<std::string>();
  r.text = j.at("text").get<std::string>();
  r.right = j.at("right").get<bool>();
  r.confidence = j.at("confidence").get<double>();
  r.probability = j.at("probability").get<double>();
  r.evidence.engine_confidence = j.at("engine_confidence").get<double>();
  r.evidence.least_character_confidence = j.at("least_character_confidence").get<double>();
  r.evidence.repair_cost = j.at("repair_cost").get<double>();
  r.evidence.readings_taken = j.at("readings_taken").get<int>();
  r.evidence.readings_agreeing = j.at("readings_agreeing").get<int>();
  r.evidence.text_height = j.at("text_height").get<double>();
  r.evidence.catalog_cost = j.at("catalog_cost").get<double>();
  r.evidence.catalog_matched = j.at("catalog_matched").get<bool>();
  return r;
}

namespace {

// the table, and the readings at or above 0.8 (the target: at most 1% of them wrong)
nlohmann::json reliability_json(const std::vector<std::pair<double, bool>>& readings) {
  nlohmann::json bins = nlohmann::json::array();
  for (const ReliabilityBin& b : reliability_table(readings)) {
    bins.push_back({{"low", b.low}, {"high", b.high}, {"readings", b.readings}, {"right", b.right}});
  }
  const ConfidentReadings confident = confident_readings(readings);
  return {{"bins", bins}, {"confident_readings", confident.readings}, {"confident_right", confident.right}};
}

// each scored reading's probability of `mode`, and whether it was right
std::vector<std::pair<double, bool>> scored_probabilities(const VisionEvaluation& e, const std::string& mode) {
  std::vector<std::pair<double, bool>> out;
  for (const ScoredReading& r : e.scored_readings) {
    if (r.mode == mode) out.emplace_back(r.probability, r.right);
  }
  return out;
}

}  // namespace

nlohmann::json to_json(const VisionEvaluation& e) {
  const auto share = [](int part, int whole) { return whole ? static_cast<double>(part) / whole : 0.0; };
  nlohmann::json ocr = {
      {"as_read", e.as_read.to_json()},
      {"with_catalog", e.with_catalog.to_json()},
      {"with_catalog_and_shelf_order", e.with_shelf_order.to_json()},
      {"ms_per_label", e.ocr_labels ? e.ocr_milliseconds / e.ocr_labels : 0.0},
      {"ms_per_label_as_read", e.plain_ocr_labels ? e.plain_ocr_milliseconds / e.plain_ocr_labels : 0.0},
      {"closer_looks", e.closer_looks},
      {"closer_looks_missed", e.closer_looks_missed},
      {"closer_tie_looks", e.closer_tie_looks},
      {"reliability",
       {{"as_read", reliability_json(e.as_read_confidence)},
        {"with_catalog", reliability_json(e.with_catalog_confidence)}}},
      {"probability_reliability",
       {{"as_read", reliability_json(scored_probabilities(e, "as_read"))},
        {"with_catalog", reliability_json(scored_probabilities(e, "with_catalog"))}}}};
  return {{"segmentation",
           {{"true_labels", e.true_labels},
            {"segmented", e.segmented},
            {"matched", e.matched},
            {"precision", e.precision()},
            {"recall", e.recall()}}},
          {"ocr", ocr},
          {"plane",
           {{"views", e.plane_errors.size()},
            {"normal_error_deg_mean", mean(e.plane_errors)},
            {"normal_error_deg_max", maximum(e.plane_errors)},
            {"aligned_tilt_deg_mean", mean(e.aligned_tilts)},
            {"aligned_tilt_deg_max", maximum(e.aligned_tilts)}}},
          {"tracking",
           {{"books", e.swept_books},
            {"located", e.located},
            {"tracked_one_id", e.tracked},
            {"tracked_fraction", share(e.tracked, e.swept_books)},
            {"frames", e.frames},
            {"segmentation_tracking_ms_per_frame", e.frames ? e.segmentation_tracking_milliseconds / e.frames : 0.0},
            {"ocr", e.sweep.to_json()}}},
          {"notes", e.notes},
          {"simulation", to_json(e.simulation)}};
}

std::string format_table(const VisionEvaluation& e, const std::string& engine) {
  const auto share = [](int part, int whole) { return whole ? static_cast<double>(part) / whole : 0.0; };
  const auto per_label = [](const OcrScore& s) {
    return s.read ? static_cast<double>(s.wrong_characters) / s.read : 0.0;
  };
  std::string out;
  const auto row = [&](const std::string& name, const std::string& ours, const std::string& papers) {
    out += fmt::format("{:<50} {:<22} {}\n", name, ours, papers);
  };
  const auto ratio = [&](int part, int whole) {
    return fmt::format("{:.3f} ({}/{})", share(part, whole), part, whole);
  };
  row("measure", "ours", "papers");
  row("segmentation precision", ratio(e.matched, e.segmented), "-");
  row("segmentation recall", ratio(e.matched, e.true_labels), "-");
  row("books tracked under one id (sweep)", ratio(e.tracked, e.swept_books), "0.91 (22/24)");
  for (const auto& [name, score] : {std::pair<std::string, const OcrScore*>{"as read", &e.as_read},
                                    {"with catalog", &e.with_catalog},
                                    {"with catalog and order", &e.with_shelf_order}}) {
    row("labels read fully, " + engine + ", " + name, ratio(score->read_fully, score->read), "0.50");
    row("  with 1-2 wrong characters", ratio(score->one_or_two_wrong, score->read), "0.30");
    row("  with more wrong", ratio(score->more_wrong, score->read), "0.20");
    row("  wrong characters per label", fmt::format("{:.3f}", per_label(*score)), "1.3");
  }
  row("books read fully over the sweep", ratio(e.sweep.read_fully, e.sweep.read), "-");
  row("plane normal error, deg (mean / max)",
      fmt::format("{:.2f} / {:.2f}", mean(e.plane_errors), maximum(e.plane_errors)), "-");
  row("camera off parallel after alignment, deg",
      fmt::format("{:.2f} / {:.2f}", mean(e.aligned_tilts), maximum(e.aligned_tilts)), "-");
  row("segmentation + tracking, ms/frame",
      fmt::format("{:.2f}", e.frames ? e.segmentation_tracking_milliseconds / e.frames : 0.0), "42");
  row("labels read again from closer (missed; second views)",
      fmt::format("{} ({}; {})", e.closer_looks, e.closer_looks_missed, e.closer_tie_looks), "-");
  row("OCR, ms/label, with catalog / as read",
      fmt::format("{:.1f} / {:.1f}", e.ocr_labels ? e.ocr_milliseconds / e.ocr_labels : 0.0,
                  e.plain_ocr_labels ? e.plain_ocr_milliseconds / e.plain_ocr_labels : 0.0),
      "130");
  for (const auto& [name, readings] :
       {std::pair<std::string, const std::vector<std::pair<double, bool>>*>{"as read", &e.as_read_confidence},
        {"with catalog", &e.with_catalog_confidence}}) {
    const ConfidentReadings confident = confident_readings(*readings);
    row("readings of confidence >= 0.8 right, " + name, ratio(confident.right, confident.readings), "-");
  }
  for (const auto& [name, mode] :
       {std::pair<std::string, std::string>{"as read", "as_read"}, {"with catalog", "with_catalog"}}) {
    const ConfidentReadings confident = confident_readings(scored_probabilities(e, mode));
    row("readings of probability >= 0.8 right, " + name, ratio(confident.right, confident.readings), "-");
  }
  for (const std::string& note : e.notes) out += "note: " + note + "\n";
  return out;
}

}  // namespace librarian::evaluation

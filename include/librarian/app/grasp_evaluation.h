#pragma once
/// @file
/// `librarian grasp`, `calibrate-grasp` and `eval-grasp`: one book grasped and extracted in
/// simulation, the offline learning of the servo's desired feature, and the grasp benchmark.
///
/// This is evaluation code. The start pose (the robot in front of the shelf, the label in
/// view) is set from the generator's ground truth, standing in for the search; from there on
/// the controller sees only the cameras, the wrist sensor, the gripper and the joint states.
/// The ground truth is read again only to score the result.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "librarian/controllers/book_grasp.h"

namespace librarian::app {

/// s* as the calibration routine stored it: the normalised x of the label's edge AD with the
/// gripper where it should be, the depth of that point, and the gripper opening at the time.
struct FeatureCalibration {
  double x = 0.0;
  double depth = 0.0;  ///< m
  double width = 0.0;  ///< m
};

/// The calibration built into the program (the output of `librarian calibrate-grasp`).
FeatureCalibration default_feature_calibration();
/// Reads a calibration written by `calibrate-grasp --out`. @throws InputError naming the file and field.
FeatureCalibration load_feature_calibration(const std::filesystem::path& file);

struct GraspRunOptions {
  std::optional<std::filesystem::path> scene;  ///< empty: the built-in default scene
  std::uint64_t seed = 1;
  std::string book;                            ///< the call number to fetch
  std::string gl;                              ///< empty: LIBRARIAN_GL, else osmesa
  std::string engine = "tesseract";            ///< OCR that identifies the target's label
  /// The start pose is off sideways by up to this (m, seeded): the error the servo corrects.
  double setup_error = 0.01;
  std::optional<std::filesystem::path> feature_calibration;  ///< empty: the built-in one
  std::optional<std::filesystem::path> video;  ///< the left camera's view, 24 frames/s
  std::optional<std::filesystem::path> plot_dir;  ///< force, feature error, width and depth plots
};

/// The result of one grasp, the JSON the command prints.
struct GraspReport {
  std::string book;
  bool success = false;
  bool refused = false;
  std::string reason;
  /// s from the start of the reach to the book drawn clear of the shelf (the 0.5 s hold after
  /// it, which measures the payload and the slip, is not counted); to the end for a failure
  double time_s = 0.0;
  double grasp_time_s = 0.0;     ///< first contact to the book gripped by the pads
  double s_per_cm = 0.0;         ///< time_s per cm of book width
  double book_width_cm = 0.0;
  double book_mass_kg = 0.0;
  double payload_kg = 0.0;       ///< the wrist sensor's estimate of the held book
  double peak_force_n = 0.0;
  double slip_mm = 0.0;          ///< of the book's point under the tcp, from the pads' grip to the end
  double slip_deg = 0.0;         ///< the book's turn in the gripper over the same time
  double neighbour_displacement_mm = 0.0;  ///< largest displacement of any other book
  std::optional<double> lateral_error_at_contact_mm;  ///< true nail position against the desired one
  std::optional<double> servo_time_constant_s;        ///< fitted to the feature error's decay
  /// at first contact, from the true poses: the book's lean (degrees, positive with its top to
  /// the right) and the tool's roll less that lean
  std::optional<double> book_lean_deg;
  std::optional<double> roll_error_at_contact_deg;
  /// Free books that, as the reach starts, had turned more than 2 degrees or moved more than
  /// 5 mm since they were generated: the scene was not at rest (empty when it was)
  std::vector<std::string> unsettled_books;
  std::vector<controllers::GraspEvent> events;
};

/// One grasp episode. @throws InputError for a bad scene, an unknown or unreachable book.
GraspReport run_grasp(const GraspRunOptions& options);

/// What the set-up read on one label: the catalog entry it matched, if any, and the text as
/// read.
struct SeenLabel {
  std::optional<std::string> entry;
  std::string as_read;
};

/// The target (call number `canonical`) among labels seen left to right: the one whose entry
/// it is; else, as the search reasons, the unread label whose neighbours read as the target's
/// neighbours in the catalog's shelf order (`catalog_in_order`), both exactly, or one exactly
/// and the other within 40% of its characters; else, in a run of unread labels between two
/// read exactly with as many labels as the catalog has books between those two, the one at the
/// target's place in that order; else the reading nearest the call number
/// (lcc::nearest_to_sought). Exposed for tests.
std::optional<std::size_t> identify_target(const std::vector<SeenLabel>& labels, const std::string& canonical,
                                           const std::vector<std::string>& catalog_in_order);
nlohmann::json to_json(const GraspReport& report);

/// The calibration routine: the gripper placed where it should be in front of a book of the
/// scene (from the ground truth: the offline teaching of the paper), the feature read there.
FeatureCalibration calibrate_grasp_feature(const std::optional<std::filesystem::path>& scene, std::uint64_t seed,
                                           const std::string& gl);

/// Call numbers of the books the benchmark grasps in a scene and seed: free books near the
/// view target whose neighbours are free too, in shelf order, at most `count`.
/// With `leaning_only`, only books that lean on a neighbour (the ground truth's tilted flag).
std::vector<std::string> benchmark_books(const std::optional<std::filesystem::path>& scene, std::uint64_t seed, int count,
                                         bool leaning_only = false);

std::function<int()> add_grasp_command(CLI::App& app);
std::function<int()> add_calibrate_grasp_command(CLI::App& app);
std::function<int()> add_eval_grasp_command(CLI::App& app);

}  // namespace librarian::app

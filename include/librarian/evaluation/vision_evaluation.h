#pragma once
/// @file
/// The vision benchmark (`librarian eval-vision`): the simulated robot arrives before a
/// generated bookcase, the shelf-reading task (tasks/shelf_reading.h) aligns, reads and
/// sweeps through the robot's interfaces, and the referee scores what it found against the
/// generator's ground truth. Only this referee (with the simulator) reads the ground truth.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "librarian/evaluation/grasp_benchmark.h"
#include "librarian/hal/stereo_camera.h"
#include "librarian/vision/label_reader.h"
#include "librarian/vision/reading_confidence.h"

namespace librarian::evaluation {

struct VisionEvaluationOptions {
  std::optional<std::filesystem::path> scene;  ///< empty: the built-in default scene
  std::uint64_t first_seed = 1;
  std::uint64_t last_seed = 1;
  std::string engine = "tesseract";
  double working_distance = 0.30;  ///< m, camera to books for reading (d in the paper's Figure 9), in (0.1, 1.5)
  double misalignment = 6.0;       ///< degrees in [0, 30]: the arriving camera is off parallel by up to this
  double sweep_seconds = 80.0;     ///< s >= 0, the tracking experiment: a sweep parallel to the shelf ...
  double sweep_speed = 0.01;       ///< ... at this speed (m/s) ...
  double frame_rate = 24.0;        ///< ... seen at this rate (frames/s, in (0, 100]); 0 seconds skips it
  /// The read-out labels are read from: `full`, a still at the camera's full read-out
  /// (twice the pixels each way) taken where the video frame was, the camera held still; or
  /// `decimated`, the video frame itself, as the papers read. Labels are found in the video
  /// frame either way.
  hal::Readout reading_readout = hal::Readout::full;
  /// Labels whose text is too small in the aligned view are read again from closer.
  bool closer_looks = true;
  vision::CloserLookParameters closer_look;
  /// When set, the arrival, aligned and sweep left images of each seed are written here.
  std::optional<std::filesystem::path> save_views;
};

/// OCR figures over a set of labels.
struct OcrScore {
  int read = 0;
  int read_fully = 0;
  int one_or_two_wrong = 0;
  int more_wrong = 0;
  int wrong_characters = 0;
  void add(int errors);
  nlohmann::json to_json() const;
};

/// One scored reading of a label and the evidence its confidence was weighed from
/// (vision::LabelReading), for the confidence's calibration (eval-vision --readings).
struct ScoredReading {
  std::uint64_t seed = 0;
  std::string mode;  ///< "as_read" or "with_catalog"
  std::string truth;
  std::string text;
  bool right = false;  ///< read fully right
  double confidence = 0.0;
  double probability = 0.0;  ///< vision::LabelReading::probability
  vision::ReadingEvidence evidence;
  /// One flat object: the fields above and the evidence's, under their own names.
  nlohmann::json to_json() const;
  /// The reading of one such object.
  /// @throws nlohmann::json::exception for a field missing or of the wrong type.
  static ScoredReading from_json(const nlohmann::json& j);
};

/// Counts and figures over all seeds.
struct VisionEvaluation {
  // segmentation of the aligned views (IoU >= 0.7 with the true quadrilateral)
  int true_labels = 0;
  int segmented = 0;
  int matched = 0;
  // OCR of the labels segmented in the aligned views: as the engine and the LCC grammar
  // read them with no catalog; as the robot reads them, against the library's catalog, each
  // label alone; and with what the shelf order says of those the catalog did not take
  // (lcc::entries_from_shelf_order over each shelf's labels, left to right)
  OcrScore as_read;
  OcrScore with_catalog;
  OcrScore with_shelf_order;
  /// each scored reading's confidence and whether it read fully right: the reliability of
  /// the confidence, as read and against the catalog
  std::vector<std::pair<double, bool>> as_read_confidence;
  std::vector<std::pair<double, bool>> with_catalog_confidence;
  std::vector<ScoredReading> scored_readings;  ///< every scored reading, both modes
  int ocr_labels = 0;                   ///< readings against the catalog (every label segmented, and again from closer)
  double ocr_milliseconds = 0.0;        ///< in total, reading against the catalog
  int plain_ocr_labels = 0;             ///< readings without the catalog (as ocr_labels)
  double plain_ocr_milliseconds = 0.0;  ///< in total, reading without it
  int closer_looks = 0;                 ///< labels read again from a closer view
  /// labels whose closer view the arm reached from no distance, or where no label was seen
  /// near the image centre
  int closer_looks_missed = 0;
  int closer_tie_looks = 0;  ///< second closer views, where the first disagreed with the aligned view
  // plane estimate at arrival, and the camera's tilt after the alignment
  std::vector<double> plane_errors;   ///< degrees
  std::vector<double> aligned_tilts;  ///< degrees
  // the sweep
  int swept_books = 0;  ///< books wholly in view in at least one frame
  int located = 0;      ///< of them, matched by a track in some frame
  int tracked = 0;      ///< of them, matched by one track id only
  OcrScore sweep;       ///< the best reading of each tracked book, with the catalog
  int frames = 0;
  double segmentation_tracking_milliseconds = 0.0;  ///< in total over the frames
  std::vector<std::string> notes;                   ///< per-seed remarks (IK failures, invalid planes)
  SimulationCost simulation;                        ///< of the seeds' episodes, from the robot's start

  double precision() const { return segmented ? static_cast<double>(matched) / segmented : 0.0; }
  double recall() const { return true_labels ? static_cast<double>(matched) / true_labels : 0.0; }
};

/// Runs the evaluation on robots from `make_robot` (which must be simulated).
/// @throws InputError for a bad scene or options.
VisionEvaluation evaluate_vision(const RobotMaker& make_robot, const VisionEvaluationOptions& options);

nlohmann::json to_json(const VisionEvaluation& evaluation);
/// The figures as a table, beside the papers' figures.
std::string format_table(const VisionEvaluation& evaluation, const std::string& engine);

/// One bin of a reliability table: readings whose confidence is in [low, high).
struct ReliabilityBin {
  double low = 0.0;
  double high = 0.1;
  int readings = 0;
  int right = 0;  ///< read fully right
};

/// Ten bins of confidence, [0, 0.1) ... [0.9, 1.0] (the last closed): how often a reading of
/// that confidence was right. A calibrated confidence has right / readings near the bin's middle.
std::vector<ReliabilityBin> reliability_table(const std::vector<std::pair<double, bool>>& readings);

/// The readings at or above `threshold` (#28's target: at most 1% of those at 0.8 wrong).
struct ConfidentReadings {
  int readings = 0;
  int right = 0;
};
ConfidentReadings confident_readings(const std::vector<std::pair<double, bool>>& readings, double threshold = 0.8);

/// Edit distance between two texts, spaces ignored (the wrong characters of a reading).
int character_errors(const std::string& read, const std::string& truth);

}  // namespace librarian::evaluation

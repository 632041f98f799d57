#pragma once
/// @file
/// Reading a shelf view, written once against the robot's interfaces (paper 000, section 4;
/// paper 001, section 4.1): the books' plane from the stereo pair and the camera aligned to
/// face it at the reading distance; the labels segmented in the video frame and read in a
/// still of the full read-out, those too small read again from closer; and the sweep along
/// the shelf that tracks them.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "librarian/hal/robot.h"
#include "librarian/kinematics/arm_model.h"
#include "librarian/tasks/catalog.h"
#include "librarian/tasks/robot_session.h"
#include "librarian/tasks/stereo_capture.h"
#include "librarian/vision/label_reader.h"
#include "librarian/vision/plane_estimation.h"
#include "librarian/vision/vision_pipeline.h"

namespace librarian::tasks {

/// How a shelf view is read.
struct ShelfReadingOptions {
  double working_distance = 0.30;  ///< m, camera to books for reading (d in Figure 9), in (0.1, 1.5)
  /// rad, the aligned camera turned about its x from facing the books square (+ looks up), in
  /// [-pi/3, pi/3]: a reading stand's tilt (tasks::ShelfStand::view_tilt), for shelves the arm
  /// cannot face square. 0: square, as the papers align.
  double view_tilt = 0.0;
  /// The read-out labels are read from: `full`, a still at the camera's full read-out taken
  /// where the video frame was, the camera held still; or `decimated`, the video frame itself,
  /// as the papers read. Labels are found in the video frame either way.
  hal::Readout reading_readout = hal::Readout::full;
  /// Labels whose text is too small in the aligned view are read again from closer.
  bool closer_looks = true;
  vision::CloserLookParameters closer_look;
  std::uint64_t plane_seed = 1;  ///< seed of the plane estimate's RANSAC, for repeatable runs
};

/// What the reading saw, for those who watch it (a referee, a recorder). Observers watch; they
/// cannot change what the task does: images come as copies, the rest as const references.
/// An observer that throws ends the task with its exception.
class ShelfReadingObserver {
 public:
  virtual ~ShelfReadingObserver() = default;
  /// A left image the task grabbed: "arrival", "aligned", "aligned_still", "closer03",
  /// "closer03_still", "closer03b", "sweep00012", ...
  virtual void on_view(const std::string& /*name*/, const cv::Mat& /*left*/) {}
  /// The plane estimated where the camera arrived (`readings` then).
  virtual void on_arrival(const RobotReadings& /*readings*/, const vision::PlaneEstimate& /*plane*/) {}
  /// The camera faces the books at the working distance.
  virtual void on_aligned(const RobotReadings& /*readings*/) {}
  /// A frame of the sweep, with the tracker's labels in it.
  virtual void on_sweep_frame(int /*frame*/, const RobotReadings& /*readings*/,
                              const std::vector<vision::TrackedLabel>& /*tracked*/) {}
};

/// Counts and costs of the reading.
struct ReadingStats {
  int ocr_labels = 0;                   ///< readings against the catalog
  double ocr_milliseconds = 0.0;        ///< in total, reading against the catalog
  int plain_ocr_labels = 0;             ///< readings without the catalog
  double plain_ocr_milliseconds = 0.0;  ///< in total, reading without it
  int closer_looks = 0;                 ///< labels read again from a closer view
  int closer_looks_missed = 0;          ///< not reached from any distance, or no label seen near the centre
  int closer_tie_looks = 0;             ///< second closer views, where the first disagreed with the aligned view
  std::vector<std::string> notes;       ///< what stopped a step
};

/// Step 1: the books' plane where the camera stands, and the camera turned and moved to face
/// it at the working distance. Returns the readings there; nullopt, with a note in `stats`,
/// when there is no plane or the arm cannot get there.
std::optional<RobotReadings> align_to_books(hal::Robot& robot, const kinematics::ArmModel& arm,
                                            const ShelfReadingOptions& options, ReadingStats& stats,
                                            ShelfReadingObserver& observer);

/// The labels of the aligned view, read.
struct ShelfReading {
  std::vector<vision::LabelQuad> labels;                   ///< in the video frame, left to right
  std::vector<vision::LabelReading> with_catalog;          ///< each label read against the catalog
  std::vector<vision::LabelReading> as_read;               ///< each read without it
  std::vector<std::optional<std::string>> by_shelf_order;  ///< entries_by_shelf_order of with_catalog
  bool arm_back = true;  ///< the arm is back at the aligned view after the closer looks
};

/// Step 2, from the aligned view: segment, read every label against `catalog` and without
/// it, read those too small again from closer (options.closer_looks), then what the shelf
/// order says of those the catalog did not take.
ShelfReading read_shelf_view(hal::Robot& robot, const kinematics::ArmModel& arm, const Catalog& catalog,
                             vision::OcrEngine& engine, const ShelfReadingOptions& options, ReadingStats& stats,
                             ShelfReadingObserver& observer);

/// The sweep along the shelf (paper 000's tracking experiment).
struct SweepOptions {
  double seconds = 80.0;     ///< s, > 0
  double speed = 0.01;       ///< m/s, > 0
  double frame_rate = 24.0;  ///< frames/s, in (0, 100]
  /// The direction to sweep, in the world (odometry's) frame: the aligned camera's x axis,
  /// along the books to the right. Only its part on the floor counts.
  Eigen::Vector3d along = Eigen::Vector3d::UnitX();
};

/// What the sweep cost.
struct SweepResult {
  int frames = 0;
  double segmentation_tracking_milliseconds = 0.0;  ///< in total over the frames
};

/// Step 3: the base carries the camera along the shelf at `options.speed` while `pipeline`
/// segments, tracks and reads each frame; the arm holds still. A sweep that stops early adds
/// a note to `stats`. @throws InputError for options out of range.
SweepResult sweep_shelf(hal::Robot& robot, vision::VisionPipeline& pipeline, const SweepOptions& options,
                        ReadingStats& stats, ShelfReadingObserver& observer);

}  // namespace librarian::tasks

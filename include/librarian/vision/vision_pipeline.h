#pragma once
/// @file
/// The vision module over an image sequence: segmentation, tracking, probabilistic selection
/// (paper 001 section 4.4) and OCR. Each label is read when it is new, and read again from a
/// later view while its reading is not confident enough.

#include <map>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "librarian/vision/label_reader.h"
#include "librarian/vision/label_segmentation.h"
#include "librarian/vision/label_tracker.h"
#include "librarian/vision/ocr_engine.h"

namespace librarian::vision {

/// The constants of the probabilistic selection: which labels are read, and when.
struct SelectionParameters {
  /// A reading at least this confident (0-1) is final: the label is not read again.
  double accept_confidence = 0.8;
  /// Reads of one label before it is given up; at least 0.
  int max_attempts = 4;
  /// Frames between two reads of one label, so that the next read sees another view; at least 0.
  int retry_interval = 4;
  /// Labels with a corner closer than this to the image's edge, pixels, are not read (the view
  /// may cut them); at least 0.
  double edge_margin = 4.0;
  /// Labels whose width over height is outside [min_aspect, max_aspect] are improbable labels
  /// (two merged, a half-segmented one): neither read nor offered for grasping. 0 < min < max.
  double min_aspect = 0.35;
  double max_aspect = 1.6;  ///< see `min_aspect`
};

/// The constants of every stage of the pipeline.
struct PipelineParameters {
  SegmentationParameters segmentation;
  TrackerParameters tracking;
  SelectionParameters selection;
  ReaderParameters reading;
};

/// A tracked label with what has been read of it.
struct TrackedLabel {
  Track track;
  std::optional<LabelReading> reading;  ///< the best so far
  int read_attempts = 0;
  int last_read_frame = -1;
  bool graspable = true;  ///< the selection's verdict on its shape
};

/// Time spent on the last frame, milliseconds.
struct FrameTimings {
  double segmentation = 0.0;
  double tracking = 0.0;
  double ocr = 0.0;
  int labels_read = 0;
};

/// Runs the pipeline frame by frame. Keeps a reference to the engine.
class VisionPipeline {
 public:
  explicit VisionPipeline(OcrEngine& engine, PipelineParameters parameters = {});

  /// Processes the next frame (8-bit grey or BGR). `known_flow`: see LabelTracker::update.
  /// @return the labels alive after it, left to right
  /// @throws InputError for an empty or unsupported image
  const std::vector<TrackedLabel>& process(const cv::Mat& image, std::optional<cv::Point2f> known_flow = std::nullopt);

  const std::vector<TrackedLabel>& labels() const { return labels_; }
  /// Every label seen so far, alive or gone, by id, with its best reading.
  const std::map<int, TrackedLabel>& history() const { return history_; }
  const LabelTracker& tracker() const { return tracker_; }
  /// Reads against this catalog from now on (nullptr: none). Keeps the pointer.
  void set_catalog(const lcc::CatalogIndex* catalog) { reader_.set_catalog(catalog); }
  const FrameTimings& last_timings() const { return timings_; }
  int frames() const { return frame_; }

 private:
  bool wants_reading(const TrackedLabel& label, cv::Size image_size) const;

  PipelineParameters parameters_;
  LabelTracker tracker_;
  LabelReader reader_;
  std::vector<TrackedLabel> labels_;
  std::map<int, TrackedLabel> history_;
  FrameTimings timings_;
  int frame_ = 0;
};

/// Merges a new reading of a label into the best one so far: two readings that agree
/// strengthen each other; otherwise the more confident one stays.
LabelReading merge_readings(const LabelReading& best, const LabelReading& next);

}  // namespace librarian::vision

#include "librarian/vision/vision_pipeline.h"

#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "librarian/common/error.h"

namespace librarian::vision {
namespace {

double milliseconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

bool plausible_shape(const LabelQuad& q, const SelectionParameters& selection) {
  const double width = label_width(q), height = label_height(q);
  if (height <= 0.0) return false;
  const double aspect = width / height;
  return aspect >= selection.min_aspect && aspect <= selection.max_aspect;
}

}  // namespace

LabelReading merge_readings(const LabelReading& best, const LabelReading& next) {
  if (best.call_number && next.call_number && *best.call_number == *next.call_number) {
    LabelReading merged = next.confidence > best.confidence ? next : best;
    merged.confidence = 1.0 - (1.0 - best.confidence) * (1.0 - next.confidence);
    return merged;
  }
  return next.confidence > best.confidence ? next : best;
}

VisionPipeline::VisionPipeline(OcrEngine& engine, PipelineParameters parameters)
    : parameters_(std::move(parameters)), tracker_(parameters_.tracking), reader_(engine, parameters_.reading) {}

bool VisionPipeline::wants_reading(const TrackedLabel& label, cv::Size image_size) const {
  const SelectionParameters& s = parameters_.selection;
  const bool segmented = label.track.state == TrackState::measured || label.track.state == TrackState::created;
  if (!label.graspable || !segmented) return false;
  if (label.reading && label.reading->confidence >= s.accept_confidence) return false;
  if (label.read_attempts >= s.max_attempts) return false;
  if (label.last_read_frame >= 0 && frame_ - label.last_read_frame < s.retry_interval) return false;
  for (const cv::Point2f& c : label.track.label.corners) {
    if (c.x < s.edge_margin || c.y < s.edge_margin || c.x > image_size.width - 1 - s.edge_margin ||
        c.y > image_size.height - 1 - s.edge_margin) {
      return false;
    }
  }
  return true;
}

const std::vector<TrackedLabel>& VisionPipeline::process(const cv::Mat& image, std::optional<cv::Point2f> known_flow) {
  if (image.empty()) throw InputError("vision pipeline: empty image");
  if (image.type() != CV_8UC1 && image.type() != CV_8UC3)
    throw InputError("vision pipeline: the image must be 8-bit grey or BGR");
  cv::Mat grey;
  if (image.type() == CV_8UC3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else {
    grey = image;
  }
  timings_ = {};
  auto start = std::chrono::steady_clock::now();
  // the colour image: segmentation tells grey paper from coloured spines by saturation
  const std::vector<LabelQuad> segmented = segment_labels(image, parameters_.segmentation);
  timings_.segmentation = milliseconds_since(start);

  start = std::chrono::steady_clock::now();
  const std::vector<Track>& tracks = tracker_.update(segmented, grey.size(), known_flow);
  std::vector<TrackedLabel> next;
  next.reserve(tracks.size());
  for (const Track& track : tracks) {
    auto known = history_.find(track.id);
    TrackedLabel label = known != history_.end() ? known->second : TrackedLabel{};
    label.track = track;
    label.graspable = plausible_shape(track.label, parameters_.selection);
    next.push_back(std::move(label));
  }
  timings_.tracking = milliseconds_since(start);

  // selection, then OCR of the selected labels only
  start = std::chrono::steady_clock::now();
  for (TrackedLabel& label : next) {
    if (!wants_reading(label, grey.size())) continue;
    const LabelReading reading = reader_.read(grey, label.track.label);
    label.reading = label.reading ? merge_readings(*label.reading, reading) : reading;
    ++label.read_attempts;
    label.last_read_frame = frame_;
    ++timings_.labels_read;
  }
  timings_.ocr = milliseconds_since(start);
  for (const TrackedLabel& label : next) history_[label.track.id] = label;
  labels_ = std::move(next);
  ++frame_;
  return labels_;
}

}  // namespace librarian::vision

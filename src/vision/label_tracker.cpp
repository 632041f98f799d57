#include "librarian/vision/label_tracker.h"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace librarian::vision {
namespace {

double height_of(const LabelQuad& q) {
  return 0.5 * (cv::norm(q.corners[3] - q.corners[0]) + cv::norm(q.corners[2] - q.corners[1]));
}
double width_of(const LabelQuad& q) {
  return 0.5 * (cv::norm(q.corners[1] - q.corners[0]) + cv::norm(q.corners[2] - q.corners[3]));
}

Track new_track(int id, const LabelQuad& label) {
  Track track;
  track.id = id;
  track.label = label;
  track.state = TrackState::created;
  track.frames_seen = 1;
  track.mean_height = height_of(label);
  track.mean_width = width_of(label);
  return track;
}

}  // namespace

double label_distance(const LabelQuad& a, const LabelQuad& b) {
  double sum = 0.0;
  for (int k = 0; k < 4; ++k) sum += cv::norm(a.corners[k] - b.corners[k]);
  return sum / 4.0;
}

cv::Point2f label_flow(const LabelQuad& now, const LabelQuad& before) {
  cv::Point2f sum(0.0F, 0.0F);
  for (int k = 0; k < 4; ++k) sum += now.corners[k] - before.corners[k];
  return sum * 0.25F;
}

LabelQuad moved(const LabelQuad& label, cv::Point2f flow) {
  LabelQuad out = label;
  for (cv::Point2f& corner : out.corners) corner += flow;
  return out;
}

LabelTracker::LabelTracker(TrackerParameters parameters) : parameters_(parameters) {}

void LabelTracker::reset() {
  tracks_.clear();
  flow_ = {0.0F, 0.0F};
}

bool LabelTracker::may_leave(const LabelQuad& label, cv::Size image_size) const {
  // labels cut by the image border are not segmented, so a label can vanish near any edge;
  // the margin grows with the flow, which carries labels further out in one frame
  const double margin = parameters_.exit_margin + cv::norm(flow_);
  for (const cv::Point2f& c : label.corners) {
    if (c.x < margin || c.y < margin || c.x > image_size.width - 1 - margin || c.y > image_size.height - 1 - margin) {
      return true;
    }
  }
  return false;
}

bool LabelTracker::improbable_size(const Track& track, const LabelQuad& label) const {
  const double sigma_h = parameters_.size_sigma * track.mean_height, sigma_w = parameters_.size_sigma * track.mean_width;
  return std::abs(height_of(label) - track.mean_height) > parameters_.size_gate * sigma_h ||
         std::abs(width_of(label) - track.mean_width) > parameters_.size_gate * sigma_w;
}

const std::vector<Track>& LabelTracker::update(const std::vector<LabelQuad>& labels, cv::Size image_size,
                                               std::optional<cv::Point2f> known_flow) {
  // every possible pair, tested against the old label moved by the flow: X ~ N(0, sigma^2)
  // around the prediction, i.e. the paper's M ~ N(v, sigma^2) with the flow's direction kept
  const cv::Point2f prediction_flow = known_flow.value_or(flow_);
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const LabelQuad predicted = moved(tracks_[i].label, prediction_flow);
    for (std::size_t j = 0; j < labels.size(); ++j) {
      const double distance = label_distance(predicted, labels[j]);
      if (distance < parameters_.match_gate * parameters_.match_sigma) pairs.emplace_back(distance, i, j);
    }
  }
  // the most probable pairs first (the density falls with the distance)
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> match_of_track(tracks_.size(), -1);
  std::vector<bool> label_taken(labels.size(), false);
  for (const auto& [distance, i, j] : pairs) {
    if (match_of_track[i] >= 0 || label_taken[j]) continue;
    match_of_track[i] = static_cast<int>(j);
    label_taken[j] = true;
  }

  std::vector<Track> next;
  cv::Point2f flow_sum(0.0F, 0.0F);
  int flow_pairs = 0;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Track track = tracks_[i];
    if (match_of_track[i] >= 0) {
      // case 3: matched; an improbable H or W is a bad segmentation of a good label
      const LabelQuad& label = labels[static_cast<std::size_t>(match_of_track[i])];
      ++track.frames_seen;
      track.frames_predicted = 0;
      if (track.frames_seen > 2 && improbable_size(track, label)) {
        const cv::Point2f centre_shift =
            0.25F * (label.corners[0] + label.corners[1] + label.corners[2] + label.corners[3]) -
            0.25F * (track.label.corners[0] + track.label.corners[1] + track.label.corners[2] + track.label.corners[3]);
        track.label = moved(track.label, centre_shift);
        track.state = TrackState::repaired;
      } else {
        flow_sum += label_flow(label, track.label);
        ++flow_pairs;
        track.label = label;
        track.state = TrackState::measured;
        const double a = parameters_.size_update;
        track.mean_height = (1.0 - a) * track.mean_height + a * height_of(label);
        track.mean_width = (1.0 - a) * track.mean_width + a * width_of(label);
      }
      next.push_back(track);
      continue;
    }
    // case 2: lost; re-created and moved by the flow unless it can have left the image
    const LabelQuad predicted = moved(track.label, prediction_flow);
    if (may_leave(predicted, image_size) || track.frames_predicted >= parameters_.max_predicted_frames) continue;
    track.label = predicted;
    track.state = TrackState::predicted;
    ++track.frames_predicted;
    next.push_back(track);
  }
  // case 1: new labels get new ids
  for (std::size_t j = 0; j < labels.size(); ++j) {
    if (!label_taken[j]) next.push_back(new_track(next_id_++, labels[j]));
  }
  // eq. 8 over every good pair: the flow for the next prediction
  if (known_flow) {
    flow_ = *known_flow;
  } else if (flow_pairs > 0) {
    flow_ = flow_sum * (1.0F / static_cast<float>(flow_pairs));
  }
  std::sort(next.begin(), next.end(), [](const Track& a, const Track& b) { return a.label.corners[0].x < b.label.corners[0].x; });
  tracks_ = std::move(next);
  return tracks_;
}

}  // namespace librarian::vision

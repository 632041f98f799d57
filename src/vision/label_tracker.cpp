#include "librarian/vision/label_tracker.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <tuple>

namespace librarian::vision {
namespace {

Track new_track(int id, const LabelQuad& label) {
  Track track;
  track.id = id;
  track.label = label;
  track.state = TrackState::created;
  track.frames_seen = 1;
  track.mean_height = label_height(label);
  track.mean_width = label_width(label);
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

double overlap_share(const LabelQuad& a, const LabelQuad& b) {
  const std::vector<cv::Point2f> pa(a.corners.begin(), a.corners.end()), pb(b.corners.begin(), b.corners.end());
  std::vector<cv::Point2f> intersection;
  const double shared = cv::intersectConvexConvex(pa, pb, intersection);
  const double smaller = std::min(std::abs(cv::contourArea(pa)), std::abs(cv::contourArea(pb)));
  return smaller > 0.0 ? shared / smaller : 0.0;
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

bool LabelTracker::has_left(const LabelQuad& label, cv::Size image_size) const {
  // a label leaves the image through its sides only; it has left once its centre has
  const cv::Point2f centre = 0.25F * (label.corners[0] + label.corners[1] + label.corners[2] + label.corners[3]);
  return centre.x < 0.0F || centre.y < 0.0F || centre.x > static_cast<float>(image_size.width - 1) ||
         centre.y > static_cast<float>(image_size.height - 1);
}

bool LabelTracker::improbable_size(const Track& track, const LabelQuad& label) const {
  const double sigma_h = parameters_.size_sigma * track.mean_height, sigma_w = parameters_.size_sigma * track.mean_width;
  return std::abs(label_height(label) - track.mean_height) > parameters_.size_gate * sigma_h ||
         std::abs(label_width(label) - track.mean_width) > parameters_.size_gate * sigma_w;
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
  std::vector<bool> matched_by_distance(tracks_.size());
  for (std::size_t i = 0; i < tracks_.size(); ++i) matched_by_distance[i] = match_of_track[i] >= 0;
  // a second pass by overlap: a segmentation that grew or shrank (a label merged with its
  // neighbour or a light spine) moves its corners beyond the gate but still covers the label
  std::vector<std::tuple<double, std::size_t, std::size_t>> overlaps;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (match_of_track[i] >= 0) continue;
    const LabelQuad predicted = moved(tracks_[i].label, prediction_flow);
    for (std::size_t j = 0; j < labels.size(); ++j) {
      if (label_taken[j]) continue;
      const double shared = overlap_share(predicted, labels[j]);
      if (shared >= parameters_.min_overlap) overlaps.emplace_back(-shared, i, j);
    }
  }
  std::sort(overlaps.begin(), overlaps.end());
  for (const auto& [share, i, j] : overlaps) {
    if (match_of_track[i] >= 0 || label_taken[j]) continue;
    match_of_track[i] = static_cast<int>(j);
    label_taken[j] = true;
  }
  // what is left and lies over a live track is a duplicate or a merge, not a new label
  for (std::size_t j = 0; j < labels.size(); ++j) {
    if (label_taken[j]) continue;
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
      if (overlap_share(moved(tracks_[i].label, prediction_flow), labels[j]) >= parameters_.min_overlap) {
        label_taken[j] = true;
        break;
      }
    }
  }

  std::vector<Track> next;
  std::vector<float> flow_x, flow_y;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Track track = tracks_[i];
    if (match_of_track[i] >= 0) {
      // case 3: matched; an improbable H or W is a bad segmentation of a good label
      const LabelQuad& label = labels[static_cast<std::size_t>(match_of_track[i])];
      ++track.frames_seen;
      track.frames_predicted = 0;
      // a track keeps its good label through a few improbable ones; a run of them means
      // its first segmentation was the bad one, and it takes the new size
      const bool improbable = improbable_size(track, label) && track.improbable_run < parameters_.max_improbable_run;
      if (improbable) {
        ++track.improbable_run;
        // the good label, displaced by the flow (the improbable one's own place is not trusted)
        track.label = moved(track.label, prediction_flow);
        track.state = TrackState::repaired;
      } else {
        const bool resized = track.improbable_run >= parameters_.max_improbable_run;
        track.improbable_run = 0;
        if (!resized && matched_by_distance[i]) {
          const cv::Point2f pair_flow = label_flow(label, track.label);
          flow_x.push_back(pair_flow.x);
          flow_y.push_back(pair_flow.y);
        }
        track.label = label;
        track.state = TrackState::measured;
        const double a = resized ? 1.0 : parameters_.size_update;
        track.mean_height = (1.0 - a) * track.mean_height + a * label_height(label);
        track.mean_width = (1.0 - a) * track.mean_width + a * label_width(label);
      }
      next.push_back(track);
      continue;
    }
    // case 2: lost; re-created and moved by the flow unless it has left the image (labels
    // cut by the border are not segmented, so one near the edge is kept until it is out)
    const LabelQuad predicted = moved(track.label, prediction_flow);
    if (has_left(predicted, image_size) || track.frames_predicted >= parameters_.max_predicted_frames) continue;
    track.label = predicted;
    track.state = TrackState::predicted;
    ++track.frames_predicted;
    next.push_back(track);
  }
  // case 1: new labels get new ids
  for (std::size_t j = 0; j < labels.size(); ++j) {
    if (!label_taken[j]) next.push_back(new_track(next_id_++, labels[j]));
  }
  // eq. 8 over the good pairs matched by distance: the flow for the next prediction
  if (known_flow) {
    flow_ = *known_flow;
  } else if (!flow_x.empty()) {
    // eq. 8 averages the pairs; their median is the same for good pairs and ignores a bad one
    const auto median = [](std::vector<float>& v) {
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
      return v[v.size() / 2];
    };
    flow_ = {median(flow_x), median(flow_y)};
  }
  std::sort(next.begin(), next.end(), [](const Track& a, const Track& b) { return a.label.corners[0].x < b.label.corners[0].x; });
  tracks_ = std::move(next);
  return tracks_;
}

}  // namespace librarian::vision

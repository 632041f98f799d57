#include "librarian/vision/label_tracker.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <tuple>

namespace librarian::vision {
namespace {

// the median of `values` (the upper one of an even count); reorders them
float median_of(std::vector<float>& values) {
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2), values.end());
  return values[values.size() / 2];
}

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

// which label each track took
struct Matching {
  std::vector<int> label_of_track;        // the label's index, -1: none
  std::vector<bool> matched_by_distance;  // taken by the distance pass (its pair flow counts)
  std::vector<bool> label_taken;          // matched, or over a live track (no new track)
};

// the image flows of the good pairs matched by distance, pixels per frame
struct PairFlows {
  std::vector<float> x, y;
};

// a label leaves the image through its sides only; it has left once its centre has
bool has_left(const LabelQuad& label, cv::Size image_size) {
  const cv::Point2f centre = label_centre(label);
  return centre.x < 0.0F || centre.y < 0.0F || centre.x > static_cast<float>(image_size.width - 1) ||
         centre.y > static_cast<float>(image_size.height - 1);
}

// whether a label's H or W lies beyond the gate from its track's means
bool improbable_size(const Track& track, const LabelQuad& label, const TrackerParameters& parameters) {
  const double sigma_h = parameters.size_sigma * track.mean_height, sigma_w = parameters.size_sigma * track.mean_width;
  return std::abs(label_height(label) - track.mean_height) > parameters.size_gate * sigma_h ||
         std::abs(label_width(label) - track.mean_width) > parameters.size_gate * sigma_w;
}

// each track the label nearest its prediction within the gate, the most probable pairs first
// (the density falls with the distance)
Matching match_by_distance(const std::vector<Track>& tracks, const std::vector<LabelQuad>& labels, cv::Point2f flow,
                           const TrackerParameters& parameters) {
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const LabelQuad predicted = moved(tracks[i].label, flow);
    for (std::size_t j = 0; j < labels.size(); ++j) {
      const double distance = label_distance(predicted, labels[j]);
      if (distance < parameters.match_gate * parameters.match_sigma) pairs.emplace_back(distance, i, j);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  Matching matching;
  matching.label_of_track.assign(tracks.size(), -1);
  matching.label_taken.assign(labels.size(), false);
  for (const auto& [distance, i, j] : pairs) {
    if (matching.label_of_track[i] >= 0 || matching.label_taken[j]) continue;
    matching.label_of_track[i] = static_cast<int>(j);
    matching.label_taken[j] = true;
  }
  matching.matched_by_distance.resize(tracks.size());
  for (std::size_t i = 0; i < tracks.size(); ++i) matching.matched_by_distance[i] = matching.label_of_track[i] >= 0;
  return matching;
}

// a second pass by overlap: a segmentation that grew or shrank (a label merged with its
// neighbour or a light spine) moves its corners beyond the gate but still covers the label;
// the largest shares first
void match_by_overlap(const std::vector<Track>& tracks, const std::vector<LabelQuad>& labels, cv::Point2f flow,
                      const TrackerParameters& parameters, Matching& matching) {
  std::vector<std::tuple<double, std::size_t, std::size_t>> overlaps;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    if (matching.label_of_track[i] >= 0) continue;
    const LabelQuad predicted = moved(tracks[i].label, flow);
    for (std::size_t j = 0; j < labels.size(); ++j) {
      if (matching.label_taken[j]) continue;
      const double shared = overlap_share(predicted, labels[j]);
      if (shared >= parameters.min_overlap) overlaps.emplace_back(-shared, i, j);
    }
  }
  std::sort(overlaps.begin(), overlaps.end());
  for (const auto& [share, i, j] : overlaps) {
    if (matching.label_of_track[i] >= 0 || matching.label_taken[j]) continue;
    matching.label_of_track[i] = static_cast<int>(j);
    matching.label_taken[j] = true;
  }
}

// what is left and lies over a live track is a duplicate or a merge, not a new label
void take_labels_over_live_tracks(const std::vector<Track>& tracks, const std::vector<LabelQuad>& labels,
                                  cv::Point2f flow, const TrackerParameters& parameters, Matching& matching) {
  for (std::size_t j = 0; j < labels.size(); ++j) {
    if (matching.label_taken[j]) continue;
    for (std::size_t i = 0; i < tracks.size(); ++i) {
      if (overlap_share(moved(tracks[i].label, flow), labels[j]) >= parameters.min_overlap) {
        matching.label_taken[j] = true;
        break;
      }
    }
  }
}

// case 3: a track matched with `label`; an improbable H or W is a bad segmentation of a good
// label. A good pair's flow goes to `pair_flows` when it was matched by distance
Track measured_track(Track track, const LabelQuad& label, bool by_distance, cv::Point2f flow,
                     const TrackerParameters& parameters, PairFlows& pair_flows) {
  ++track.frames_seen;
  track.frames_predicted = 0;
  // a track keeps its good label through a few improbable ones; a run of them means
  // its first segmentation was the bad one, and it takes the new size
  const bool improbable =
      improbable_size(track, label, parameters) && track.improbable_run < parameters.max_improbable_run;
  if (improbable) {
    ++track.improbable_run;
    // the good label, displaced by the flow (the improbable one's own place is not trusted)
    track.label = moved(track.label, flow);
    track.state = TrackState::repaired;
    return track;
  }
  const bool resized = track.improbable_run >= parameters.max_improbable_run;
  track.improbable_run = 0;
  if (!resized && by_distance) {
    const cv::Point2f pair_flow = label_flow(label, track.label);
    pair_flows.x.push_back(pair_flow.x);
    pair_flows.y.push_back(pair_flow.y);
  }
  track.label = label;
  track.state = TrackState::measured;
  const double a = resized ? 1.0 : parameters.size_update;
  track.mean_height = (1.0 - a) * track.mean_height + a * label_height(label);
  track.mean_width = (1.0 - a) * track.mean_width + a * label_width(label);
  return track;
}

// the tracks after this frame, in their order: each matched one measured (or repaired), each
// lost one (case 2) moved by the flow unless it has left the image or was predicted too long
// (labels cut by the border are not segmented, so one near the edge is kept until it is out)
std::vector<Track> followed_tracks(const std::vector<Track>& tracks, const std::vector<LabelQuad>& labels,
                                   const Matching& matching, cv::Point2f flow, cv::Size image_size,
                                   const TrackerParameters& parameters, PairFlows& pair_flows) {
  std::vector<Track> next;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    Track track = tracks[i];
    if (matching.label_of_track[i] >= 0) {
      const LabelQuad& label = labels[static_cast<std::size_t>(matching.label_of_track[i])];
      next.push_back(measured_track(track, label, matching.matched_by_distance[i], flow, parameters, pair_flows));
      continue;
    }
    const LabelQuad predicted = moved(track.label, flow);
    if (has_left(predicted, image_size) || track.frames_predicted >= parameters.max_predicted_frames) continue;
    track.label = predicted;
    track.state = TrackState::predicted;
    ++track.frames_predicted;
    next.push_back(track);
  }
  return next;
}

// case 1: the labels no track took get new ids
void add_new_tracks(const std::vector<LabelQuad>& labels, const Matching& matching, int& next_id,
                    std::vector<Track>& tracks) {
  for (std::size_t j = 0; j < labels.size(); ++j) {
    if (!matching.label_taken[j]) tracks.push_back(new_track(next_id++, labels[j]));
  }
}

// the flow for the next prediction: the known one, else eq. 8 over the good pairs matched by
// distance, else `flow` as it was. Eq. 8 averages the pairs; their median is the same for
// good pairs and ignores a bad one
cv::Point2f next_flow(std::optional<cv::Point2f> known_flow, PairFlows& pair_flows, cv::Point2f flow) {
  if (known_flow) return *known_flow;
  if (pair_flows.x.empty()) return flow;
  return {median_of(pair_flows.x), median_of(pair_flows.y)};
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

const std::vector<Track>& LabelTracker::update(const std::vector<LabelQuad>& labels, cv::Size image_size,
                                               std::optional<cv::Point2f> known_flow) {
  // every pair is tested against the old label moved by the flow: X ~ N(0, sigma^2) around
  // the prediction, i.e. the paper's M ~ N(v, sigma^2) with the flow's direction kept
  const cv::Point2f prediction_flow = known_flow.value_or(flow_);
  Matching matching = match_by_distance(tracks_, labels, prediction_flow, parameters_);
  match_by_overlap(tracks_, labels, prediction_flow, parameters_, matching);
  take_labels_over_live_tracks(tracks_, labels, prediction_flow, parameters_, matching);
  PairFlows pair_flows;
  std::vector<Track> next =
      followed_tracks(tracks_, labels, matching, prediction_flow, image_size, parameters_, pair_flows);
  add_new_tracks(labels, matching, next_id_, next);
  flow_ = next_flow(known_flow, pair_flows, flow_);
  std::sort(next.begin(), next.end(),
            [](const Track& a, const Track& b) { return a.label.corners[0].x < b.label.corners[0].x; });
  tracks_ = std::move(next);
  return tracks_;
}

}  // namespace librarian::vision

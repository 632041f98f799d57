#pragma once
/// @file
/// Probabilistic matching of labels between consecutive images and motion estimation
/// (paper 001 section 4.3, eqs. 6-12): every frame is segmented in full, and the tracker
/// links the new labels to the old ones, remembers well-segmented labels to repair bad
/// segmentations, and re-creates labels lost where they cannot have left the image.

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "librarian/vision/label_segmentation.h"

namespace librarian::vision {

/// The constants of the tracker.
struct TrackerParameters {
  /// sigma of X, the distance between a label and its match (eq. 7), pixels; positive. The
  /// match is tested against the label moved by the estimated flow, so the distance left is
  /// the flow's error, which is what sigma models.
  double match_sigma = 6.0;
  /// Pairs further apart than this many sigmas are no match; positive.
  double match_gate = 3.0;
  /// sigma of a label's height H and width W, as a share of the track's mean H and W; positive.
  double size_sigma = 0.12;
  /// A matched label whose H or W is further than this many sigmas from its track's mean is
  /// a bad segmentation: the track's good label, moved by the flow, replaces it. Positive.
  double size_gate = 3.0;
  /// Frames a label is kept by prediction alone before it is dropped; at least 0.
  int max_predicted_frames = 48;
  /// A label left unmatched by distance is matched to a lost track it overlaps by at least
  /// this share of the smaller area; one over a live track is a duplicate or a merge, not a
  /// new label. In (0, 1].
  double min_overlap = 0.5;
  /// After this many improbable segmentations in a row a track takes the new size: its
  /// first one was the bad segmentation. At least 0.
  int max_improbable_run = 12;
  /// Weight of the newest good measurement in a track's mean H and W (an exponential
  /// average); in [0, 1].
  double size_update = 0.2;
};

/// What became of a track in the last frame.
enum class TrackState {
  measured,   ///< matched with a good segmentation
  repaired,   ///< matched, but the segmentation was improbable: the good label moved by the flow
  predicted,  ///< not segmented where it cannot have left: moved by the flow
  created,    ///< new this frame
};

/// A label followed through the frames under one id.
struct Track {
  int id = 0;
  LabelQuad label;  ///< where it is in the last frame (measured or predicted)
  TrackState state = TrackState::created;
  int frames_seen = 0;       ///< frames in which a segmentation matched it
  int frames_predicted = 0;  ///< consecutive frames it was only predicted
  int improbable_run = 0;    ///< consecutive matches with an improbable size
  double mean_height = 0.0;  ///< H of its good segmentations (their running mean), pixels
  double mean_width = 0.0;   ///< W of its good segmentations (their running mean), pixels
};

/// M(S_i, S_j): the mean distance of the four corners (eq. 6), pixels.
double label_distance(const LabelQuad& a, const LabelQuad& b);
/// The image flow of one matched pair: the mean corner displacement (eqs. 8-12).
cv::Point2f label_flow(const LabelQuad& now, const LabelQuad& before);
/// The area two labels share, as a share of the smaller one's (0-1).
double overlap_share(const LabelQuad& a, const LabelQuad& b);
/// `label` moved by `flow`.
LabelQuad moved(const LabelQuad& label, cv::Point2f flow);

/// Follows labels through an image sequence. One per camera.
class LabelTracker {
 public:
  explicit LabelTracker(TrackerParameters parameters = {});

  /// Takes the labels segmented in the next frame of size `image_size`. With `known_flow`
  /// (pixels per frame, from known camera motion) the flow is not estimated.
  /// @return the tracks alive after this frame, left to right
  const std::vector<Track>& update(const std::vector<LabelQuad>& labels, cv::Size image_size,
                                   std::optional<cv::Point2f> known_flow = std::nullopt);

  const std::vector<Track>& tracks() const { return tracks_; }
  /// The image flow f estimated from the last frame (eq. 8), pixels per frame; v = |f|.
  cv::Point2f flow() const { return flow_; }
  /// Forgets every track; ids keep counting.
  void reset();

 private:
  TrackerParameters parameters_;
  std::vector<Track> tracks_;
  cv::Point2f flow_{0.0F, 0.0F};
  int next_id_ = 1;
};

}  // namespace librarian::vision

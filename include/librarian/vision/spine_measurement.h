#pragma once
/// @file
/// A book's spine measured in one image: where its left and right sides are, found beside its
/// label. The label is on the spine, so the spine's colour is the colour of the strip of spine
/// just above the label; the sides are where that colour ends (a seam's shadow, a neighbour's
/// spine). The grasp takes the book's width from it, since a library's catalog does not record
/// a book's thickness.

#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "librarian/vision/label_segmentation.h"

namespace librarian::vision {

/// How a spine's sides are looked for.
struct SpineParameters {
  /// The strip of spine compared, in label heights: from `band_gap` to `band_gap +
  /// band_height` above the label's top (below its bottom where the image has no room above).
  /// Range: band_height > 0, band_gap >= 0.
  double band_height = 0.5;
  double band_gap = 0.15;
  /// A column is off the spine when its mean colour is further from the spine's than this
  /// many times the spread of the columns above the label. Range: > 0.
  double contrast = 3.0;
  /// Grey levels (Euclidean in BGR): the least colour difference that counts as off the spine,
  /// whatever the spread. Range: > 0.
  double min_difference = 14.0;
  /// px either side of a column over which its colour is averaged (the spines' grain is
  /// finer). Range: >= 0.
  int smoothing = 2;
  /// px beyond each of the label's sides within which a side is looked for. Range: > 0.
  double reach = 80.0;
};

/// Where a spine's sides are, in pixels along the row of the label's top edge's middle
/// (x right, origin at the top-left pixel's centre). A side not found within the reach, or
/// past the image's edge, is empty (and the `_past_reach` flags tell which it was).
struct SpineSides {
  std::optional<double> left;
  std::optional<double> right;
  double row = 0.0;  ///< y (px) at which left and right are given
  /// A side not found although the strip of spine goes on, within the image, over the whole
  /// reach: the spine is wider than the label by more than the reach.
  bool left_past_reach = false;
  bool right_past_reach = false;
  /// px between the sides, when both are found.
  std::optional<double> width() const;
};

/// Finds the spine's sides beside `label` in an 8-bit BGR or grey image. The sides are taken
/// parallel to the label's own (a leaning book's spine leans with its label).
/// @throws InputError for an empty image, an unsupported type or invalid parameters.
SpineSides measure_spine(const cv::Mat& image, const LabelQuad& label, const SpineParameters& parameters = {});

/// `sides` of the spine of `labels[target]` without a side that lies past another label of
/// the same row (its quad overlapping the target's rows), by more than `tolerance` px: a
/// spine carries no other book's label, so that side is a neighbour's, found through a seam
/// that shows no line (two spines of one colour pressed together). The side is then unknown.
/// A spine seen going on past the reach (px beyond the label's side, as
/// SpineParameters::reach) is not, where another label begins within the reach.
/// @throws InputError for a target index out of range.
SpineSides without_sides_past_labels(SpineSides sides, const std::vector<LabelQuad>& labels, std::size_t target,
                                     double reach, double tolerance = 2.0);

}  // namespace librarian::vision

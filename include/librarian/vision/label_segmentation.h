#pragma once
/// @file
/// Label segmentation (paper 000 section III, paper 001 section 4.2): local thresholds from
/// the lightest row of each vertical interval, labels seeded along those rows, and a shape
/// test that keeps only boundaries with two pairs of parallel sides.
///
/// Works on plain images (`cv::Mat`), so the same code runs on the real camera.

#include <array>
#include <vector>

#include <opencv2/core.hpp>

namespace librarian::vision {

/// The constants of the method; the papers' values are the defaults.
struct SegmentationParameters {
  int intervals = 16;              ///< L: vertical intervals the image is cut into
  double threshold_factor = 0.75;  ///< the local threshold is this times L_k
  /// Intervals whose L_k is below this share of the image's lightest seed no label (their
  /// lightest row crosses spines only).
  double seed_fraction = 0.3;
  /// No interval's threshold uses an L_k below this share of the lightest.
  double floor_fraction = 0.7;
  /// A label's area in pixels must lie in [min_area, max_area_fraction * image area].
  double min_area = 60.0;
  double max_area_fraction = 0.25;
  /// Narrowest label, as width over height (a strip of a label is no label).
  double min_aspect = 0.15;
  /// Radius (pixels) of the closing that fills the text's strokes before boundaries are
  /// traced; 0 turns it off.
  int close_text = 1;
  /// A seeded region that is no label (a label merged with a light spine) is binarised
  /// again at this share of the brightest pixel along its seed row; 0 turns it off.
  double refine_factor = 0.85;
  /// A region with a column darker than this (share of its pixels white before the
  /// closing) away from its sides is two labels on neighbouring spines, split there; 0 turns
  /// it off.
  double split_fraction = 0.2;
  /// A region whose rows span on average at least this times its height may join labels
  /// (the widest the generator prints, 36 by 42 mm, is 0.86; a tilt widens the box, not the
  /// rows' span): it is split where its paper's grey (each column's upper quartile) steps by
  /// step_fraction between two levels flat to flat_fraction (or 2 grey levels), 4 columns
  /// either side, with up to 4 columns of seam between. A narrower region is one label,
  /// whatever steps its paper shows (a shadow's edge).
  double max_label_aspect = 0.9;
  double step_fraction = 0.06;  ///< 0 turns the step split off
  double flat_fraction = 0.02;
  /// A second pass at this share of the threshold finds labels on aged, greyer paper among
  /// what the first left, keeping those as tall as the first pass's labels and at their
  /// height; 0 turns it off.
  double dark_label_factor = 0.75;
  /// In that second binarisation of a colour image, only pixels whose saturation (the
  /// largest minus the smallest of B, G, R, over the largest) is at most this count as
  /// paper: a grey label on a spine as bright as it differs in colour only. 0 turns it off.
  double saturation_limit = 0.2;
  /// A third pass, over the labels' row only, keeps pixels brighter than this times the mean
  /// of a window about a label tall around them (and grey, in colour images): a label darker
  /// than the threshold the others set is still brighter than its own spine. 0 turns it off.
  double local_contrast = 1.1;
  /// In that pass, on a coloured spine any grey pixel counts as paper, but for those darker
  /// than this share of the image's lightest L_k (shadow, whose colour is noise).
  double paper_floor = 0.25;
  /// Polygon approximation tolerance, as a fraction of the boundary's perimeter.
  double approximation = 0.04;
  /// Largest angle (degrees) between sides that count as parallel.
  double parallel_tolerance = 12.0;
};

/// A label's boundary: A top-left, B top-right, C bottom-right, D bottom-left, in pixels
/// (x right, y down, origin at the top-left pixel's centre).
struct LabelQuad {
  std::array<cv::Point2f, 4> corners;
  double area = 0.0;
  int interval = 0;  ///< the interval whose lightest row seeded it
};

/// Finds the labels of an 8-bit grey or BGR image, left to right.
/// @throws InputError for an empty image or an unsupported type.
std::vector<LabelQuad> segment_labels(const cv::Mat& image, const SegmentationParameters& parameters = {});

/// A label's width: the mean length of its top and bottom sides AB and DC, pixels.
double label_width(const LabelQuad& label);
/// A label's height: the mean length of its sides AD and BC, pixels.
double label_height(const LabelQuad& label);
/// A label's centre: the mean of its four corners, pixels.
cv::Point2f label_centre(const LabelQuad& label);

/// The same label in an image `factor` times finer over the same field of view (the full
/// read-out of a camera held still, hal::finer_intrinsics): each corner moved as that
/// pixel's centre moves, the area scaled.
/// @throws InputError for a factor below 1
LabelQuad finer_quad(const LabelQuad& label, int factor);

/// Orders four corners as A, B, C, D (top-left first, clockwise on screen).
std::array<cv::Point2f, 4> order_corners(const std::array<cv::Point2f, 4>& corners);

}  // namespace librarian::vision

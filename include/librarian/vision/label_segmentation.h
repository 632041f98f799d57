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

/// The constants of the method; the papers' values are the defaults. Grey levels are those of
/// the 8-bit grey image (0-255); a share is a dimensionless fraction. docs/vision.md ("Why the
/// parameters have their values") gives the evidence behind the values that are not the papers'.
struct SegmentationParameters {
  /// L, the number of vertical intervals (bands of columns of equal width) the image is cut
  /// into, each with its own lightest row LR_k and threshold. At least 1; more than the
  /// image's width count as one interval a column.
  int intervals = 16;
  /// The local threshold of interval k is this times L_k, the mean grey of its lightest row
  /// (the papers' 3/4); a pixel brighter than its column's threshold is paper. In (0, 1].
  double threshold_factor = 0.75;
  /// Intervals whose L_k is below this share of the image's lightest L_k seed no label (their
  /// lightest row crosses spines only). In [0, 1]; 0: every interval seeds.
  double seed_fraction = 0.3;
  /// No interval's threshold uses an L_k below this share of the image's lightest L_k, so
  /// that a label crossing into a dark interval keeps its shape. In [0, 1]; 0: none raised.
  double floor_fraction = 0.7;
  /// Smallest area of a label's boundary, square pixels; at least 0.
  double min_area = 60.0;
  /// Largest area of a label's boundary, as a share of the image's area; in (0, 1].
  double max_area_fraction = 0.25;
  /// Narrowest label, as its width over its height (a strip of a label is no label); at least 0.
  double min_aspect = 0.15;
  /// Radius, pixels, of the square closing that fills the text's strokes before boundaries
  /// are traced; 0 or less turns it off.
  int close_text = 1;
  /// A seeded region that is no label (a label merged with a light spine) is binarised again
  /// at this share of its own brightest pixel, and its parts traced. In (0, 1]; 0 or less
  /// turns it off.
  double refine_factor = 0.85;
  /// A region with a column, away from its sides (a fifth of its width each) and through at
  /// least half its height, whose pixels in the region are less than this share paper before
  /// the closing, in the region's top and bottom eighths too, is two labels on neighbouring
  /// spines, split at the darkest such column. In (0, 1]; 0 or less turns it off.
  double split_fraction = 0.2;
  /// A region whose rows span on average at least this times its height (the rows' span, not
  /// the box's, so that a tilt does not widen it) may join two labels that touch: it is split
  /// where its paper's grey (each column's upper quartile) steps by `step_fraction` between two
  /// levels flat to `flat_fraction` (or 2 grey levels), 4 columns either side, with up to 4
  /// columns of seam between. A narrower region is one label, whatever steps its paper shows
  /// (a shadow's edge). Positive; set it above the widest label's aspect.
  double max_label_aspect = 0.9;
  /// The smallest step between two paper levels that splits a wide region, as a share of the
  /// brighter level. In (0, 1]; 0 or less turns the step split off.
  double step_fraction = 0.06;
  /// A paper level is flat when its columns' grey spans at most this share of its mean (or 2
  /// grey levels, whichever is more). At least 0.
  double flat_fraction = 0.02;
  /// A second pass at this share of the threshold (`threshold_factor` times it) finds labels
  /// on aged, greyer paper among what the first left, seeded along the row through the labels
  /// found, keeping those as tall as those labels and at their height. In (0, 1); 0 or less
  /// turns it off.
  double dark_label_factor = 0.75;
  /// In a colour image, only pixels whose saturation (the largest minus the smallest of B, G,
  /// R, over the largest) is at most this count as paper where a region is binarised again
  /// (`refine_factor`) and in the third pass (`local_contrast`): a grey label on a spine as
  /// bright as it differs in colour only. In [0, 1]; 0 or less turns the test off. Only
  /// 3-channel (BGR) images have the test.
  double saturation_limit = 0.2;
  /// A third pass, over the labels' row only and where no label was found, keeps pixels
  /// brighter than this times the darker of their column's mean grey in a strip above and a
  /// strip below the labels (the spine they stand on): a label darker than the threshold the
  /// others set is still brighter than its own spine. Above 1; 1 or less turns it off.
  double local_contrast = 1.1;
  /// In that pass, on a spine that is mostly not grey, any grey pixel brighter than this share
  /// of the image's lightest L_k counts as paper (darker ones are shadow, whose colour is
  /// noise). In [0, 1].
  double paper_floor = 0.25;
  /// Polygon approximation tolerance, as a share of the boundary's perimeter; positive.
  double approximation = 0.04;
  /// Largest angle, degrees, between two opposite sides of a label that count as parallel;
  /// in [0, 90].
  double parallel_tolerance = 12.0;
};

/// A label's boundary: A top-left, B top-right, C bottom-right, D bottom-left, in pixels
/// (x right, y down, origin at the top-left pixel's centre).
struct LabelQuad {
  std::array<cv::Point2f, 4> corners;  ///< A, B, C, D
  double area = 0.0;                   ///< the area its boundary encloses, square pixels
  int interval = 0;                    ///< the interval whose lightest row seeded it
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

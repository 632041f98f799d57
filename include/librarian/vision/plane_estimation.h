#pragma once
/// @file
/// The book plane from the stereo pair (paper 001 section 4.1): the fundamental matrix from
/// the two projection matrices (eq. 2), SIFT features in the left image matched by SSD along
/// their epipolar lines in the right one, triangulation, and a least-squares plane made
/// robust with RANSAC (the outlier rejection the paper leaves as future work). From the
/// plane, the end-effector displacement that puts the camera parallel to the books.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "librarian/hal/camera_calibration.h"
#include "librarian/vision/label_segmentation.h"

namespace librarian::vision {

/// The constants of the plane estimate.
struct PlaneParameters {
  /// SIFT features kept in the left image, the strongest first; 0 keeps them all.
  int max_features = 600;
  /// r, pixels: the SSD window is (2r+1)^2 pixels. At least 1.
  int ssd_radius = 4;
  /// m: the disparities searched along each epipolar line are those of depths in
  /// [min_depth, max_depth], and triangulated points outside it are dropped. 0 < min < max.
  double min_depth = 0.15;
  double max_depth = 2.0;  ///< m, see `min_depth`
  /// A match is kept when its SSD is below this share of the second-best SSD found more than
  /// two pixels away (a unique match). In (0, 1].
  double uniqueness = 0.8;
  /// Weakest texture a feature may have, as its window's grey-level standard deviation (grey
  /// levels, 0-255); at least 0.
  double min_texture = 6.0;
  /// m: the largest distance from a plane of a RANSAC inlier; positive.
  double inlier_distance = 0.004;
  /// Three-point planes RANSAC draws (a draw that repeats a point is skipped); positive.
  int ransac_iterations = 300;
  /// Fewest inliers a valid estimate has (3 whatever less this says).
  int min_inliers = 12;
  /// rad: the plane sought faces the camera. RANSAC draws only planes whose normal is within
  /// this of the optical axis, and an estimate tilted more is not valid: the books' spines
  /// are looked at from the front, where a board's top or a bookcase's side, seen at a grazing
  /// angle, is not what is sought. In (0, pi/2]; pi/2 accepts any plane.
  double max_tilt = 1.0471975511965976;  // 60 degrees
  std::uint64_t seed = 1;                ///< seed of RANSAC's random samples
  /// Only features inside this part of the left image (pixels; empty: all of it). The row of
  /// labels lies on the spines' plane better than the shelf board and the books' tops do.
  cv::Rect region;
  /// Parts of the left image (convex polygons, pixels) that each lie on a plane parallel to
  /// the one sought but maybe at their own depth: the labels, as books stand a few millimetres
  /// in or out of the row. When at least `min_patches` of them hold `min_patch_points`
  /// inliers, the normal comes from the inliers on them, each taken relative to its patch's
  /// mean, so that the books' depths do not tilt it. Empty: one plane through all inliers.
  std::vector<std::vector<cv::Point2f>> patches;
  /// Fewest inliers on a patch for it to count as one (those of a patch with fewer are taken
  /// as single points); at least 1.
  int min_patch_points = 6;
  /// Fewest patches, each holding `min_patch_points` inliers, the patch fit needs (2 whatever
  /// less this says); with fewer, one plane goes through all inliers.
  int min_patches = 3;
};

/// A plane n . p + c = 0 in the left camera's optical frame (x right, y down, z forward),
/// with n pointing toward the camera, so that c is the camera's distance to it.
struct PlaneEstimate {
  bool valid = false;
  Eigen::Vector3d normal = -Eigen::Vector3d::UnitZ();
  double distance = 0.0;      ///< m, from the left optical centre
  int correspondences = 0;    ///< stereo matches triangulated
  int inliers = 0;            ///< of them, on the plane
  double rms_residual = 0.0;  ///< m, of the inliers
  cv::Rect region;            ///< the part of the left image the features came from (empty: all)
  int patch_points = 0;       ///< inliers on the patches that set the normal (0: all inliers did)
  /// Angle between the optical axis and the plane's normal, radians (0: camera parallel).
  double tilt() const;
};

/// The band of image rows the labels fill, across the image's width, for
/// `PlaneParameters::region`: the labels lie on the spines' plane, where the shelf board
/// below them and the books' tops above do not. Labels stand at about one height (the papers'
/// assumption 5), so a label whose centre is more than one median label height from the
/// median centre row is left out (a false label on a board must not widen the band). The band
/// reaches `margin` median label heights above and below the labels kept. Empty (all of the
/// image) when there are no labels.
cv::Rect label_row_region(const std::vector<LabelQuad>& labels, cv::Size image_size, double margin = 0.25);

/// Eq. 2: F = [p' - P'_3 P_3^-1 p]_x P'_3 P_3^-1, with x'^T F x = 0 for matching pixels.
Eigen::Matrix3d fundamental_from_projections(const Eigen::Matrix<double, 3, 4>& left,
                                             const Eigen::Matrix<double, 3, 4>& right);

/// The projection matrices of the pair, both in the left optical frame.
Eigen::Matrix<double, 3, 4> left_projection(const hal::StereoCalibration& calibration);
Eigen::Matrix<double, 3, 4> right_projection(const hal::StereoCalibration& calibration);

/// Estimates the dominant plane seen by both cameras (8-bit grey or BGR images of the sizes
/// the calibration gives). An invalid estimate says there was too little texture.
/// @throws InputError for empty images or sizes that do not match the calibration
PlaneEstimate estimate_plane(const cv::Mat& left, const cv::Mat& right, const hal::StereoCalibration& calibration,
                             const PlaneParameters& parameters = {});

/// The plane of the labels' row: the left image's labels are segmented, the fit is kept to
/// their `label_row_region` and the labels are its patches (`parameters.region` and
/// `parameters.patches` are replaced). Where no label is found, or
/// the row holds too little texture for a plane, the whole image is fitted instead.
/// @throws InputError as estimate_plane
PlaneEstimate estimate_label_plane(const cv::Mat& left, const cv::Mat& right, const hal::StereoCalibration& calibration,
                                   PlaneParameters parameters = {}, const SegmentationParameters& segmentation = {});

/// The end-effector motion, in the current end-effector frame, that turns the left camera's
/// optical axis along -normal and puts it `working_distance` from the plane, on the point
/// its axis meets now, keeping its x axis as close to the present one as it can. With a
/// `tilt` (rad, in [-pi/3, pi/3]; + looks up), the camera facing the plane square is then
/// turned that much about its x axis and stands `working_distance` back along its new axis
/// from the same point: a shelf the arm cannot face square (below or above its reach) is
/// read from above or below. @throws InputError for an invalid plane, a distance that is
/// not positive, or a tilt out of range
Eigen::Isometry3d alignment_motion(const PlaneEstimate& plane, const hal::StereoCalibration& calibration,
                                   double working_distance, double tilt = 0.0);

/// The depth, m along the left camera's optical axis, of the point seen along `ray` (any
/// length, z > 0) on a plane the camera faces as alignment_motion leaves it: its axis meets
/// the plane `working_distance` ahead, turned `tilt` (rad) about its x from square. None when
/// the ray does not meet the plane ahead.
std::optional<double> aligned_depth(const Eigen::Vector3d& ray, double working_distance, double tilt);

/// The depth, m along the left camera's optical axis, of the plane's point seen at `pixel`;
/// none when the pixel's ray does not meet the plane in front of the camera.
/// @throws InputError for an invalid plane
std::optional<double> plane_depth_at(const PlaneEstimate& plane, const hal::StereoCalibration& calibration,
                                     const Eigen::Vector2d& pixel);

/// The end-effector motion, in the current end-effector frame, that carries the left camera,
/// turned as it is, to `distance` (m, along its optical axis) from the point of the plane seen
/// now at `pixel`, so that the point is then seen at the principal point: a closer look at
/// one label.
/// @throws InputError for an invalid plane, a pixel whose ray misses the plane in front of
/// the camera, or a distance that is not positive
Eigen::Isometry3d closer_look_motion(const PlaneEstimate& plane, const hal::StereoCalibration& calibration,
                                     const Eigen::Vector2d& pixel, double distance);

}  // namespace librarian::vision

#include "librarian/vision/plane_estimation.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <random>
#include <vector>

#include "librarian/common/error.h"

namespace librarian::vision {
namespace {

using Projection = Eigen::Matrix<double, 3, 4>;

Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

cv::Mat grey_of(const cv::Mat& image, const char* which) {
  if (image.empty()) throw InputError(std::string("plane estimation: the ") + which + " image is empty");
  if (image.type() == CV_8UC1) return image;
  if (image.type() != CV_8UC3)
    throw InputError(std::string("plane estimation: the ") + which + " image must be 8-bit grey or BGR");
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

double ssd(const cv::Mat& a, cv::Point pa, const cv::Mat& b, cv::Point pb, int r) {
  double sum = 0.0;
  for (int dy = -r; dy <= r; ++dy) {
    const std::uint8_t* ra = a.ptr<std::uint8_t>(pa.y + dy);
    const std::uint8_t* rb = b.ptr<std::uint8_t>(pb.y + dy);
    for (int dx = -r; dx <= r; ++dx) {
      const double d = static_cast<double>(ra[pa.x + dx]) - rb[pb.x + dx];
      sum += d * d;
    }
  }
  return sum;
}

Eigen::Vector3d triangulate(const Projection& p, const Projection& q, const Eigen::Vector2d& x,
                            const Eigen::Vector2d& y) {
  Eigen::Matrix4d a;
  a.row(0) = x.x() * p.row(2) - p.row(0);
  a.row(1) = x.y() * p.row(2) - p.row(1);
  a.row(2) = y.x() * q.row(2) - q.row(0);
  a.row(3) = y.y() * q.row(2) - q.row(1);
  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(a, Eigen::ComputeFullV);
  const Eigen::Vector4d h = svd.matrixV().col(3);
  return h.head<3>() / h(3);
}

// least squares: the normal is the direction of least spread of the points
bool fit_plane(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& use, Eigen::Vector3d& normal,
               double& offset) {
  if (use.size() < 3) return false;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i : use) centroid += points[static_cast<std::size_t>(i)];
  centroid /= static_cast<double>(use.size());
  Eigen::MatrixXd centred(use.size(), 3);
  for (std::size_t k = 0; k < use.size(); ++k)
    centred.row(static_cast<Eigen::Index>(k)) = (points[static_cast<std::size_t>(use[k])] - centroid).transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeThinV);
  normal = svd.matrixV().col(2).normalized();
  offset = -normal.dot(centroid);
  return true;
}

std::vector<int> inliers_of(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& normal, double offset,
                            double threshold) {
  std::vector<int> inliers;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (std::abs(normal.dot(points[i]) + offset) < threshold) inliers.push_back(static_cast<int>(i));
  }
  return inliers;
}

// A plane whose points lie on patches at their own depths (labels on books that stand a
// little in or out): depth = a x + b y + c + u_k + e, with u_k the patch's offset (variance
// sb2) and e the matching noise (variance se2). Generalised least squares weighs the slopes
// seen within each patch (free of the offsets) against those across patches (which the
// offsets disturb) by the two variances, estimated from the data: with no spread of depths it
// is the plain fit, with a large one only the slopes within the patches count. It is solved
// as ordinary least squares on quasi-demeaned points (each patch's mean taken off in the share
// theta_k = 1 - sqrt(se2 / (se2 + n_k sb2))). Depth along the optical axis is the regressand:
// the books face the camera within some 15 degrees.
struct PatchFit {
  bool valid = false;
  Eigen::Vector3d normal = -Eigen::Vector3d::UnitZ();
  double offset = 0.0;
  double within_rms = 0.0;  // m, the noise about each patch's own plane
  int points = 0;           // on the patches used
};

// the points of `use` on patches that hold at least `min_points` of them, by patch, in the
// patches' order, and the rest (those on smaller patches, then those on none)
struct PatchGroups {
  std::vector<std::vector<int>> groups;
  std::vector<int> singles;
};

PatchGroups group_by_patch(const std::vector<int>& use, const std::vector<int>& patch_of, int min_points) {
  PatchGroups grouped;
  std::map<int, std::vector<int>> members;
  for (std::size_t k = 0; k < use.size(); ++k) {
    if (patch_of[k] >= 0) members[patch_of[k]].push_back(use[k]);
  }
  for (auto& [patch, list] : members) {
    if (static_cast<int>(list.size()) >= min_points) {
      grouped.groups.push_back(std::move(list));
    } else {
      grouped.singles.insert(grouped.singles.end(), list.begin(), list.end());
    }
  }
  for (std::size_t k = 0; k < use.size(); ++k) {
    if (patch_of[k] < 0) grouped.singles.push_back(use[k]);
  }
  return grouped;
}

// one point's row of the quasi-demeaned regression (depth on x, y and the intercept), its
// patch's `mean` taken off in the share `theta`, added to the normal equations
void add_demeaned(const Eigen::Vector3d& point, const Eigen::Vector3d& mean, double theta,
                  Eigen::Matrix3d& normal_matrix, Eigen::Vector3d& right_side) {
  const Eigen::Vector3d row(point.x() - theta * mean.x(), point.y() - theta * mean.y(), 1.0 - theta);
  normal_matrix += row * row.transpose();
  right_side += row * (point.z() - theta * mean.z());
}

// the generalised least-squares plane of the patches (`means`: each group's mean) and the
// singles for the noise and offset variances se2 and sb2; `count` points are on the patches
PatchFit quasi_demeaned_fit(const std::vector<Eigen::Vector3d>& points, const PatchGroups& grouped,
                            const std::vector<Eigen::Vector3d>& means, double se2, double sb2, int count) {
  PatchFit fit;
  const std::vector<std::vector<int>>& groups = grouped.groups;
  Eigen::Matrix3d normal_matrix = Eigen::Matrix3d::Zero();
  Eigen::Vector3d right_side = Eigen::Vector3d::Zero();
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const double theta = 1.0 - std::sqrt(se2 / (se2 + static_cast<double>(groups[g].size()) * sb2));
    for (int i : groups[g])
      add_demeaned(points[static_cast<std::size_t>(i)], means[g], theta, normal_matrix, right_side);
  }
  const double single_theta = 1.0 - std::sqrt(se2 / (se2 + sb2));
  for (int i : grouped.singles) {
    add_demeaned(points[static_cast<std::size_t>(i)], points[static_cast<std::size_t>(i)], single_theta, normal_matrix,
                 right_side);
  }
  if (std::abs(normal_matrix.determinant()) < 1e-30) return fit;
  const Eigen::Vector3d abc = normal_matrix.ldlt().solve(right_side);
  // depth = a x + b y + c  <=>  (a, b, -1) . p + c = 0
  const double scale = Eigen::Vector3d(abc.x(), abc.y(), -1.0).norm();
  fit.valid = true;
  fit.normal = Eigen::Vector3d(abc.x(), abc.y(), -1.0) / scale;
  fit.offset = abc.z() / scale;
  fit.within_rms = std::sqrt(se2) / scale;
  fit.points = count;
  return fit;
}

PatchFit fit_with_patches(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& use,
                          const std::vector<int>& patch_of, int min_points, int min_patches) {
  const PatchGroups grouped = group_by_patch(use, patch_of, min_points);
  const std::vector<std::vector<int>>& groups = grouped.groups;
  if (static_cast<int>(groups.size()) < std::max(2, min_patches)) return {};
  std::vector<Eigen::Vector3d> means;
  for (const std::vector<int>& group : groups) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int i : group) mean += points[static_cast<std::size_t>(i)];
    means.push_back(mean / static_cast<double>(group.size()));
  }
  // within the patches: depth slopes free of the offsets, and the noise
  Eigen::Matrix2d xx = Eigen::Matrix2d::Zero();
  Eigen::Vector2d xz = Eigen::Vector2d::Zero();
  int count = 0;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    for (int i : groups[g]) {
      const Eigen::Vector3d d = points[static_cast<std::size_t>(i)] - means[g];
      xx += d.head<2>() * d.head<2>().transpose();
      xz += d.head<2>() * d.z();
      ++count;
    }
  }
  if (std::abs(xx.determinant()) < 1e-18) return {};
  const Eigen::Vector2d within = xx.ldlt().solve(xz);
  double within_squares = 0.0;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    for (int i : groups[g]) {
      const Eigen::Vector3d d = points[static_cast<std::size_t>(i)] - means[g];
      within_squares += std::pow(d.z() - within.dot(d.head<2>()), 2);
    }
  }
  const int freedom = count - static_cast<int>(groups.size()) - 2;
  if (freedom < 1) return {};
  const double se2 = std::max(within_squares / freedom, 1e-12);
  // across the patches: the spread of their offsets beyond what the noise explains
  std::vector<double> offsets;
  double noise_share = 0.0;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    offsets.push_back(means[g].z() - within.dot(means[g].head<2>()));
    noise_share += se2 / static_cast<double>(groups[g].size());
  }
  double offsets_mean = 0.0, offsets_squares = 0.0;
  for (double o : offsets) offsets_mean += o / static_cast<double>(offsets.size());
  for (double o : offsets) offsets_squares += (o - offsets_mean) * (o - offsets_mean);
  const double patches = static_cast<double>(offsets.size());
  const double sb2 = std::max(0.0, offsets_squares / (patches - 1.0) - noise_share / patches);
  return quasi_demeaned_fit(points, grouped, means, se2, sb2, count);
}

// a feature of the left image and its match along its epipolar line in the right one
struct Match {
  cv::Point left;
  double u;              // the match's column in the right image
  Eigen::Vector3d line;  // the epipolar line it lies on
};

// what matching and triangulation need of the rig
struct StereoGeometry {
  Projection p, q;       // the projection matrices, in the left optical frame
  Eigen::Matrix3d f;     // the fundamental matrix
  double min_disparity;  // pixels: the disparities of [min_depth, max_depth]
  double max_disparity;
};

// the triangulated points within the depths searched, and each one's feature in the left image
struct Correspondences {
  std::vector<Eigen::Vector3d> points;
  std::vector<cv::Point> pixels;
};

// @throws InputError when the (grey) images' sizes are not the calibration's
void check_sizes(const cv::Mat& left, const cv::Mat& right, const hal::StereoCalibration& calibration) {
  if (left.cols != calibration.left.width || left.rows != calibration.left.height ||
      right.cols != calibration.right.width || right.rows != calibration.right.height) {
    throw InputError("plane estimation: the images are " + std::to_string(left.cols) + "x" + std::to_string(left.rows) +
                     " and " + std::to_string(right.cols) + "x" + std::to_string(right.rows) +
                     ", the calibration says " + std::to_string(calibration.left.width) + "x" +
                     std::to_string(calibration.left.height));
  }
}

StereoGeometry stereo_geometry(const hal::StereoCalibration& calibration, const PlaneParameters& parameters) {
  StereoGeometry geometry;
  geometry.p = left_projection(calibration);
  geometry.q = right_projection(calibration);
  geometry.f = fundamental_from_projections(geometry.p, geometry.q);
  const double focal = calibration.left.K(0, 0), baseline = calibration.baseline();
  geometry.min_disparity = focal * baseline / parameters.max_depth;
  geometry.max_disparity = focal * baseline / parameters.min_depth;
  return geometry;
}

// SIFT features in the left image, within `parameters.region` when it is not empty
std::vector<cv::KeyPoint> left_features(const cv::Mat& left, const PlaneParameters& parameters) {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat mask;
  if (parameters.region.area() > 0) {
    mask = cv::Mat::zeros(left.size(), CV_8U);
    mask(parameters.region & cv::Rect(0, 0, left.cols, left.rows)).setTo(255);
  }
  cv::SIFT::create(parameters.max_features)->detect(left, keypoints, mask);
  return keypoints;
}

// a feature's match: the least SSD along its epipolar line in the right image over the
// disparities searched, when textured, unique and found, refined to a sub-pixel column
std::optional<Match> epipolar_match(const cv::KeyPoint& keypoint, const cv::Mat& left, const cv::Mat& right,
                                    const StereoGeometry& geometry, const PlaneParameters& parameters) {
  const int r = parameters.ssd_radius;
  const cv::Point pl(static_cast<int>(std::lround(keypoint.pt.x)), static_cast<int>(std::lround(keypoint.pt.y)));
  if (pl.x < r || pl.y < r || pl.x >= left.cols - r || pl.y >= left.rows - r) return std::nullopt;
  cv::Scalar mean, deviation;
  cv::meanStdDev(left(cv::Rect(pl.x - r, pl.y - r, 2 * r + 1, 2 * r + 1)), mean, deviation);
  if (deviation[0] < parameters.min_texture) return std::nullopt;
  const Eigen::Vector3d line = geometry.f * Eigen::Vector3d(pl.x, pl.y, 1.0);
  if (std::abs(line.y()) < 1e-9) return std::nullopt;  // a vertical epipolar line: not this rig
  const int u_first = std::max(r, static_cast<int>(std::floor(pl.x - geometry.max_disparity)));
  const int u_last = std::min(right.cols - 1 - r, static_cast<int>(std::ceil(pl.x - geometry.min_disparity)));
  std::vector<double> costs;
  std::vector<cv::Point> places;
  for (int u = u_first; u <= u_last; ++u) {
    const int v = static_cast<int>(std::lround(-(line.x() * u + line.z()) / line.y()));
    if (v < r || v >= right.rows - r) continue;
    costs.push_back(ssd(left, pl, right, {u, v}, r));
    places.emplace_back(u, v);
  }
  if (costs.size() < 5) return std::nullopt;
  const std::size_t best = static_cast<std::size_t>(std::min_element(costs.begin(), costs.end()) - costs.begin());
  double second = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < costs.size(); ++k) {
    if (std::abs(places[k].x - places[best].x) > 2) second = std::min(second, costs[k]);
  }
  if (costs[best] >= parameters.uniqueness * second) return std::nullopt;
  // sub-pixel: the parabola through the best cost and its neighbours
  double u_match = places[best].x;
  if (best > 0 && best + 1 < costs.size()) {
    const double a = costs[best - 1], b = costs[best], c = costs[best + 1];
    const double denominator = a - 2 * b + c;
    if (denominator > 0) u_match += 0.5 * (a - c) / denominator;
  }
  return Match{pl, u_match, line};
}

std::vector<Match> epipolar_matches(const std::vector<cv::KeyPoint>& keypoints, const cv::Mat& left,
                                    const cv::Mat& right, const StereoGeometry& geometry,
                                    const PlaneParameters& parameters) {
  std::vector<Match> matches;
  for (const cv::KeyPoint& keypoint : keypoints) {
    if (std::optional<Match> match = epipolar_match(keypoint, left, right, geometry, parameters))
      matches.push_back(*match);
  }
  return matches;
}

Correspondences triangulated(const std::vector<Match>& matches, const StereoGeometry& geometry,
                             const PlaneParameters& parameters) {
  Correspondences found;
  for (const Match& m : matches) {
    const double v_match = -(m.line.x() * m.u + m.line.z()) / m.line.y();
    const Eigen::Vector3d point = triangulate(geometry.p, geometry.q, {m.left.x, m.left.y}, {m.u, v_match});
    if (point.z() >= parameters.min_depth && point.z() <= parameters.max_depth) {
      found.points.push_back(point);
      found.pixels.push_back(m.left);
    }
  }
  return found;
}

// RANSAC over three-point planes: the largest set of inliers one of them has
std::vector<int> ransac_inliers(const std::vector<Eigen::Vector3d>& points, const PlaneParameters& parameters) {
  std::mt19937_64 random(parameters.seed);
  std::uniform_int_distribution<std::size_t> pick(0, points.size() - 1);
  std::vector<int> best_inliers;
  for (int iteration = 0; iteration < parameters.ransac_iterations; ++iteration) {
    const std::size_t a = pick(random), b = pick(random), c = pick(random);
    if (a == b || b == c || a == c) continue;
    const Eigen::Vector3d normal = (points[b] - points[a]).cross(points[c] - points[a]);
    if (normal.norm() < 1e-12) continue;
    const Eigen::Vector3d unit = normal.normalized();
    if (std::abs(unit.z()) < std::cos(parameters.max_tilt)) continue;  // not facing the camera
    std::vector<int> inliers = inliers_of(points, unit, -unit.dot(points[a]), parameters.inlier_distance);
    if (inliers.size() > best_inliers.size()) best_inliers = std::move(inliers);
  }
  return best_inliers;
}

// the labels stand at their books' depths, a few millimetres in or out of the row: the plane
// of the inliers fitted as a mixed model in which each patch the inliers fall on has its own
// offset (invalid where too few patches hold enough of them)
PatchFit patch_plane(const Correspondences& found, const std::vector<int>& inliers, const PlaneParameters& parameters) {
  std::vector<int> patch_of;
  for (int i : inliers) {
    const cv::Point2f pixel(static_cast<float>(found.pixels[static_cast<std::size_t>(i)].x),
                            static_cast<float>(found.pixels[static_cast<std::size_t>(i)].y));
    int patch = -1;
    for (std::size_t k = 0; k < parameters.patches.size() && patch < 0; ++k) {
      if (cv::pointPolygonTest(parameters.patches[k], pixel, false) > 0) patch = static_cast<int>(k);
    }
    patch_of.push_back(patch);
  }
  return fit_with_patches(found.points, inliers, patch_of, parameters.min_patch_points, parameters.min_patches);
}

// the estimate of the plane n . p + offset = 0 through `inliers`, n turned toward the camera
// (the camera's side has n . p + c > 0); its residual the patch fit's where there is one
PlaneEstimate valid_estimate(Eigen::Vector3d normal, double offset, const std::vector<Eigen::Vector3d>& points,
                             const std::vector<int>& inliers, const PatchFit& patch_fit,
                             const PlaneParameters& parameters) {
  if (offset < 0.0) {
    normal = -normal;
    offset = -offset;
  }
  double squares = 0.0;
  for (int i : inliers) squares += std::pow(normal.dot(points[static_cast<std::size_t>(i)]) + offset, 2);
  PlaneEstimate estimate;
  estimate.correspondences = static_cast<int>(points.size());
  estimate.valid = true;
  estimate.region = parameters.region;
  estimate.normal = normal;
  estimate.distance = offset;
  estimate.inliers = static_cast<int>(inliers.size());
  estimate.rms_residual =
      patch_fit.valid ? patch_fit.within_rms : std::sqrt(squares / static_cast<double>(inliers.size()));
  estimate.patch_points = patch_fit.points;
  return estimate;
}

}  // namespace

cv::Rect label_row_region(const std::vector<LabelQuad>& labels, cv::Size image_size, double margin) {
  if (labels.empty() || image_size.width <= 0 || image_size.height <= 0) return {};
  std::vector<double> centres, heights;
  for (const LabelQuad& label : labels) {
    centres.push_back(label_centre(label).y);
    heights.push_back(label_height(label));
  }
  const auto median = [](std::vector<double> values) {
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2), values.end());
    return values[values.size() / 2];
  };
  const double row = median(centres), height = median(heights);
  double top = std::numeric_limits<double>::infinity(), bottom = -top;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (std::abs(centres[i] - row) > height) continue;
    for (const cv::Point2f& c : labels[i].corners) {
      top = std::min(top, static_cast<double>(c.y));
      bottom = std::max(bottom, static_cast<double>(c.y));
    }
  }
  const int y0 = std::clamp(static_cast<int>(std::floor(top - margin * height)), 0, image_size.height - 1);
  const int y1 = std::clamp(static_cast<int>(std::ceil(bottom + margin * height)), y0 + 1, image_size.height);
  return {0, y0, image_size.width, y1 - y0};
}

double PlaneEstimate::tilt() const { return std::acos(std::clamp(-normal.z(), -1.0, 1.0)); }

Eigen::Matrix3d fundamental_from_projections(const Projection& left, const Projection& right) {
  const Eigen::Matrix3d p3 = left.leftCols<3>(), q3 = right.leftCols<3>();
  const Eigen::Vector3d p = left.col(3), q = right.col(3);
  const Eigen::Matrix3d q_p_inverse = q3 * p3.inverse();
  return cross_matrix(q - q_p_inverse * p) * q_p_inverse;
}

Projection left_projection(const hal::StereoCalibration& calibration) {
  Projection p = Projection::Zero();
  p.leftCols<3>() = calibration.left.K;
  return p;
}

Projection right_projection(const hal::StereoCalibration& calibration) {
  const Eigen::Isometry3d right_T_left = calibration.ee_T_right.inverse() * calibration.ee_T_left;
  Projection rt;
  rt.leftCols<3>() = right_T_left.linear();
  rt.col(3) = right_T_left.translation();
  return calibration.right.K * rt;
}

PlaneEstimate estimate_plane(const cv::Mat& left_image, const cv::Mat& right_image,
                             const hal::StereoCalibration& calibration, const PlaneParameters& parameters) {
  const cv::Mat left = grey_of(left_image, "left"), right = grey_of(right_image, "right");
  check_sizes(left, right, calibration);
  if (!(parameters.max_tilt > 0.0 && parameters.max_tilt <= 0.5 * M_PI))
    throw InputError("plane estimation: max_tilt must be in (0, pi/2] rad");
  const StereoGeometry geometry = stereo_geometry(calibration, parameters);
  const std::vector<Match> matches =
      epipolar_matches(left_features(left, parameters), left, right, geometry, parameters);
  const Correspondences found = triangulated(matches, geometry, parameters);
  PlaneEstimate estimate;
  estimate.correspondences = static_cast<int>(found.points.size());
  if (found.points.size() < 3) return estimate;
  // RANSAC over three-point planes, then least squares on the inliers, twice
  std::vector<int> inliers = ransac_inliers(found.points, parameters);
  Eigen::Vector3d normal;
  double offset = 0.0;
  for (int refit = 0; refit < 2; ++refit) {
    if (!fit_plane(found.points, inliers, normal, offset)) return estimate;
    inliers = inliers_of(found.points, normal, offset, parameters.inlier_distance);
  }
  estimate.inliers = static_cast<int>(inliers.size());
  if (static_cast<int>(inliers.size()) < parameters.min_inliers) return estimate;
  // with patches, the mixed model's plane where it can be fitted
  const PatchFit patch_fit = parameters.patches.empty() ? PatchFit{} : patch_plane(found, inliers, parameters);
  if (patch_fit.valid) {
    normal = patch_fit.normal;
    offset = patch_fit.offset;
  }
  if (std::abs(normal.z()) < std::cos(parameters.max_tilt)) return estimate;  // not facing the camera
  return valid_estimate(normal, offset, found.points, inliers, patch_fit, parameters);
}

PlaneEstimate estimate_label_plane(const cv::Mat& left, const cv::Mat& right, const hal::StereoCalibration& calibration,
                                   PlaneParameters parameters, const SegmentationParameters& segmentation) {
  // the images are checked before the segmentation sees them, so a bad pair reads as the
  // plane estimate's error
  grey_of(left, "left");
  grey_of(right, "right");
  const std::vector<LabelQuad> labels = segment_labels(left, segmentation);
  parameters.region = label_row_region(labels, left.size());
  parameters.patches.clear();
  for (const LabelQuad& label : labels) parameters.patches.emplace_back(label.corners.begin(), label.corners.end());
  if (parameters.region.area() > 0) {
    PlaneEstimate estimate = estimate_plane(left, right, calibration, parameters);
    if (estimate.valid) return estimate;
  }
  parameters.region = {};
  parameters.patches.clear();
  return estimate_plane(left, right, calibration, parameters);
}

Eigen::Isometry3d alignment_motion(const PlaneEstimate& plane, const hal::StereoCalibration& calibration,
                                   double working_distance, double tilt) {
  if (!plane.valid) throw InputError("camera alignment: the plane estimate is not valid");
  if (!(working_distance > 0.0)) throw InputError("camera alignment: the working distance must be positive");
  if (!(std::abs(tilt) <= M_PI / 3.0 + 1e-9)) throw InputError("camera alignment: the tilt must be in [-pi/3, pi/3]");
  const Eigen::Vector3d n = plane.normal.normalized();
  if (n.z() > -1e-3) throw InputError("camera alignment: the plane is seen edge-on or from behind");
  // where the optical axis meets the plane now, and the camera's new axes there
  const Eigen::Vector3d hit = (-plane.distance / n.z()) * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d z = -n;
  const Eigen::Vector3d x = (Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX().dot(z) * z).normalized();
  Eigen::Isometry3d left_T_new = Eigen::Isometry3d::Identity();
  left_T_new.linear().col(0) = x;
  left_T_new.linear().col(1) = z.cross(x);
  left_T_new.linear().col(2) = z;
  // turned about its own x (+ looks up: the axis toward -y), back from the same point
  left_T_new.linear() = left_T_new.linear() * Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()).toRotationMatrix();
  left_T_new.translation() = hit - working_distance * left_T_new.linear().col(2);
  return calibration.ee_T_left * left_T_new * calibration.ee_T_left.inverse();
}

std::optional<double> aligned_depth(const Eigen::Vector3d& ray, double working_distance, double tilt) {
  // the plane's normal into it, in the turned camera's frame: (0, sin tilt, cos tilt); the
  // axis meets it at (0, 0, working_distance)
  if (!(ray.z() > 0.0)) return std::nullopt;
  if (tilt == 0.0) return working_distance;  // square: the plane is at that depth everywhere
  const double along = std::sin(tilt) * ray.y() + std::cos(tilt) * ray.z();
  if (!(along > 1e-9)) return std::nullopt;
  const double t = working_distance * std::cos(tilt) / along;  // the ray's multiple
  return t * ray.z();
}

std::optional<double> plane_depth_at(const PlaneEstimate& plane, const hal::StereoCalibration& calibration,
                                     const Eigen::Vector2d& pixel) {
  if (!plane.valid) throw InputError("plane depth: the plane estimate is not valid");
  // the pixel's ray (z = 1) meets the plane n.x + d = 0 at x = t ray, t = -d / n.ray
  const Eigen::Vector3d ray = calibration.left.K.inverse() * Eigen::Vector3d(pixel.x(), pixel.y(), 1.0);
  const double along = plane.normal.dot(ray);
  const double t = std::abs(along) > 1e-9 ? -plane.distance / along : -1.0;
  if (!(t > 0.0)) return std::nullopt;
  return t;
}

Eigen::Isometry3d closer_look_motion(const PlaneEstimate& plane, const hal::StereoCalibration& calibration,
                                     const Eigen::Vector2d& pixel, double distance) {
  if (!plane.valid) throw InputError("closer look: the plane estimate is not valid");
  if (!(distance > 0.0)) throw InputError("closer look: the distance must be positive");
  const std::optional<double> depth = plane_depth_at(plane, calibration, pixel);
  if (!depth) throw InputError("closer look: the pixel's ray does not meet the plane in front of the camera");
  const Eigen::Vector3d ray = calibration.left.K.inverse() * Eigen::Vector3d(pixel.x(), pixel.y(), 1.0);
  Eigen::Isometry3d left_T_new = Eigen::Isometry3d::Identity();
  left_T_new.translation() = *depth * ray - distance * Eigen::Vector3d::UnitZ();
  return calibration.ee_T_left * left_T_new * calibration.ee_T_left.inverse();
}

}  // namespace librarian::vision

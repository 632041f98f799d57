#include "librarian/vision/plane_estimation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "librarian/common/error.h"
#include "librarian/common/units.h"

namespace librarian::vision {
namespace {

constexpr double kRadiansPerDegree = units::kRadiansPerDegree;

hal::StereoCalibration calibration() {
  hal::StereoCalibration c;
  for (hal::CameraIntrinsics* camera : {&c.left, &c.right}) {
    camera->width = 640;
    camera->height = 240;
    camera->K << 555.0, 0.0, 319.5, 0.0, 555.0, 119.5, 0.0, 0.0, 1.0;
  }
  c.end_effector_frame = "tcp";
  // the end effector 10 cm behind the left camera, the right camera 90 mm to its right
  c.ee_T_left = Eigen::Translation3d(0.0, -0.05, 0.10) * Eigen::Isometry3d::Identity();
  c.ee_T_right = Eigen::Translation3d(0.09, -0.05, 0.10) * Eigen::Isometry3d::Identity();
  return c;
}

// what a camera at `left_T_camera` (in the left frame) sees of a textured plane n.p + d = 0
cv::Mat view_of_plane(const hal::CameraIntrinsics& camera, const Eigen::Isometry3d& left_T_camera,
                      const Eigen::Vector3d& n, double d, const cv::Mat& texture) {
  // plane coordinates: two axes in the plane, 0.5 mm per texture pixel
  const Eigen::Vector3d u_axis = n.cross(Eigen::Vector3d::UnitY()).normalized(), v_axis = n.cross(u_axis).normalized();
  const Eigen::Vector3d origin = -d * n;
  cv::Mat map_x(camera.height, camera.width, CV_32F), map_y(camera.height, camera.width, CV_32F);
  const Eigen::Matrix3d k_inverse = camera.K.inverse();
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d ray = left_T_camera.linear() * (k_inverse * Eigen::Vector3d(u, v, 1.0));
      const Eigen::Vector3d o = left_T_camera.translation();
      const double t = -(n.dot(o) + d) / n.dot(ray);
      const Eigen::Vector3d p = o + t * ray - origin;
      map_x.at<float>(v, u) = static_cast<float>(p.dot(u_axis) / 0.0005 + texture.cols / 2.0);
      map_y.at<float>(v, u) = static_cast<float>(p.dot(v_axis) / 0.0005 + texture.rows / 2.0);
    }
  }
  cv::Mat image;
  cv::remap(texture, image, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return image;
}

cv::Mat texture() {
  cv::Mat noise(1200, 1200, CV_8U);
  cv::RNG random(7);
  random.fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(noise, noise, {0, 0}, 2.0);
  cv::normalize(noise, noise, 0, 255, cv::NORM_MINMAX);
  return noise;
}

TEST(PlaneEstimationTest, TheFundamentalMatrixOfEquationTwoHoldsForProjectedPoints) {
  const hal::StereoCalibration c = calibration();
  const Eigen::Matrix<double, 3, 4> p = left_projection(c), q = right_projection(c);
  const Eigen::Matrix3d f = fundamental_from_projections(p, q);
  for (const Eigen::Vector3d& point :
       {Eigen::Vector3d(0.1, 0.05, 0.5), Eigen::Vector3d(-0.2, 0.1, 1.3), Eigen::Vector3d(0.0, -0.1, 0.3)}) {
    const Eigen::Vector3d x = p * point.homogeneous(), y = q * point.homogeneous();
    EXPECT_NEAR((y / y.z()).dot(f * (x / x.z())) / f.norm(), 0.0, 1e-9);
  }
  // parallel cameras: the epipolar lines are the image rows
  const Eigen::Vector3d line = f * Eigen::Vector3d(100, 80, 1);
  EXPECT_NEAR(-(line.x() * 250 + line.z()) / line.y(), 80.0, 1e-6);
}

TEST(PlaneEstimationTest, AKnownTiltedPlaneIsFoundWithinADegreeAndTheAlignmentFacesIt) {
  const hal::StereoCalibration c = calibration();
  const cv::Mat art = texture();
  for (double tilt : {0.0, 8.0, -6.0}) {
    // n toward the camera, turned about the vertical axis, 0.42 m away
    const Eigen::Vector3d n =
        Eigen::AngleAxisd(tilt * kRadiansPerDegree, Eigen::Vector3d::UnitY()) * -Eigen::Vector3d::UnitZ();
    const double d = 0.42;
    const Eigen::Isometry3d left_T_right = c.ee_T_left.inverse() * c.ee_T_right;
    const cv::Mat left = view_of_plane(c.left, Eigen::Isometry3d::Identity(), n, d, art);
    const cv::Mat right = view_of_plane(c.right, left_T_right, n, d, art);
    const PlaneEstimate plane = estimate_plane(left, right, c);
    ASSERT_TRUE(plane.valid) << "tilt " << tilt;
    EXPECT_LT(std::acos(std::min(1.0, plane.normal.dot(n))), 1.0 * kRadiansPerDegree) << "tilt " << tilt;
    EXPECT_NEAR(plane.distance, d, 0.005);
    EXPECT_NEAR(plane.tilt(), std::abs(tilt) * kRadiansPerDegree, 1.0 * kRadiansPerDegree);
    EXPECT_GT(plane.inliers, 50);
    // after the motion, the left camera looks along -n from 0.30 m
    const Eigen::Isometry3d motion = alignment_motion(plane, c, 0.30);
    const Eigen::Isometry3d left_T_new = c.ee_T_left.inverse() * motion * c.ee_T_left;
    EXPECT_LT(std::acos(std::min(1.0, left_T_new.linear().col(2).dot(-n))), 1.0 * kRadiansPerDegree);
    EXPECT_NEAR(n.dot(left_T_new.translation()) + d, 0.30, 0.005);
  }
}

TEST(PlaneEstimationTest, ATiltedAlignmentLooksAtTheSamePointFromAboveOrBelow) {
  hal::StereoCalibration c = calibration();
  c.ee_T_left = c.ee_T_left * Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1.0, 0.4).normalized());
  PlaneEstimate plane;
  plane.valid = true;
  plane.normal = Eigen::AngleAxisd(8.0 * kRadiansPerDegree, Eigen::Vector3d::UnitX()) * -Eigen::Vector3d::UnitZ();
  plane.distance = 0.40;
  const Eigen::Vector3d n = plane.normal;
  const Eigen::Vector3d hit = (-plane.distance / n.z()) * Eigen::Vector3d::UnitZ();  // on the axis now
  const Eigen::Isometry3d square = c.ee_T_left.inverse() * alignment_motion(plane, c, 0.30) * c.ee_T_left;
  for (const double degrees : {-15.0, 30.0}) {
    const double tilt = degrees * kRadiansPerDegree;
    const Eigen::Isometry3d left_T_new = c.ee_T_left.inverse() * alignment_motion(plane, c, 0.30, tilt) * c.ee_T_left;
    const Eigen::Vector3d axis = left_T_new.linear().col(2);
    // the same point 0.30 m ahead, the axis turned `tilt` from square about the square view's x
    EXPECT_LT((left_T_new.translation() + 0.30 * axis - hit).norm(), 1e-12) << degrees;
    EXPECT_NEAR(std::acos(axis.dot(-n)), std::abs(tilt), 1e-9) << degrees;
    EXPECT_NEAR(left_T_new.linear().col(0).dot(square.linear().col(0)), 1.0, 1e-12) << degrees;
    // + looks up: the axis toward the square view's -y
    EXPECT_GT(-axis.dot(square.linear().col(1)) * tilt, 0.0) << degrees;
    // a pixel's depth on the plane, as the turned view sees it
    const Eigen::Vector3d ray = c.left.K.inverse() * Eigen::Vector3d(500.0, 40.0, 1.0);
    const Eigen::Vector3d world_ray = left_T_new.linear() * ray;
    const double t = n.dot(hit - left_T_new.translation()) / n.dot(world_ray);
    ASSERT_TRUE(aligned_depth(ray, 0.30, tilt)) << degrees;
    EXPECT_NEAR(*aligned_depth(ray, 0.30, tilt), t * ray.z(), 1e-12) << degrees;
  }
  EXPECT_DOUBLE_EQ(*aligned_depth(Eigen::Vector3d(0.1, 0.2, 1.0), 0.3, 0.0), 0.3);
  EXPECT_FALSE(aligned_depth(Eigen::Vector3d(0.0, -1.0, 0.01), 0.3, 1.0));  // away from the plane
  EXPECT_THROW(alignment_motion(plane, c, 0.30, 1.2), InputError);
}

TEST(PlaneEstimationTest, ACloserLookPutsTheCameraInFrontOfThePixelsPoint) {
  // the camera turned on the end effector, so that the motion must be conjugated to be right
  hal::StereoCalibration c = calibration();
  c.ee_T_left = c.ee_T_left * Eigen::AngleAxisd(0.4, Eigen::Vector3d(1.0, 2.0, 0.5).normalized());
  for (double tilt : {0.0, 10.0}) {
    PlaneEstimate plane;
    plane.valid = true;
    plane.normal = Eigen::AngleAxisd(tilt * kRadiansPerDegree, Eigen::Vector3d::UnitY()) * -Eigen::Vector3d::UnitZ();
    plane.distance = 0.30;
    const Eigen::Vector2d pixel(419.5, 80.0);
    const Eigen::Vector3d ray = c.left.K.inverse() * Eigen::Vector3d(pixel.x(), pixel.y(), 1.0);
    const Eigen::Vector3d point = (-plane.distance / plane.normal.dot(ray)) * ray;
    ASSERT_TRUE(plane_depth_at(plane, c, pixel)) << "tilt " << tilt;
    EXPECT_NEAR(*plane_depth_at(plane, c, pixel), point.z(), 1e-12) << "tilt " << tilt;
    // the end effector moved by the motion carries the camera to left_T_new
    const Eigen::Isometry3d motion = closer_look_motion(plane, c, pixel, 0.18);
    const Eigen::Isometry3d left_T_new = c.ee_T_left.inverse() * motion * c.ee_T_left;
    EXPECT_FALSE(motion.isApprox(left_T_new, 1e-3))
        << "tilt " << tilt << ": the test's turn does not show the conjugation";
    // turned as before, 0.18 m straight behind the point: it is seen at the principal point
    EXPECT_TRUE(left_T_new.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-12)) << "tilt " << tilt;
    const Eigen::Vector3d seen = left_T_new.inverse() * point;
    EXPECT_NEAR(seen.x(), 0.0, 1e-12) << "tilt " << tilt;
    EXPECT_NEAR(seen.y(), 0.0, 1e-12) << "tilt " << tilt;
    EXPECT_NEAR(seen.z(), 0.18, 1e-12) << "tilt " << tilt;
  }
}

TEST(PlaneEstimationTest, ACloserLookNeedsAPlaneInFrontAndAPositiveDistance) {
  const hal::StereoCalibration c = calibration();
  PlaneEstimate plane;
  plane.distance = 0.30;
  EXPECT_THROW(closer_look_motion(plane, c, {320.0, 120.0}, 0.2), InputError);  // not valid
  plane.valid = true;
  EXPECT_THROW(closer_look_motion(plane, c, {320.0, 120.0}, 0.0), InputError);
  plane.distance = -0.30;  // behind the camera
  EXPECT_FALSE(plane_depth_at(plane, c, {320.0, 120.0}));
  EXPECT_THROW(closer_look_motion(plane, c, {320.0, 120.0}, 0.2), InputError);
  plane.distance = 0.30;
  plane.normal = Eigen::Vector3d::UnitX();  // seen edge-on: the centre ray runs along it
  EXPECT_THROW(closer_look_motion(plane, c, {319.5, 119.5}, 0.2), InputError);
}

LabelQuad box(float x, float y, float width, float height) {
  return LabelQuad{
      {cv::Point2f(x, y), cv::Point2f(x + width, y), cv::Point2f(x + width, y + height), cv::Point2f(x, y + height)},
      width * height,
      0};
}

TEST(PlaneEstimationTest, TheLabelRowIsTheLabelsBandWithoutAStrayLabel) {
  // three labels 60 px tall from row 80 (one 4 px lower), and a stray one on a board below
  const std::vector<LabelQuad> labels = {box(100, 80, 40, 60), box(200, 84, 40, 60), box(300, 80, 40, 60),
                                         box(400, 190, 40, 40)};
  const cv::Rect row = label_row_region(labels, {640, 240});
  EXPECT_EQ(row.x, 0);
  EXPECT_EQ(row.width, 640);
  EXPECT_EQ(row.y, 65);                // 80 - 0.25 * 60
  EXPECT_EQ(row.y + row.height, 159);  // 144 + 0.25 * 60
  // the band stays inside the image
  const cv::Rect edge = label_row_region({box(10, 2, 40, 60), box(60, 4, 40, 60)}, {640, 240});
  EXPECT_EQ(edge.y, 0);
  EXPECT_EQ(edge.y + edge.height, 79);
  EXPECT_EQ(label_row_region({}, {640, 240}).area(), 0);
}

// the books' plane in rows [top, bottom) of both views and a board, another plane, in the rest
struct TwoPlaneScene {
  Eigen::Vector3d books =
      Eigen::AngleAxisd(8.0 * kRadiansPerDegree, Eigen::Vector3d::UnitY()) * -Eigen::Vector3d::UnitZ();
  Eigen::Vector3d board =
      Eigen::AngleAxisd(25.0 * kRadiansPerDegree, Eigen::Vector3d::UnitX()) * -Eigen::Vector3d::UnitZ();
  cv::Mat left, right;
  TwoPlaneScene(const hal::StereoCalibration& c, const cv::Mat& books_art, const cv::Mat& board_art, int top,
                int bottom) {
    const Eigen::Isometry3d left_T_right = c.ee_T_left.inverse() * c.ee_T_right;
    left = view_of_plane(c.left, Eigen::Isometry3d::Identity(), board, 0.40, board_art);
    right = view_of_plane(c.right, left_T_right, board, 0.40, board_art);
    if (bottom <= top) return;
    view_of_plane(c.left, Eigen::Isometry3d::Identity(), books, 0.42, books_art)
        .rowRange(top, bottom)
        .copyTo(left.rowRange(top, bottom));
    view_of_plane(c.right, left_T_right, books, 0.42, books_art)
        .rowRange(top, bottom)
        .copyTo(right.rowRange(top, bottom));
  }
  double books_error(const PlaneEstimate& plane) const {
    return std::acos(std::min(1.0, plane.normal.dot(books))) / kRadiansPerDegree;
  }
};

TEST(PlaneEstimationTest, TheLabelRowAloneGivesTheBooksPlaneWhereTheBoardIsLarger) {
  const hal::StereoCalibration c = calibration();
  const cv::Mat art = texture();
  const TwoPlaneScene scene(c, art, art, 80, 160);
  // the whole image: the board, twice the rows, wins
  const PlaneEstimate whole = estimate_plane(scene.left, scene.right, c);
  ASSERT_TRUE(whole.valid);
  EXPECT_GT(scene.books_error(whole), 5.0);
  PlaneParameters row;
  row.region = cv::Rect(0, 84, 640, 72);
  const PlaneEstimate books = estimate_plane(scene.left, scene.right, c, row);
  ASSERT_TRUE(books.valid);
  EXPECT_LT(scene.books_error(books), 1.0);
  EXPECT_EQ(books.region, row.region);
}

TEST(PlaneEstimationTest, BooksAtTheirOwnDepthsDoNotTiltTheNormalWhenTheLabelsArePatches) {
  // eight books side by side, parallel, each 2 mm further than its left neighbour: a plane
  // through all of them turns by about 2 degrees; with each label a patch, the normal stays
  // within the target
  const hal::StereoCalibration c = calibration();
  const cv::Mat art = texture();
  const Eigen::Vector3d n = Eigen::AngleAxisd(4.0 * kRadiansPerDegree, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(5.0 * kRadiansPerDegree, Eigen::Vector3d::UnitX()) *
                            -Eigen::Vector3d::UnitZ();
  const Eigen::Isometry3d left_T_right = c.ee_T_left.inverse() * c.ee_T_right;
  // book k spans x in [-0.24 + 0.06 k, -0.18 + 0.06 k) m of the left frame at 0.42 + 0.002 k m
  const auto depth_of = [](int book) { return 0.42 + 0.002 * book; };
  const auto book_at = [&](const Eigen::Vector3d& o, const Eigen::Vector3d& ray) {
    for (int book = 0; book < 8; ++book) {
      const double t = -(n.dot(o) + depth_of(book)) / n.dot(ray);
      const double x = (o + t * ray).x();
      if (x >= -0.24 + 0.06 * book && x < -0.18 + 0.06 * book) return book;
    }
    return -1;
  };
  const auto view = [&](const hal::CameraIntrinsics& camera, const Eigen::Isometry3d& pose) {
    std::vector<cv::Mat> planes;
    for (int book = 0; book < 8; ++book) planes.push_back(view_of_plane(camera, pose, n, depth_of(book), art));
    cv::Mat image(camera.height, camera.width, CV_8U, cv::Scalar(0));
    const Eigen::Matrix3d k_inverse = camera.K.inverse();
    for (int v = 0; v < image.rows; ++v) {
      for (int u = 0; u < image.cols; ++u) {
        const int book = book_at(pose.translation(), pose.linear() * (k_inverse * Eigen::Vector3d(u, v, 1.0)));
        if (book >= 0) image.at<uchar>(v, u) = planes[static_cast<std::size_t>(book)].at<uchar>(v, u);
      }
    }
    return image;
  };
  const cv::Mat left = view(c.left, Eigen::Isometry3d::Identity()), right = view(c.right, left_T_right);
  PlaneParameters parameters;
  for (int book = 0; book < 8; ++book) {
    // the label: the middle of the book's face in the left image
    const double t = depth_of(book);  // near enough for a patch well inside the book
    const double x0 = 555.0 * (-0.24 + 0.06 * book + 0.012) / t + 319.5,
                 x1 = 555.0 * (-0.18 + 0.06 * book - 0.012) / t + 319.5;
    parameters.patches.push_back({{static_cast<float>(x0), 60.0F},
                                  {static_cast<float>(x1), 60.0F},
                                  {static_cast<float>(x1), 180.0F},
                                  {static_cast<float>(x0), 180.0F}});
  }
  const auto error = [&](const PlaneEstimate& plane) {
    return std::acos(std::min(1.0, plane.normal.dot(n))) / kRadiansPerDegree;
  };
  PlaneParameters one_plane = parameters;
  one_plane.patches.clear();
  one_plane.inlier_distance = 0.02;  // every book an inlier, as books a few mm apart are
  parameters.inlier_distance = 0.02;
  const PlaneEstimate plain = estimate_plane(left, right, c, one_plane);
  ASSERT_TRUE(plain.valid);
  EXPECT_GT(error(plain), 1.5);
  EXPECT_EQ(plain.patch_points, 0);
  const PlaneEstimate patched = estimate_plane(left, right, c, parameters);
  ASSERT_TRUE(patched.valid);
  EXPECT_LT(error(patched), 1.0);
  EXPECT_GT(patched.patch_points, 50);
  EXPECT_LT(patched.rms_residual, 0.001);  // about each book's own plane
}

TEST(PlaneEstimationTest, TheLabelPlaneFindsItsRowFromTheSegmentedLabels) {
  const hal::StereoCalibration c = calibration();
  // dark textured spines with white labels along the texture's middle row (it faces the
  // image's centre), each with dark marks for the stereo matches; the board, in more rows, is
  // textured more strongly
  cv::Mat dark = texture() * 0.5;
  cv::Mat books = dark.clone();
  cv::RNG random(3);
  for (int x = 120; x + 50 < books.cols - 120; x += 70) {
    const cv::Rect paper(x, 600 - 35, 50, 70);
    books(paper).setTo(235);
    for (int mark = 0; mark < 6; ++mark) {
      const cv::Point p(x + 6 + random.uniform(0, 34), 600 - 29 + random.uniform(0, 54));
      cv::rectangle(books, p, p + cv::Point(random.uniform(2, 6), random.uniform(2, 6)), cv::Scalar(30), cv::FILLED);
    }
  }
  const TwoPlaneScene scene(c, books, texture(), 88, 152);
  const PlaneEstimate whole = estimate_plane(scene.left, scene.right, c);
  ASSERT_TRUE(whole.valid);
  EXPECT_GT(scene.books_error(whole), 5.0);
  const PlaneEstimate plane = estimate_label_plane(scene.left, scene.right, c);
  ASSERT_TRUE(plane.valid);
  EXPECT_LT(scene.books_error(plane), 1.0);
  EXPECT_GE(plane.region.y, 80);
  EXPECT_LE(plane.region.y + plane.region.height, 160);
  // no labels (the board alone): the whole image is fitted
  const TwoPlaneScene board(c, dark, dark, 0, 0);
  const PlaneEstimate fallback = estimate_label_plane(board.left, board.right, c);
  ASSERT_TRUE(fallback.valid);
  EXPECT_EQ(fallback.region.area(), 0);
  EXPECT_LT(std::acos(std::min(1.0, fallback.normal.dot(board.board))) / kRadiansPerDegree, 1.0);
}

// a board's top seen at a grazing angle, 70 degrees from the optical axis: a plane, but not
// the books' spines, which face the camera
TEST(PlaneEstimationTest, APlaneSeenAtAGrazingAngleIsNotTheBooks) {
  const hal::StereoCalibration c = calibration();
  const Eigen::Vector3d n =
      Eigen::AngleAxisd(70.0 * kRadiansPerDegree, Eigen::Vector3d::UnitX()) * -Eigen::Vector3d::UnitZ();
  const Eigen::Isometry3d left_T_right = c.ee_T_left.inverse() * c.ee_T_right;
  const cv::Mat art = texture();
  const cv::Mat left = view_of_plane(c.left, Eigen::Isometry3d::Identity(), n, 0.25, art);
  const cv::Mat right = view_of_plane(c.right, left_T_right, n, 0.25, art);
  EXPECT_FALSE(estimate_plane(left, right, c).valid);
  PlaneParameters any_plane;
  any_plane.max_tilt = M_PI / 2;
  const PlaneEstimate grazing = estimate_plane(left, right, c, any_plane);
  ASSERT_TRUE(grazing.valid);
  EXPECT_NEAR(grazing.tilt(), 70.0 * kRadiansPerDegree, 2.0 * kRadiansPerDegree);
}

TEST(PlaneEstimationTest, NoTextureGivesNoPlaneAndBadInputIsAnError) {
  const hal::StereoCalibration c = calibration();
  const cv::Mat blank(240, 640, CV_8U, cv::Scalar(128));
  const PlaneEstimate plane = estimate_plane(blank, blank, c);
  EXPECT_FALSE(plane.valid);
  EXPECT_THROW(alignment_motion(plane, c, 0.3), InputError);
  EXPECT_THROW(estimate_plane(cv::Mat(), blank, c), InputError);
  EXPECT_THROW(estimate_plane(cv::Mat(100, 100, CV_8U), cv::Mat(100, 100, CV_8U), c), InputError);
  PlaneParameters no_tilt;
  no_tilt.max_tilt = 0.0;
  EXPECT_THROW(estimate_plane(blank, blank, c, no_tilt), InputError);
}

}  // namespace
}  // namespace librarian::vision

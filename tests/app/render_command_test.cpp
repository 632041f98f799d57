#include "librarian/app/render_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "librarian/hal/calibration_io.h"
#include "librarian/scene/mjcf_writer.h"
#include "support/paths.h"
#include "support/run_command.h"

namespace librarian::app {
namespace {

using ::testing::HasSubstr;
using testing::run_librarian;
using testing::TempDir;

// a thin red plate, fronto-parallel to the camera, whose front face centre is known:
// shelf middle (world y = 0), 1 cm behind the front plane (x = 1.21), z = board 2 top + 3 cm
// the camera exact: the marker must project where the calibration says to a pixel
constexpr const char* kMarkerScene = R"(name: marker
camera:
  errors: {focal: 0, principal_point: 0, disparity: 0, hand_eye_position: 0, hand_eye_rotation: 0, noise: 0, blur: 0}
robot:
  view: {target: [1.2, 0.0, 0.95], distance: 0.45}
shelf:
  position: [1.2, 0.0]
  yaw: -90
  boxes:
    - {name: marker, board: 2, offset: 0.46, size: [0.04, 0.005, 0.06], color: [1.0, 0.0, 0.0]}
lights:
  - {position: [0.4, 0.0, 2.0], direction: [1.0, 0.0, -1.0], directional: true, diffuse: 0.6, ambient: 0.3}
)";
const Eigen::Vector3d kMarkerCentre(1.21, 0.0, 0.868 + 0.03);

Eigen::Isometry3d matrix_pose(const nlohmann::json& rows) {
  Eigen::Isometry3d pose;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      pose.matrix()(r, c) = rows[static_cast<size_t>(r)][static_cast<size_t>(c)].get<double>();
  return pose;
}

// where the robot was at capture, by its own account: base odometry and forward kinematics
Eigen::Isometry3d world_T_ee_at_capture(const nlohmann::json& calibration_json) {
  const auto odometry = calibration_json.at("capture").at("base_odometry");
  const Eigen::Isometry3d world_T_base =
      Eigen::Translation3d(odometry[0].get<double>(), odometry[1].get<double>(), 0.0) *
      Eigen::AngleAxisd(odometry[2].get<double>(), Eigen::Vector3d::UnitZ());
  return world_T_base * matrix_pose(calibration_json.at("capture").at("base_T_ee"));
}

// centroid of the strongly red pixels
Eigen::Vector2d red_centroid(const cv::Mat& bgr) {
  double sum_u = 0, sum_v = 0, count = 0;
  for (int v = 0; v < bgr.rows; ++v) {
    for (int u = 0; u < bgr.cols; ++u) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(v, u);
      if (p[2] > 60 && p[1] < 0.3 * p[2] && p[0] < 0.3 * p[2]) {
        sum_u += u;
        sum_v += v;
        ++count;
      }
    }
  }
  EXPECT_GT(count, 500) << "the marker should cover a few thousand pixels";
  return {sum_u / count, sum_v / count};
}

TEST(RenderCommandTest, DefaultSceneWritesAStereoPairAndCalibration) {
  TempDir dir("render_default");
  const auto result = run_librarian("render --out " + (dir.path() / "out").string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  EXPECT_THAT(result.stderr_text, HasSubstr("GL_RENDERER"));
  const nlohmann::json summary = nlohmann::json::parse(result.stdout_text);
  const cv::Mat left = cv::imread(summary.at("left").get<std::string>());
  const cv::Mat right = cv::imread(summary.at("right").get<std::string>());
  ASSERT_FALSE(left.empty());
  ASSERT_FALSE(right.empty());
  EXPECT_EQ(left.size(), cv::Size(640, 240));
  EXPECT_EQ(right.size(), cv::Size(640, 240));
  const hal::StereoCalibration calibration = hal::load_calibration_file(summary.at("calibration").get<std::string>());
  EXPECT_NEAR(calibration.baseline(), 0.09, 1e-9);
  EXPECT_EQ(calibration.left.width, 640);
}

// the marker scene rendered into `dir`, `flags` added to the command
auto render_marker(const TempDir& dir, const std::string& flags = "") {
  const auto scene = dir.path() / "marker.yaml";
  std::ofstream(scene) << kMarkerScene;
  return run_librarian("render " + flags + "--scene " + scene.string() + " --out " + dir.path().string());
}

TEST(RenderCommandTest, KnownPointProjectsWhereTheCalibrationSaysInBothCameras) {
  TempDir dir("render_marker");
  const auto result = render_marker(dir);
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;

  const nlohmann::json json = nlohmann::json::parse(testing::read_file(dir.path() / "calibration.json"));
  const hal::StereoCalibration calibration = hal::calibration_from_json(json, "calibration.json");
  const Eigen::Isometry3d world_T_ee = world_T_ee_at_capture(json);

  double left_u = 0;
  for (const auto& [name, intrinsics, ee_T_camera] : {std::tuple{"left", calibration.left, calibration.ee_T_left},
                                                      std::tuple{"right", calibration.right, calibration.ee_T_right}}) {
    const cv::Mat image = cv::imread((dir.path() / (std::string(name) + ".png")).string());
    ASSERT_FALSE(image.empty());
    const Eigen::Vector3d in_camera = (world_T_ee * ee_T_camera).inverse() * kMarkerCentre;
    const Eigen::Vector2d expected = intrinsics.project(in_camera);
    const Eigen::Vector2d seen = red_centroid(image);
    EXPECT_LT((expected - seen).norm(), 1.0)
        << name << ": expected " << expected.transpose() << ", seen " << seen.transpose();
    if (std::string(name) == "left") {
      left_u = seen.x();
    } else {
      // rectified pair 90 mm apart: disparity f b / Z, same row
      const double disparity = left_u - seen.x();
      EXPECT_NEAR(disparity, intrinsics.K(0, 0) * 0.09 / in_camera.z(), 1.0);
    }
  }
}

// the full read-out: the marker is where the still's own calibration says, to a pixel of the
// still (half a video pixel), in both cameras
TEST(RenderCommandTest, AStillSeesTheMarkerWhereItsCalibrationSays) {
  TempDir dir("render_still");
  const auto result = render_marker(dir, "--still ");
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const nlohmann::json summary = nlohmann::json::parse(result.stdout_text);
  EXPECT_EQ(summary.at("left_still").get<std::string>(), (dir.path() / "left_still.png").string());
  const nlohmann::json json = nlohmann::json::parse(testing::read_file(dir.path() / "calibration_still.json"));
  const hal::StereoCalibration calibration = hal::calibration_from_json(json, "calibration_still.json");
  EXPECT_EQ(calibration.left.width, 1280);
  EXPECT_EQ(calibration.left.height, 480);
  const Eigen::Isometry3d world_T_ee = world_T_ee_at_capture(json);
  for (const auto& [name, intrinsics, ee_T_camera] :
       {std::tuple{"left_still", calibration.left, calibration.ee_T_left},
        std::tuple{"right_still", calibration.right, calibration.ee_T_right}}) {
    const cv::Mat image = cv::imread((dir.path() / (std::string(name) + ".png")).string());
    ASSERT_EQ(image.size(), cv::Size(1280, 480)) << name;
    const Eigen::Vector2d expected = intrinsics.project((world_T_ee * ee_T_camera).inverse() * kMarkerCentre);
    const Eigen::Vector2d seen = red_centroid(image);
    EXPECT_LT((expected - seen).norm(), 1.0)
        << name << ": expected " << expected.transpose() << ", seen " << seen.transpose();
  }
}

// the manifest's label corners are where the labels appear: a check of the ground truth the
// vision evaluation scores against
TEST(RenderCommandTest, LabelsAppearWhereTheGroundTruthPutsThem) {
  TempDir dir("render_labels");
  const auto result = run_librarian("render --seed 3 --out " + dir.path().string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const nlohmann::json json = nlohmann::json::parse(testing::read_file(dir.path() / "calibration.json"));
  const hal::StereoCalibration calibration = hal::calibration_from_json(json, "calibration.json");
  const Eigen::Isometry3d camera_T_world = (world_T_ee_at_capture(json) * calibration.ee_T_left).inverse();
  cv::Mat gray;
  cv::cvtColor(cv::imread((dir.path() / "left.png").string()), gray, cv::COLOR_BGR2GRAY);

  const scene::World world = scene::build_world(scene::load_scene_string(scene::default_scene_yaml(), "default"), 3);
  int visible = 0, bright = 0;
  for (const scene::GeneratedBook& book : world.library.books) {
    if (book.flags.missing || book.flags.tilted || book.flags.faded_label) continue;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto& c : book.label_corners) centre += Eigen::Vector3d(c[0], c[1], c[2]) / 4.0;
    const Eigen::Vector2d pixel = calibration.left.project(camera_T_world * centre);
    if (pixel.x() < 5 || pixel.y() < 5 || pixel.x() > gray.cols - 6 || pixel.y() > gray.rows - 6) continue;
    ++visible;
    const double mean =
        cv::mean(gray(cv::Rect(static_cast<int>(pixel.x()) - 1, static_cast<int>(pixel.y()) - 1, 3, 3)))[0];
    // paper, or black text printed on it
    const cv::Rect around(static_cast<int>(pixel.x()) - 4, static_cast<int>(pixel.y()) - 4, 9, 9);
    double low = 0, high = 0;
    cv::minMaxLoc(gray(around), &low, &high);
    bright += (high > 150 || mean > 150) ? 1 : 0;
  }
  EXPECT_GE(visible, 8);
  EXPECT_GE(bright, visible * 9 / 10) << bright << " of " << visible << " labels found where the manifest says";
}

TEST(RenderCommandTest, BadInputExitsWithTwoAndKeepsEarlierOutput) {
  TempDir dir("render_bad");
  const auto out = dir.path() / "out";
  std::filesystem::create_directories(out);
  std::ofstream(out / "left.png") << "earlier result";

  const auto missing = run_librarian("render --scene /nonexistent/scene.yaml --out " + out.string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.stderr_text, HasSubstr("/nonexistent/scene.yaml"));

  const auto malformed_path = dir.path() / "malformed.yaml";
  std::ofstream(malformed_path) << "name: x\nshelf:\n  width: [1.0\n";
  const auto malformed = run_librarian("render --scene " + malformed_path.string() + " --out " + out.string());
  EXPECT_EQ(malformed.exit_code, 2);
  EXPECT_THAT(malformed.stderr_text, HasSubstr(malformed_path.string() + ":"));

  const auto unknown_path = dir.path() / "unknown.yaml";
  std::ofstream(unknown_path) << "name: x\nshelf:\n  widht: 1.0\n";
  const auto unknown = run_librarian("render --scene " + unknown_path.string() + " --out " + out.string());
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.stderr_text, HasSubstr(unknown_path.string() + ":3:"));
  EXPECT_THAT(unknown.stderr_text, HasSubstr("shelf.widht"));

  const auto unreachable_path = dir.path() / "unreachable.yaml";
  std::ofstream(unreachable_path) << "robot:\n  view: {target: [3.0, 0.0, 1.0], distance: 0.45}\n";
  const auto unreachable = run_librarian("render --scene " + unreachable_path.string() + " --out " + out.string());
  EXPECT_EQ(unreachable.exit_code, 2);
  EXPECT_THAT(unreachable.stderr_text, HasSubstr("robot.view"));

  const auto environment = run_librarian("render --out " + out.string(), "LIBRARIAN_GL=vulkan");
  EXPECT_EQ(environment.exit_code, 2);
  EXPECT_THAT(environment.stderr_text, HasSubstr("LIBRARIAN_GL"));

  const auto on_a_file = run_librarian("render --out " + (out / "left.png").string());
  EXPECT_EQ(on_a_file.exit_code, 2);
  EXPECT_THAT(on_a_file.stderr_text, HasSubstr("must be a folder"));

  const auto directory = run_librarian("render --scene " + dir.path().string() + " --out " + out.string());
  EXPECT_EQ(directory.exit_code, 2);
  EXPECT_THAT(directory.stderr_text, HasSubstr("is a folder"));

  EXPECT_EQ(testing::read_file(out / "left.png"), "earlier result");
  EXPECT_FALSE(std::filesystem::exists(out / "right.png"));
}

}  // namespace
}  // namespace librarian::app

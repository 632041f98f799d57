#include "librarian/evaluation/grasp_referee.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "librarian/common/error.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian/lcc/call_number.h"
#include "librarian/scene/mjcf_writer.h"
#include "librarian/scene/scene_description.h"
#include "librarian/tasks/robot_session.h"
#include "librarian/tasks/stereo_capture.h"
#include "support/paths.h"

namespace librarian::evaluation {
namespace {

using ::testing::HasSubstr;

// a 1.8 cm book of the default scene, seed 1, in front of the robot's view
constexpr const char* kBook = "QA791.84 .P641 X3 2013";

const scene::World& default_world() {
  static const scene::World world = scene::build_world(scene::load_scene_or_default(std::nullopt), 1);
  return world;
}

TEST(GraspRefereeTest, BooksAreFoundOnTheirShelvesOrTheErrorSaysWhy) {
  const scene::GeneratedLibrary& library = default_world().library;
  EXPECT_EQ(find_book(library, "QA 791.84 .P641 X3 2013").call_number, kBook);
  EXPECT_THROW(find_book(library, "76 QA"), lcc::InvalidCallNumber);
  EXPECT_THAT([&] { find_book(library, "ZZ9999 .A1 2000"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("not on any shelf")));
  const auto welded = std::find_if(library.books.begin(), library.books.end(),
                                   [](const scene::GeneratedBook& b) { return !b.dynamic && !b.flags.missing; });
  ASSERT_NE(welded, library.books.end());
  EXPECT_THAT([&] { find_book(library, welded->call_number); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("welded to its shelf")));
}

TEST(GraspRefereeTest, TheBooksFrameIsLevelAndSquareToItsSpine) {
  const scene::GeneratedBook& book = find_book(default_world().library, kBook);
  const BookFrame f = book_frame(book);
  EXPECT_NEAR(f.z.z(), 0.0, 1e-12);  // level
  EXPECT_NEAR(f.y.z(), -1.0, 1e-9);  // down
  EXPECT_TRUE(f.axes().isUnitary(1e-9));
  EXPECT_NEAR(f.x.dot(f.z.cross(Eigen::Vector3d::UnitZ()).normalized()), 1.0, 1e-12);
  // the edge is the middle of the label's left side
  const auto& c = book.label_corners;
  EXPECT_NEAR(f.edge.z(), 0.5 * (c[0][2] + c[3][2]), 1e-12);
  // the book's back is along z, behind its label
  EXPECT_GT((Eigen::Vector3d(book.position[0], book.position[1], book.position[2]) - f.edge).dot(f.z), 0.0);
}

TEST(GraspRefereeTest, TheSetUpsErrorIsSeededAndBounded) {
  EXPECT_EQ(setup_offset(7, 0.01), setup_offset(7, 0.01));
  EXPECT_NE(setup_offset(7, 0.01), setup_offset(8, 0.01));
  for (std::uint64_t seed = 0; seed < 50; ++seed) EXPECT_LE(std::abs(setup_offset(seed, 0.01)), 0.01);
  EXPECT_EQ(setup_offset(3, 0.0), 0.0);
}

TEST(GraspRefereeTest, TheArrivalsErrorsAreSeededAndBounded) {
  const scene::ArrivalErrors errors;
  EXPECT_EQ(arrival_error(7, errors), arrival_error(7, errors));
  EXPECT_NE(arrival_error(7, errors), arrival_error(8, errors));
  Eigen::Vector4d largest = Eigen::Vector4d::Zero();
  for (std::uint64_t seed = 0; seed < 200; ++seed) largest = largest.cwiseMax(arrival_error(seed, errors).cwiseAbs());
  const Eigen::Vector4d bounds(errors.position, errors.position, errors.yaw, errors.camera_height);
  EXPECT_TRUE((largest.array() <= bounds.array()).all());
  EXPECT_TRUE((largest.array() > 0.8 * bounds.array()).all());  // the whole range is drawn
  EXPECT_EQ(arrival_error(3, scene::ArrivalErrors{0.0, 0.0, 0.0}), Eigen::Vector4d::Zero());
}

// the robot stands where the arrival's error put it, and believes it stands where it meant
TEST(GraspRefereeTest, TheReadingViewArrivesWithTheScenesErrorsAndTheOdometryUnaware) {
  sim::SimBackendOptions options;
  options.scene = scene::load_scene_or_default(std::nullopt);
  options.seed = 1;
  auto session = std::make_shared<sim::SimSession>(options);
  tasks::RobotSession robot(sim::make_sim_robot(session));
  GraspReferee referee(session, kBook);
  referee.place_at_reading_view(0.0);
  tasks::start_robot(robot.robot());
  const Eigen::Vector4d error = arrival_error(1, options.scene.robot.arrival);
  const hal::Pose2d& believed = robot.robot().base->odometry().pose;
  const Eigen::Vector3d truth = session->world().base_pose();
  EXPECT_NEAR(truth[0] - believed.x, error[0], 1e-6);
  EXPECT_NEAR(truth[1] - believed.y, error[1], 1e-6);
  EXPECT_NEAR(truth[2] - believed.yaw, error[2], 1e-6);
  // where the robot believes its camera is: at the label's height plus the height's error
  const hal::StereoCalibration& calibration = session->camera_calibration();
  const Eigen::Isometry3d world_T_left =
      tasks::world_T_frame(tasks::readings_of(robot.robot()), kinematics::librarian_arm_model(),
                           calibration.end_effector_frame, calibration.ee_T_left);
  const Eigen::Vector3d edge = world_T_left.inverse() * book_frame(referee.book()).edge;
  EXPECT_NEAR(edge.y(), error[3], 0.002);  // y down: the camera stands error[3] above the label
}

TEST(GraspRefereeTest, TheLibrarysCatalogRecordsWhatACatalogDoesAndNotTheThicknessOrMass) {
  const scene::GeneratedLibrary& library = default_world().library;
  const tasks::Catalog catalog = library_catalog(library);
  EXPECT_EQ(catalog.size(), library.books.size());
  const scene::GeneratedBook& book = find_book(library, kBook);
  const tasks::CatalogRecord* record = catalog.find(kBook);
  ASSERT_NE(record, nullptr);
  EXPECT_EQ(record->title, book.title);
  EXPECT_EQ(record->author, book.author);
  EXPECT_EQ(record->year, 2013);
  ASSERT_TRUE(record->height_cm);
  EXPECT_GE(*record->height_cm, book.size[2] * 100.0);
  EXPECT_LT(*record->height_cm, book.size[2] * 100.0 + 1.0);
}

TEST(GraspRefereeTest, AScoredFailureOverridesTheEpisodesCodeInTheJson) {
  GraspReport report;
  report.episode.book = kBook;
  report.episode.success = true;
  report.episode.reason = "book held";
  report.reason = "the book was dropped";
  report.scored_failure = ScoredFailure::dropped;
  nlohmann::json j = to_json(report);
  EXPECT_EQ(j["failure"], "dropped");
  EXPECT_EQ(j["success"], false);
  EXPECT_EQ(j["reason"], "the book was dropped");
  EXPECT_TRUE(j["lateral_error_at_contact_mm"].is_null());
  report.scored_failure = ScoredFailure::none;
  report.episode.failure = controllers::GraspFailure::force_limit;
  EXPECT_EQ(to_json(report)["failure"], "force_limit");
  EXPECT_STREQ(to_string(ScoredFailure::not_clear_of_shelf), "not_clear_of_shelf");
  EXPECT_STREQ(to_string(ScoredFailure::error), "error");
}

// the set-up: the camera level before the label at the reading distance, where the search
// would leave it; the label's edge is then where the truth projects it
TEST(GraspRefereeTest, TheReadingViewPutsTheCameraLevelBeforeTheLabel) {
  sim::SimBackendOptions options;
  options.scene = scene::load_scene_or_default(std::nullopt);
  auto session = std::make_shared<sim::SimSession>(options);
  tasks::RobotSession robot(sim::make_sim_robot(session));
  GraspReferee referee(session, kBook);
  referee.place_at_reading_view(0.0);
  tasks::start_robot(robot.robot());
  const BookFrame f = book_frame(referee.book());
  const hal::StereoCalibration& calibration = session->camera_calibration();
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  const Eigen::Isometry3d world_T_left = tasks::world_T_frame(tasks::readings_of(robot.robot()), arm,
                                                              calibration.end_effector_frame, calibration.ee_T_left);
  const Eigen::Vector3d edge = world_T_left.inverse() * f.edge;
  EXPECT_NEAR(edge.z(), 0.30, 0.01);                            // the reading distance
  EXPECT_LT(std::abs(world_T_left.linear().col(2).z()), 0.01);  // level
  EXPECT_GT(world_T_left.linear().col(2).dot(f.z), 0.999);      // square to the books
  // an episode that says it holds the book while the truth has it still on the shelf
  referee.on_grasp_start(cv::Mat());
  tasks::GraspTaskResult claimed;
  claimed.book = kBook;
  claimed.success = claimed.grasp_ran = true;
  claimed.time_s = 5.0;
  const GraspReport scored = referee.score(claimed);
  EXPECT_FALSE(scored.success);
  EXPECT_EQ(scored.scored_failure, ScoredFailure::not_clear_of_shelf);
  EXPECT_EQ(scored.neighbour_displacement_mm, 0.0);
  // a view no arm reaches is out of reach: a refusal for a grasp, an input error elsewhere
  EXPECT_THROW(place_robot(*session, referee.book(), Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, 9.0)),
                           kinematics::frames::kCamera, 0.01),
               OutOfReachError);
}

}  // namespace
}  // namespace librarian::evaluation

#include "librarian/tasks/grasp_task.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "librarian/common/error.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian/lcc/call_number.h"
#include "librarian/tasks/robot_session.h"
#include "support/fake_robot.h"

namespace librarian::tasks {
namespace {

using controllers::GraspFailure;

// counts what it is told, in order
class CountingObserver final : public GraspTaskObserver {
 public:
  explicit CountingObserver(std::vector<std::string>* log, std::string name) : log_(log), name_(std::move(name)) {}
  void on_approach_planned(const vision::PlaneEstimate&, const Eigen::Isometry3d&) override {
    log_->push_back(name_ + " planned");
  }
  void on_approach_reached() override { log_->push_back(name_ + " reached"); }
  void on_grasp_start(const cv::Mat&) override { log_->push_back(name_ + " start"); }
  void on_cycle(const controllers::GraspSample&, const cv::Mat*) override { log_->push_back(name_ + " cycle"); }

 private:
  std::vector<std::string>* log_;
  std::string name_;
};

class GraspTaskTest : public ::testing::Test {
 protected:
  GraspTaskTest()
      : world_(std::make_shared<testing::FakeWorld>()),
        arm_(kinematics::librarian_arm_model()),
        session_(testing::make_fake_robot(world_, arm_, grasp_posture())) {
    start_robot(session_.robot());
  }

  GraspTaskResult grasp(const Catalog& catalog, const std::string& book, const GraspTaskOptions& options,
                        GraspTaskObserver* observer = nullptr) {
    const std::unique_ptr<vision::OcrEngine> engine = vision::make_ocr_engine("tesseract");
    return run_grasp_task(session_.robot(), arm_, catalog, book, *engine, options, observer);
  }

  std::shared_ptr<testing::FakeWorld> world_;
  kinematics::ArmModel arm_;
  RobotSession session_;
  const Catalog catalog_{{{"QA76.73 .C15 1995", {}, {}, 1995, 24}, {"QA77 .H5", {}, {}, std::nullopt, 30}}};
};

// the same episode on a robot with no simulator behind it: a camera that sees a blank wall
// gives no plane, and the episode ends with its code before the arm moves
TEST_F(GraspTaskTest, ABlankViewEndsTheEpisodeWithNoPlaneBeforeTheArmMoves) {
  const Eigen::VectorXd before = session_.robot().arm->joint_state().position;
  std::vector<std::string> seen;
  CountingObserver observer(&seen, "o");
  const GraspTaskResult r = grasp(catalog_, "QA 76.73 .C15 1995", default_grasp_task_options(), &observer);
  EXPECT_EQ(r.book, "QA76.73 .C15 1995");
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.refused);
  EXPECT_EQ(r.failure, GraspFailure::no_plane);
  EXPECT_EQ(r.reason, "no plane estimate of the books in the reading view");
  EXPECT_FALSE(r.grasp_ran);
  EXPECT_EQ(world_->grabs, 1);
  EXPECT_TRUE(seen.empty());
  EXPECT_EQ(session_.robot().arm->joint_state().position, before);
  EXPECT_EQ(to_json(r)["failure"], "no_plane");
}

TEST_F(GraspTaskTest, BadRequestsAreInputErrors) {
  EXPECT_THROW(grasp(catalog_, "76 QA", default_grasp_task_options()), lcc::InvalidCallNumber);
  EXPECT_THAT([&] { grasp(catalog_, "ZZ9999 .A1 2000", default_grasp_task_options()); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("not in the catalog")));
  GraspTaskOptions options = default_grasp_task_options();
  options.approach_offset = 0.1;
  EXPECT_THROW(grasp(catalog_, "QA76.73 .C15 1995", options), InputError);
  options = default_grasp_task_options();
  options.feature.depth = 0.0;
  EXPECT_THROW(grasp(catalog_, "QA76.73 .C15 1995", options), InputError);
  options = default_grasp_task_options();
  options.spine_width_uncertainty = -1.0;
  EXPECT_THAT([&] { grasp(catalog_, "QA76.73 .C15 1995", options); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("uncertainty")));
  EXPECT_EQ(world_->grabs, 0);
}

TEST_F(GraspTaskTest, ACameraThatFailsBeforeTheGraspIsARuntimeError) {
  world_->camera_fails = true;
  EXPECT_THROW(grasp(catalog_, "QA76.73 .C15 1995", default_grasp_task_options()), RuntimeError);
}

TEST(GraspTaskObserversTest, EveryObserverHearsEveryEventInTheOrderAdded) {
  std::vector<std::string> log;
  CountingObserver a(&log, "a"), b(&log, "b");
  GraspTaskObservers all;
  all.add(&a);
  all.add(nullptr);
  all.add(&b);
  all.on_approach_planned(vision::PlaneEstimate{}, Eigen::Isometry3d::Identity());
  all.on_approach_reached();
  all.on_grasp_start(cv::Mat());
  all.on_cycle(controllers::GraspSample{}, nullptr);
  EXPECT_EQ(log, (std::vector<std::string>{"a planned", "b planned", "a reached", "b reached", "a start", "b start",
                                           "a cycle", "b cycle"}));
}

TEST(GraspTaskFunctionsTest, TheServosTimeConstantIsFittedToItsDecay) {
  std::vector<std::pair<double, double>> errors;
  for (int i = 0; i < 40; ++i) errors.emplace_back(0.04 * i, 0.01 * std::exp(-0.04 * i / 0.25));
  EXPECT_NEAR(fit_time_constant(errors), 0.25, 1e-9);
  // the fit stops at the noise floor, 0.3 mm
  errors.emplace_back(2.0, 1e-4);
  errors.emplace_back(2.1, 0.02);
  EXPECT_NEAR(fit_time_constant(errors), 0.25, 1e-9);
  EXPECT_EQ(fit_time_constant({{0.0, 0.01}, {0.1, 0.005}}), 0.0);
  EXPECT_EQ(fit_time_constant({{0.0, 0.01}, {0.1, 0.02}, {0.2, 0.04}}), 0.0);  // growing: no decay
}

TEST(GraspTaskFunctionsTest, TheDefaultOptionsCarryThisRobotsToolAndPosture) {
  const GraspTaskOptions options = default_grasp_task_options();
  EXPECT_GT(options.grasp.wrench.tool.mass, 0.0);
  EXPECT_EQ(options.grasp.posture, grasp_posture());
  EXPECT_EQ(grasp_posture().size(), 7);
  EXPECT_EQ(options.approach_offset, 0.0);
  EXPECT_EQ(options.spine_width_uncertainty, 3.0);  // px at the label's depth
}

}  // namespace
}  // namespace librarian::tasks

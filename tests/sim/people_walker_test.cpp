#include "librarian/sim/people_walker.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "librarian/common/error.h"
#include "librarian/sim/model.h"
#include "librarian/sim/sim_backend.h"
#include "support/paths.h"

namespace librarian::sim {
namespace {

constexpr const char* kOnePerson = R"(<mujoco>
  <worldbody>
    <body name="person0" mocap="true" pos="0 0 0"><geom type="capsule" fromto="0 0 0.3 0 0 1.5" size="0.22"/></body>
  </worldbody>
</mujoco>)";

scene::Person walker_along_x() {
  scene::Person p;
  p.path = {{0.0, 0.0}, {2.0, 0.0}};
  p.speed = 1.0;
  p.pause = 0.5;
  p.keep_away = 0.9;
  p.patience = 1.0;
  return p;
}

class PeopleWalkerTest : public ::testing::Test {
 protected:
  std::shared_ptr<const Model> model_ = Model::from_xml("person.xml", kOnePerson, {}, "person.xml");
  Data data_{model_};
  const Eigen::Vector2d far_away_{10.0, 10.0};

  void walk(PeopleWalker& walker, double seconds, const Eigen::Vector2d& base) {
    for (int i = 0; i < static_cast<int>(seconds / 0.01 + 0.5); ++i) walker.step(data_.get(), 0.01, base);
  }
};

TEST_F(PeopleWalkerTest, WalksToTheEndPausesAndComesBack) {
  PeopleWalker walker(model_->get(), {walker_along_x()});
  walk(walker, 1.0, far_away_);
  EXPECT_NEAR(walker.position(0).x(), 1.0, 0.02);
  EXPECT_NEAR(data_->mocap_pos[0], 1.0, 0.02);  // the body is where the walker is
  walk(walker, 1.25, far_away_);                // at the end at 2 s, pausing until 2.5 s
  EXPECT_NEAR(walker.position(0).x(), 2.0, 1e-9);
  walk(walker, 0.75, far_away_);  // half a second back
  EXPECT_NEAR(walker.position(0).x(), 1.5, 0.03);
}

TEST_F(PeopleWalkerTest, WaitsForTheRobotInItsWayThenTurnsBack) {
  PeopleWalker walker(model_->get(), {walker_along_x()});
  const Eigen::Vector2d robot(1.5, 0.0);
  walk(walker, 0.8, robot);  // stops 0.9 m short of the robot
  const double stopped = walker.position(0).x();
  EXPECT_NEAR(stopped, 0.6, 0.02);
  walk(walker, 0.5, robot);
  EXPECT_NEAR(walker.position(0).x(), stopped, 1e-9);  // waiting
  walk(walker, 1.0, robot);                            // out of patience: back the way it came
  EXPECT_LT(walker.position(0).x(), stopped - 0.2);
}

TEST_F(PeopleWalkerTest, StartsWhereItsStartPutsIt) {
  scene::Person p = walker_along_x();
  p.start = 1.5;
  PeopleWalker walker(model_->get(), {p});
  walker.place(data_.get());
  EXPECT_NEAR(data_->mocap_pos[0], 1.5, 1e-9);
}

TEST_F(PeopleWalkerTest, AModelWithoutThePersonsBodyIsAnInputError) {
  EXPECT_THAT(
      [&] {
        PeopleWalker(model_->get(), {walker_along_x(), walker_along_x()});
      },
      ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("'person1'")));
}

// the plain shelf's robot, with someone standing still a metre in front of the base
TEST(PeopleInTheSimulatorTest, TheLaserSeesAPersonAndTheWorldWalksThem) {
  SimBackendOptions options;
  options.scene = scene::load_scene_file(testing::source_dir() / "scenes/plain_shelf.yaml");
  scene::Person p;
  const double x = options.scene.robot.base[0] + 0.7, y = options.scene.robot.base[1];
  p.path = {{x, y - 0.5}, {x, y + 0.5}};
  p.start = 0.5;
  p.speed = 0.5;
  p.keep_away = 0.0;
  options.scene.people = {p};
  auto session = std::make_shared<SimSession>(options);
  hal::Robot robot = make_sim_robot(session);
  robot.start();
  ASSERT_EQ(robot.read_all(robot.clock->now(), hal::Duration(0.002)), hal::ReturnStatus::ok);
  hal::LaserScan scan;
  ASSERT_TRUE(robot.laser->take_scan(scan));
  // straight ahead: the person's front, 0.7 - 0.25 (the scanner's mount) - 0.22 m away
  EXPECT_NEAR(scan.ranges[135], 0.7 - 0.25 - 0.22, 0.05);
  ASSERT_NE(session->world().people(), nullptr);
  const double before = session->world().people()->position(0).y();
  session->world().advance(0.4);
  EXPECT_NEAR(session->world().people()->position(0).y(), before + 0.2, 0.01);
  robot.stop();
}

}  // namespace
}  // namespace librarian::sim

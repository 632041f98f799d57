#include "librarian/controllers/wrench_processing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "librarian/common/error.h"
#include "librarian/sim/robot_world.h"
#include "librarian/sim/sim_backend.h"
#include "support/paths.h"

namespace librarian::controllers {
namespace {

const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);

Eigen::Matrix3d rotation(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d pose(const Eigen::Matrix3d& r) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = Eigen::Vector3d(0.5, -0.2, 0.9);
  return t;
}

// what a sensor that reports the wrench it exerts on the tool side (MuJoCo's convention)
// reads, written out from Newton's law on the load: support + contact + m g = m a
hal::Wrench synthetic_reading(const RigidLoad& load, const Eigen::Matrix3d& base_R_sensor, const Eigen::Vector3d& accel,
                              const hal::Wrench& offset, const hal::Wrench& contact = {}) {
  const Eigen::Vector3d g = base_R_sensor.transpose() * kGravity;
  const Eigen::Vector3d a = base_R_sensor.transpose() * accel;
  const Eigen::Vector3d support = load.mass * (a - g) - contact.force;
  hal::Wrench w;
  w.force = offset.force + support;
  w.torque = offset.torque + load.center_of_mass.cross(load.mass * (a - g)) - contact.torque;
  return w;
}

hal::Wrench offset_wrench() {
  hal::Wrench w;
  w.force = Eigen::Vector3d(1.5, -2.0, 0.7);
  w.torque = Eigen::Vector3d(0.1, -0.05, 0.02);
  return w;
}

WrenchProcessingOptions tool_options() {
  WrenchProcessingOptions o;
  o.tool = librarian_tool_load();
  return o;
}

// runs `cycles` updates of the same reading and returns the last result
hal::Wrench settle(WrenchProcessor& p, const hal::Wrench& raw, const Eigen::Matrix3d& r,
                   const Eigen::Vector3d& accel = Eigen::Vector3d::Zero(), int cycles = 200) {
  hal::Wrench out;
  for (int i = 0; i < cycles; ++i) out = p.update(raw, pose(r), accel);
  return out;
}

double force_error(const hal::Wrench& w, const hal::Wrench& expected = {}) { return (w.force - expected.force).norm(); }
double torque_error(const hal::Wrench& w, const hal::Wrench& expected = {}) {
  return (w.torque - expected.torque).norm();
}

TEST(WrenchProcessingTest, ToolLoadIsTheGripperOfTheModel) {
  const RigidLoad tool = librarian_tool_load();
  EXPECT_NEAR(tool.mass, 0.96, 1e-12);
  EXPECT_TRUE(tool.center_of_mass.isApprox(Eigen::Vector3d(0.0, 0.0, 0.04 / 0.96), 1e-12));
}

TEST(WrenchProcessingTest, TareThenUpdateAtTheSamePoseGivesZero) {
  const Eigen::Matrix3d r = rotation(0.3, 2.4, -0.7);
  const RigidLoad tool = librarian_tool_load();
  WrenchProcessor p(tool_options());
  EXPECT_FALSE(p.tared());
  const std::vector<hal::Wrench> samples(50, synthetic_reading(tool, r, Eigen::Vector3d::Zero(), offset_wrench()));
  p.tare(samples, r);
  EXPECT_TRUE(p.tared());
  EXPECT_LT(force_error(p.offset(), offset_wrench()), 1e-12);
  EXPECT_LT(torque_error(p.offset(), offset_wrench()), 1e-12);
  const hal::Wrench out = settle(p, samples.front(), r);
  EXPECT_LT(force_error(out), 1e-9);
  EXPECT_LT(torque_error(out), 1e-9);
}

TEST(WrenchProcessingTest, CompensatesTheToolAtAnotherOrientationAndUnderAcceleration) {
  const RigidLoad tool = librarian_tool_load();
  WrenchProcessor p(tool_options());
  const Eigen::Matrix3d r1 = rotation(0.0, M_PI, 0.0);  // tool pointing down
  p.tare({synthetic_reading(tool, r1, Eigen::Vector3d::Zero(), offset_wrench())}, r1);
  for (const Eigen::Matrix3d& r2 :
       {rotation(0.0, M_PI / 2, 0.0), rotation(1.1, -0.4, 2.0), Eigen::Matrix3d::Identity().eval()}) {
    // the raw reading changes by several newtons between these orientations
    const hal::Wrench raw = synthetic_reading(tool, r2, Eigen::Vector3d::Zero(), offset_wrench());
    hal::Wrench out = settle(p, raw, r2);
    EXPECT_LT(force_error(out), 1e-9);
    EXPECT_LT(torque_error(out), 1e-9);
    const Eigen::Vector3d accel(1.5, -2.0, 3.0);
    out = settle(p, synthetic_reading(tool, r2, accel, offset_wrench()), r2, accel);
    EXPECT_LT(force_error(out), 1e-9);
    EXPECT_LT(torque_error(out), 1e-9);
  }
}

TEST(WrenchProcessingTest, RecoversAKnownContactWrenchFiltered) {
  const RigidLoad tool = librarian_tool_load();
  WrenchProcessor p(tool_options());
  const Eigen::Matrix3d r1 = rotation(0.2, 2.0, 0.5);
  const Eigen::Matrix3d r2 = rotation(-0.3, 1.2, -1.0);
  p.tare({synthetic_reading(tool, r1, Eigen::Vector3d::Zero(), offset_wrench())}, r1);
  hal::Wrench contact;
  contact.force = Eigen::Vector3d(2.0, -3.0, -10.0);  // the tool pushed forward into a wall: z < 0
  contact.torque = Eigen::Vector3d(0.3, 0.1, -0.05);
  const Eigen::Vector3d accel(0.4, 0.0, -0.3);
  hal::Wrench raw = synthetic_reading(tool, r2, accel, offset_wrench(), contact);
  raw.stamp = hal::Time(12.5);
  const hal::Wrench first = p.update(raw, pose(r2), accel);
  // a step through the low-pass filter: the first sample is a small fraction of it
  EXPECT_LT(first.force.norm(), 0.1 * contact.force.norm());
  EXPECT_EQ(first.stamp, raw.stamp);
  const hal::Wrench out = settle(p, raw, r2, accel);
  EXPECT_LT(force_error(out, contact), 1e-9);
  EXPECT_LT(torque_error(out, contact), 1e-9);
  EXPECT_LT(force_error(p.contact(), contact), 1e-9);
  EXPECT_EQ(out.stamp, raw.stamp);
  // a corrupt sample holds the last output and does not poison the filter
  hal::Wrench corrupt = raw;
  corrupt.force.x() = std::nan("");
  EXPECT_LT(force_error(p.update(corrupt, pose(r2), accel), contact), 1e-9);
  EXPECT_LT(force_error(p.update(raw, pose(r2), accel), contact), 1e-9);
}

TEST(WrenchProcessingTest, PayloadIsAddedAndRemoved) {
  const RigidLoad tool = librarian_tool_load();
  const RigidLoad book{0.65, Eigen::Vector3d(0.005, -0.01, 0.16)};
  const RigidLoad both = combine(tool, book);
  EXPECT_NEAR(both.mass, tool.mass + book.mass, 1e-12);
  WrenchProcessor p(tool_options());
  const Eigen::Matrix3d r1 = rotation(0.0, M_PI, 0.0);
  const Eigen::Matrix3d r2 = rotation(0.0, M_PI / 2, 0.3);
  p.tare({synthetic_reading(tool, r1, Eigen::Vector3d::Zero(), offset_wrench())}, r1);
  const hal::Wrench holding = synthetic_reading(both, r2, Eigen::Vector3d::Zero(), offset_wrench());
  // without the payload the book reads as a contact: its weight, pulling down
  hal::Wrench out = settle(p, holding, r2);
  const Eigen::Vector3d weight = r2.transpose() * (book.mass * kGravity);
  EXPECT_LT((out.force - weight).norm(), 1e-9);
  EXPECT_LT((out.torque - book.center_of_mass.cross(weight)).norm(), 1e-9);
  p.set_payload(book);
  EXPECT_NEAR(p.load().mass, both.mass, 1e-12);
  out = settle(p, holding, r2);
  EXPECT_LT(force_error(out), 1e-9);
  EXPECT_LT(torque_error(out), 1e-9);
  // put down: the payload goes, and the empty tool reads zero again
  p.clear_payload();
  EXPECT_EQ(p.load().mass, tool.mass);
  out = settle(p, synthetic_reading(tool, r2, Eigen::Vector3d::Zero(), offset_wrench()), r2);
  EXPECT_LT(force_error(out), 1e-9);
  EXPECT_LT(torque_error(out), 1e-9);
}

TEST(WrenchProcessingTest, EstimatesAPayloadFromSeveralOrientations) {
  const RigidLoad tool = librarian_tool_load();
  const RigidLoad book{0.65, Eigen::Vector3d(0.005, -0.01, 0.16)};
  WrenchProcessor p(tool_options());
  const Eigen::Matrix3d r0 = rotation(0.0, M_PI, 0.0);
  p.tare({synthetic_reading(tool, r0, Eigen::Vector3d::Zero(), offset_wrench())}, r0);
  // the book grasped and lifted clear, held still at a few wrist orientations
  std::vector<hal::Wrench> contacts;
  std::vector<Eigen::Matrix3d> orientations;
  for (const Eigen::Matrix3d& r : {rotation(0.0, M_PI / 2, 0.0), rotation(0.6, M_PI / 2, 0.2), rotation(0.0, 2.5, -0.4),
                                   rotation(-0.5, 1.9, 1.0)}) {
    contacts.push_back(
        settle(p, synthetic_reading(combine(tool, book), r, Eigen::Vector3d::Zero(), offset_wrench()), r));
    orientations.push_back(r);
  }
  const RigidLoad estimate = estimate_payload(contacts, orientations, kGravity);
  EXPECT_NEAR(estimate.mass, book.mass, 1e-9);
  EXPECT_LT((estimate.center_of_mass - book.center_of_mass).norm(), 1e-9);
  // with it as the payload, the held book is compensated everywhere
  p.set_payload(estimate);
  const Eigen::Matrix3d r = rotation(0.9, 1.4, 0.1);
  const hal::Wrench out =
      settle(p, synthetic_reading(combine(tool, book), r, Eigen::Vector3d::Zero(), offset_wrench()), r);
  EXPECT_LT(force_error(out), 1e-8);
  EXPECT_LT(torque_error(out), 1e-8);
}

TEST(WrenchProcessingTest, EstimatesTheMassFromOneOrientation) {
  const RigidLoad book{0.4, Eigen::Vector3d(0.0, 0.02, 0.15)};
  const Eigen::Matrix3d r = rotation(0.0, M_PI / 2, 0.0);  // tool horizontal: sensor z along base x
  const Eigen::Vector3d g = r.transpose() * kGravity;
  hal::Wrench contact;
  contact.force = book.mass * g;  // the book's weight pulls on the fingers
  contact.torque = book.center_of_mass.cross(book.mass * g);
  const RigidLoad estimate = estimate_payload({contact}, {r}, kGravity);
  EXPECT_NEAR(estimate.mass, book.mass, 1e-12);
  // the centre of mass is seen only across the gravity line
  const Eigen::Vector3d across = book.center_of_mass - book.center_of_mass.dot(g.normalized()) * g.normalized();
  EXPECT_LT((estimate.center_of_mass - across).norm(), 1e-9);
}

TEST(WrenchProcessingTest, ReadsTheOtherConventionToo) {
  WrenchProcessingOptions o = tool_options();
  o.convention = ReadingConvention::tool_on_sensor;
  WrenchProcessor p(o);
  const RigidLoad tool = librarian_tool_load();
  const Eigen::Matrix3d r1 = rotation(0.0, M_PI, 0.0);
  const Eigen::Matrix3d r2 = rotation(0.4, 1.0, 0.0);
  auto negated = [](hal::Wrench w) {
    w.force = -w.force;
    w.torque = -w.torque;
    return w;
  };
  p.tare({negated(synthetic_reading(tool, r1, Eigen::Vector3d::Zero(), offset_wrench()))}, r1);
  hal::Wrench contact;
  contact.force = Eigen::Vector3d(0.0, 1.0, -5.0);
  const hal::Wrench out =
      settle(p, negated(synthetic_reading(tool, r2, Eigen::Vector3d::Zero(), offset_wrench(), contact)), r2);
  EXPECT_LT(force_error(out, contact), 1e-9);
  EXPECT_LT(torque_error(out, contact), 1e-9);
}

TEST(WrenchProcessingTest, RejectsBadInput) {
  WrenchProcessingOptions o = tool_options();
  o.sample_period = 0.0;
  EXPECT_THROW(WrenchProcessor{o}, InputError);
  o = tool_options();
  o.cutoff_frequency = 250.0;  // Nyquist at 500 Hz
  EXPECT_THROW(WrenchProcessor{o}, InputError);
  o = tool_options();
  o.tool.mass = -0.1;
  EXPECT_THROW(WrenchProcessor{o}, InputError);
  WrenchProcessor p(tool_options());
  EXPECT_THROW(p.tare({}, Eigen::Matrix3d::Identity()), InputError);
  EXPECT_FALSE(p.tared());
  EXPECT_THROW(p.set_payload({-1.0, Eigen::Vector3d::Zero()}), InputError);
  EXPECT_THROW(estimate_payload({}, {}, kGravity), InputError);
  EXPECT_THROW(estimate_payload({hal::Wrench{}}, {}, kGravity), InputError);
  EXPECT_THROW(estimate_payload({hal::Wrench{}}, {Eigen::Matrix3d::Identity()}, Eigen::Vector3d::Zero()), InputError);
}

// the simulated robot: MuJoCo's force and torque sensors at site ft_frame
class SimWristTest : public ::testing::Test {
 protected:
  SimWristTest()
      : model_(sim::load_scene_model(testing::plain_scene())),
        world_(model_),
        site_(model_->id(mjOBJ_SITE, "ft_frame")),
        arm_base_(model_->id(mjOBJ_BODY, "pa10_base")),
        gripper_(model_->id(mjOBJ_BODY, "gripper_base")) {}
  void TearDown() override { EXPECT_EQ(world_.warning_count(), 0); }

  Eigen::Isometry3d base_T_sensor() const { return world_.body_pose(arm_base_).inverse() * world_.site_pose(site_); }
  hal::Wrench read() const {
    const sim::RawWrench raw = world_.wrist_wrench();
    return {hal::Time(world_.time()), raw.force, raw.torque};
  }
  // the arm at rest at `arm` (the servos hold it; no commands)
  void rest_at(const Eigen::VectorXd& arm) {
    world_.set_start(Eigen::Vector3d::Zero(), arm, 0.04);
    world_.advance(0.5);
  }
  // `n` control cycles of 2 ms; returns the readings
  std::vector<hal::Wrench> sample(int n) {
    std::vector<hal::Wrench> samples;
    for (int i = 0; i < n; ++i) {
      world_.advance(0.002);
      samples.push_back(read());
    }
    return samples;
  }
  hal::Wrench process(WrenchProcessor& p, int n) {
    hal::Wrench out;
    for (int i = 0; i < n; ++i) {
      world_.advance(0.002);
      out = p.update(read(), base_T_sensor(), Eigen::Vector3d::Zero());  // at rest
    }
    return out;
  }

  std::shared_ptr<const sim::Model> model_;
  sim::RobotWorld world_;
  int site_;
  int arm_base_;
  int gripper_;
  Eigen::VectorXd first_ = (Eigen::VectorXd(7) << 0.0, 0.5, 0.0, 1.2, 0.0, 1.0, 0.0).finished();
  Eigen::VectorXd second_ = (Eigen::VectorXd(7) << 1.2, 0.3, -0.5, 1.5, 0.8, -0.9, 1.2).finished();
};

TEST_F(SimWristTest, ToolLoadMatchesTheModelsGripperSubtree) {
  const mjModel* m = model_->get();
  for (const double width : {0.0, 0.04, 0.1}) {
    world_.set_start(Eigen::Vector3d::Zero(), first_, width);
    const mjData* d = world_.data().get();
    const Eigen::Isometry3d site = world_.site_pose(site_);
    const Eigen::Vector3d com_world(d->subtree_com[3 * gripper_], d->subtree_com[3 * gripper_ + 1],
                                    d->subtree_com[3 * gripper_ + 2]);
    const RigidLoad tool = librarian_tool_load();
    EXPECT_NEAR(tool.mass, m->body_subtreemass[gripper_], 1e-9);
    EXPECT_LT((tool.center_of_mass - site.inverse() * com_world).norm(), 1e-9) << "gripper width " << width;
  }
}

TEST_F(SimWristTest, ReadsTheSupportOfTheToolOnIt) {
  // MuJoCo reports the wrench the parent (the sensor body) exerts on gripper_base's subtree:
  // at rest it holds the tool up, against gravity, whatever the orientation
  const RigidLoad tool = librarian_tool_load();
  for (const Eigen::VectorXd& arm : {first_, second_}) {
    rest_at(arm);
    const hal::Wrench w = read();
    const Eigen::Matrix3d r = base_T_sensor().linear();
    const Eigen::Vector3d support = -tool.mass * kGravity;  // up
    EXPECT_LT((r * w.force - support).norm(), 0.01) << (r * w.force).transpose();
    EXPECT_LT((w.torque - tool.center_of_mass.cross(r.transpose() * support)).norm(), 1e-3);
    EXPECT_EQ(WrenchProcessingOptions{}.convention, ReadingConvention::sensor_on_tool);
  }
}

TEST_F(SimWristTest, TareInOnePostureCompensatesInAnother) {
  WrenchProcessor p(tool_options());
  rest_at(first_);
  p.tare(sample(100), base_T_sensor().linear());
  // MuJoCo's sensor has no offset: the tare finds only the model's small residuals
  EXPECT_LT(p.offset().force.norm(), 0.05);
  EXPECT_LT(p.offset().torque.norm(), 0.005);
  rest_at(second_);
  const hal::Wrench raw = read();
  const hal::Wrench out = process(p, 150);
  EXPECT_GT((raw.force - p.offset().force).norm(), 5.0);  // the tool's weight, in another direction
  EXPECT_LT(out.force.norm(), 0.2) << out.force.transpose();
  EXPECT_LT(out.torque.norm(), 0.02) << out.torque.transpose();
}

TEST_F(SimWristTest, MeasuresAnExternalForceOnTheGripper) {
  WrenchProcessor p(tool_options());
  rest_at(first_);
  p.tare(sample(100), base_T_sensor().linear());
  rest_at(second_);
  // xfrc_applied acts at the body's centre of mass, in the world frame (test only)
  const Eigen::Vector3d force_world(6.0, -4.0, 8.0);
  mjData* d = world_.data().get();
  for (int i = 0; i < 3; ++i) d->xfrc_applied[6 * gripper_ + i] = force_world[i];
  const hal::Wrench out = process(p, 300);  // the servo takes up the push, then all is still
  const Eigen::Isometry3d world_T_sensor = world_.site_pose(site_);
  const Eigen::Vector3d expected_force = world_T_sensor.linear().transpose() * force_world;
  const Eigen::Vector3d com(d->xipos[3 * gripper_], d->xipos[3 * gripper_ + 1], d->xipos[3 * gripper_ + 2]);
  const Eigen::Vector3d expected_torque =
      world_T_sensor.linear().transpose() * (com - world_T_sensor.translation()).cross(force_world);
  EXPECT_LT((out.force - expected_force).norm(), 0.03 * force_world.norm())
      << out.force.transpose() << " vs " << expected_force.transpose();
  EXPECT_LT((out.torque - expected_torque).norm(), 0.03 * expected_torque.norm() + 0.01)
      << out.torque.transpose() << " vs " << expected_torque.transpose();
}

TEST_F(SimWristTest, APushAlongTheToolAxisReadsNegativeZ) {
  // the tool tip pushed forward into a wall: the wall pushes back along -z of the sensor
  WrenchProcessor p(tool_options());
  rest_at(second_);
  p.tare(sample(100), base_T_sensor().linear());
  const Eigen::Vector3d back = -world_.site_pose(site_).linear().col(2) * 5.0;
  mjData* d = world_.data().get();
  for (int i = 0; i < 3; ++i) d->xfrc_applied[6 * gripper_ + i] = back[i];
  const hal::Wrench out = process(p, 300);
  EXPECT_NEAR(out.force.z(), -5.0, 0.15);
  EXPECT_LT(out.force.head<2>().norm(), 0.15);
}

}  // namespace
}  // namespace librarian::controllers

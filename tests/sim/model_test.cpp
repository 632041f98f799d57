#include "librarian/sim/model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "librarian/common/error.h"
#include "support/paths.h"

namespace librarian::sim {
namespace {

using ::testing::HasSubstr;

constexpr const char* kPendulum = R"(
<mujoco>
  <include file="Parts/Arm.xml"/>
  <worldbody><geom type="plane" size="1 1 0.1"/></worldbody>
</mujoco>)";
constexpr const char* kArm = R"(
<mujoco>
  <worldbody>
    <body name="arm" pos="0 0 1"><joint name="hinge" axis="0 1 0"/><geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02"/></body>
  </worldbody>
</mujoco>)";

TEST(ModelTest, LoadsFromMemoryWithIncludes) {
  // VFS names lose their path and case, as MuJoCo 2.2.2 looks them up
  const auto model = Model::from_xml("main.xml", kPendulum, {{"arm.xml", kArm}}, "test model");
  EXPECT_EQ(model->get()->njnt, 1);
  EXPECT_EQ(model->id(mjOBJ_BODY, "arm"), 1);
  Data data(model);
  for (int i = 0; i < 100; ++i) mj_step(model->get(), data.get());
  EXPECT_EQ(data.warning_count(), 0);
}

TEST(ModelTest, BrokenModelNamesTheSourceAndMujocosReason) {
  try {
    Model::from_xml("main.xml", "<mujoco><worldbody><geom type='box'/></worldbdy></mujoco>", {}, "scene.xml");
    FAIL() << "a broken model must throw";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("scene.xml: MuJoCo cannot load the model"));
  }
  EXPECT_THROW(Model::from_xml("main.xml", kPendulum, {}, "no include"), InputError);
}

TEST(ModelTest, FilesFromDiskAndUnknownNames) {
  const auto robot = Model::from_file(testing::source_dir() / "models/librarian_robot.xml");
  EXPECT_GE(robot->id(mjOBJ_CAMERA, "camera_left"), 0);
  EXPECT_THAT([&] { robot->id(mjOBJ_SITE, "nowhere"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("no site named 'nowhere'")));
  EXPECT_THAT([] { Model::from_file("/nonexistent/model.xml"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("/nonexistent/model.xml: no such model file")));
}

}  // namespace
}  // namespace librarian::sim

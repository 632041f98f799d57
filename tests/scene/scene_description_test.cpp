#include "librarian/scene/scene_description.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "librarian/common/error.h"
#include "librarian/common/units.h"
#include "librarian/scene/mjcf_writer.h"
#include "support/paths.h"

namespace librarian::scene {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

std::string error_of(const std::string& yaml) {
  try {
    load_scene_string(yaml, "test.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SceneDescriptionTest, BuiltInDefaultEqualsTheFileInScenes) {
  const SceneDescription built_in = load_scene_string(default_scene_yaml(), "built-in");
  const SceneDescription file = load_scene_file(testing::source_dir() / "scenes/default.yaml");
  EXPECT_EQ(built_in.name, "default");
  EXPECT_EQ(world_mjcf(file), world_mjcf(built_in));  // the same world, to the byte
  EXPECT_EQ(built_in.camera.width, 640);
  EXPECT_EQ(built_in.camera.height, 240);
  ASSERT_TRUE(built_in.library.has_value());  // one UJI bookcase
  EXPECT_EQ(built_in.library->bookcases().size(), 1u);
  EXPECT_FALSE(built_in.has_shelf);
  EXPECT_NEAR(built_in.robot.arm[1], units::radians(30.0), 1e-12);  // degrees in the file, radians inside
}

TEST(SceneDescriptionTest, NoFileMeansTheBuiltInDefault) {
  EXPECT_EQ(world_mjcf(load_scene_or_default(std::nullopt)),
            world_mjcf(load_scene_string(default_scene_yaml(), "built-in")));
  const std::filesystem::path plain = testing::source_dir() / "scenes/vision/dim_light.yaml";
  EXPECT_EQ(world_mjcf(load_scene_or_default(plain)), world_mjcf(load_scene_file(plain)));
  EXPECT_THROW(load_scene_or_default(std::filesystem::path("no/such/scene.yaml")), InputError);
}

TEST(SceneDescriptionTest, PlainShelfSceneHasBoxesAndNoBooks) {
  const SceneDescription plain = testing::plain_scene();
  EXPECT_TRUE(plain.has_shelf);
  EXPECT_FALSE(plain.library.has_value());
  EXPECT_GE(plain.shelf.boxes.size(), 3u);
}

TEST(SceneDescriptionTest, EmptyMappingsTakeDefaults) {
  const SceneDescription scene = load_scene_string("name: bare\n", "bare.yaml");
  EXPECT_EQ(scene.shelf.boards, 5);
  EXPECT_EQ(scene.lights.size(), 1u);
  EXPECT_EQ(scene.source, "bare.yaml");
}

TEST(SceneDescriptionTest, BoardsAreEvenlySpaced) {
  const SceneDescription scene = load_scene_string("shelf: {height: 2.08, boards: 4, board_thickness: 0.02}\n", "s");
  EXPECT_NEAR(scene.board_top(0), 0.10, 1e-12);
  EXPECT_NEAR(scene.board_top(1) - scene.board_top(0), 0.5, 1e-12);
}

TEST(SceneDescriptionTest, UnknownKeyNamesKeyAndLine) {
  EXPECT_THAT(error_of("name: x\nshelf:\n  width: 1.0\n  colour: [1, 0, 0]\n"),
              AllOf(HasSubstr("test.yaml:4:"), HasSubstr("unknown key 'shelf.colour'")));
  EXPECT_THAT(error_of("nmae: x\n"), AllOf(HasSubstr("test.yaml:1:"), HasSubstr("unknown key 'nmae'")));
}

TEST(SceneDescriptionTest, WrongTypesAreNamed) {
  EXPECT_THAT(error_of("camera: {width: big}\n"), HasSubstr("camera.width: expected an integer"));
  EXPECT_THAT(error_of("robot: {arm: [1, 2, 3]}\n"), HasSubstr("robot.arm: expected a list of 7 numbers"));
  EXPECT_THAT(error_of("shelf: [1, 2]\n"), HasSubstr("shelf: expected a mapping"));
}

TEST(SceneDescriptionTest, ImpossibleSizesAreRejected) {
  EXPECT_THAT(error_of("shelf: {depth: -0.3}\n"), HasSubstr("shelf.depth: value -0.3 is outside"));
  EXPECT_THAT(error_of("camera: {width: 0}\n"), HasSubstr("camera.width"));
  // the off-screen buffer holds the full read-out
  EXPECT_THAT(error_of("camera: {width: 4096, full_readout_factor: 4}\n"), HasSubstr("camera.full_readout_factor"));
  EXPECT_THAT(error_of("camera: {full_readout_factor: 0}\n"), HasSubstr("camera.full_readout_factor"));
  EXPECT_EQ(
      load_scene_string("camera: {width: 2048, height: 960, full_readout_factor: 4}\n", "s").camera.full_readout_factor,
      4);
  EXPECT_THAT(error_of("shelf: {height: 0.5, boards: 10}\n"), HasSubstr("shelf.boards"));
}

TEST(SceneDescriptionTest, BoxesThatDoNotFitAreRejectedWithTheirIndex) {
  EXPECT_THAT(error_of("shelf:\n  width: 1.0\n  boxes:\n    - {board: 0, offset: 0.9, size: [0.2, 0.2, 0.2]}\n"),
              AllOf(HasSubstr("test.yaml:4:"), HasSubstr("shelf.boxes[0].offset"), HasSubstr("does not fit")));
  EXPECT_THAT(error_of("shelf:\n  boxes:\n    - {board: 9}\n"), HasSubstr("shelf.boxes[0].board"));
  EXPECT_THAT(error_of("shelf:\n  boxes:\n    - {size: [0.1, 0.2, 0.9]}\n"), HasSubstr("taller than the space"));
  EXPECT_THAT(error_of("shelf:\n  boxes:\n    - {name: a}\n    - {name: a, offset: 0.3}\n"),
              HasSubstr("'a' is used by another box"));
}

TEST(SceneDescriptionTest, PhysicsSleepsByDefaultAndCentresOnTheViewUnlessTold) {
  const std::string library =
      "library: {buildings: [{id: b, floors: [{id: f, bookcases: [{id: A, pose: [1, 0, 0]}]}]}]}\n";
  const SceneDescription plain = load_scene_string(library, "test.yaml");
  EXPECT_TRUE(plain.physics.sleep);
  EXPECT_FALSE(plain.physics.centre.has_value());
  EXPECT_EQ(plain.physics.centre_or({1, 2, 3}), (std::array<double, 3>{1, 2, 3}));
  const SceneDescription told =
      load_scene_string(library + "physics: {sleep: false, centre: [1.2, 0.5, 0.9]}\n", "test.yaml");
  EXPECT_FALSE(told.physics.sleep);
  EXPECT_EQ(told.physics.centre_or({1, 2, 3}), (std::array<double, 3>{1.2, 0.5, 0.9}));
  EXPECT_THAT(error_of(library + "physics: {centre: [1, 2]}\n"), HasSubstr("physics.centre"));
  EXPECT_THAT(error_of(library + "physics: {sleep: maybe}\n"), HasSubstr("physics.sleep"));
}

TEST(SceneDescriptionTest, BookSettingsWithoutALibraryNameTheirKey) {
  EXPECT_THAT(error_of("name: x\nphysics: {dynamic: none}\n"),
              AllOf(HasSubstr("test.yaml:2:"), HasSubstr("physics: needs a library")));
}

TEST(SceneDescriptionTest, RepeatedAndNonWordKeysAreErrors) {
  EXPECT_THAT(error_of("camera: {width: 640, width: 320}\n"), HasSubstr("key 'camera.width' appears twice"));
  EXPECT_THAT(error_of("[a, b]: 1\n"), HasSubstr("a key must be a plain word"));
}

TEST(SceneDescriptionTest, NamesGoIntoMjcfSoTheyArePlainWords) {
  EXPECT_THAT(error_of("name: 'a\"b'\n"), HasSubstr("may hold only letters, digits"));
  EXPECT_THAT(error_of("shelf:\n  boxes:\n    - {name: '<geom/>'}\n"), HasSubstr("shelf.boxes[0].name"));
}

TEST(SceneDescriptionTest, BoxesMayNotOverlapOrHitThePanels) {
  EXPECT_THAT(error_of("shelf:\n  boxes:\n    - {name: a, offset: 0.1, size: [0.2, 0.2, 0.2]}\n"
                       "    - {name: b, offset: 0.2, size: [0.2, 0.2, 0.2]}\n"),
              HasSubstr("overlaps box 'a'"));
  // the top board has the top panel above it: 0.02 m less room than the others
  const std::string tall = "shelf:\n  boxes:\n    - {board: BOARD, size: [0.1, 0.2, 0.36]}\n";
  EXPECT_EQ(error_of(std::regex_replace(tall, std::regex("BOARD"), "3")), "(no error)");
  EXPECT_THAT(error_of(std::regex_replace(tall, std::regex("BOARD"), "4")),
              HasSubstr("taller than the space above board 4"));
  EXPECT_THAT(error_of("shelf:\n  boxes:\n    - {size: [0.1, 0.28, 0.2]}\n"), HasSubstr("deeper than the shelf"));
}

TEST(SceneDescriptionTest, WristSensorDefaultsAreJr3Class) {
  const SceneDescription scene = load_scene_string("name: bare\n", "bare.yaml");
  const WristSensorSettings& sensor = scene.sensor;
  EXPECT_EQ(sensor.force_noise, 0.05);
  EXPECT_EQ(sensor.torque_noise, 0.003);
  EXPECT_EQ(sensor.force_bias, 2.0);
  EXPECT_EQ(sensor.torque_bias, 0.12);
  EXPECT_EQ(sensor.force_drift, 0.01);
  EXPECT_EQ(sensor.torque_drift, 0.0006);
  EXPECT_EQ(sensor.force_range, 200.0);
  EXPECT_EQ(sensor.torque_range, 12.0);
  // the built-in scene has no sensor key: the same defaults
  EXPECT_EQ(load_scene_string(default_scene_yaml(), "built-in").sensor.force_noise, 0.05);
}

TEST(SceneDescriptionTest, WristSensorSettingsAreRead) {
  const SceneDescription scene = load_scene_string(
      "sensor:\n  force_noise: 0.1\n  torque_noise: 0.005\n  force_bias: 0\n  torque_bias: 0.5\n"
      "  force_drift: 0.02\n  torque_drift: 0.001\n  force_range: 100\n  torque_range: 5\n",
      "sensor.yaml");
  EXPECT_EQ(scene.sensor.force_noise, 0.1);
  EXPECT_EQ(scene.sensor.torque_noise, 0.005);
  EXPECT_EQ(scene.sensor.force_bias, 0.0);
  EXPECT_EQ(scene.sensor.torque_bias, 0.5);
  EXPECT_EQ(scene.sensor.force_drift, 0.02);
  EXPECT_EQ(scene.sensor.torque_drift, 0.001);
  EXPECT_EQ(scene.sensor.force_range, 100.0);
  EXPECT_EQ(scene.sensor.torque_range, 5.0);
  // a partial mapping keeps the other defaults
  const SceneDescription partial = load_scene_string("sensor: {force_noise: 0}\n", "partial.yaml");
  EXPECT_EQ(partial.sensor.force_noise, 0.0);
  EXPECT_EQ(partial.sensor.force_bias, 2.0);
}

TEST(SceneDescriptionTest, BadWristSensorValuesNameTheirKey) {
  EXPECT_THAT(error_of("name: x\nsensor:\n  force_noise: -0.05\n"),
              AllOf(HasSubstr("test.yaml:3:"), HasSubstr("sensor.force_noise: value -0.05 is outside")));
  EXPECT_THAT(error_of("sensor: {torque_drift: .nan}\n"), HasSubstr("sensor.torque_drift: expected a number"));
  EXPECT_THAT(error_of("sensor: {force_range: 0}\n"), HasSubstr("sensor.force_range: must be greater than 0"));
  EXPECT_THAT(error_of("sensor: {torque_range: -12}\n"), HasSubstr("sensor.torque_range"));
  EXPECT_THAT(error_of("sensor: {noise: 0.1}\n"), HasSubstr("unknown key 'sensor.noise'"));
  EXPECT_THAT(error_of("sensor: [1, 2]\n"), HasSubstr("sensor: expected a mapping"));
}

TEST(SceneDescriptionTest, PeopleWalkTheirPaths) {
  const SceneDescription scene = load_scene_string(
      "people:\n  - {path: [[0, 1], [3, 1], [3, 2]], speed: 1.1, pause: 0.5, start: 2}\n  - {path: [[0, 0], [1, 0]]}\n",
      "people.yaml");
  ASSERT_EQ(scene.people.size(), 2u);
  EXPECT_EQ(scene.people[0].path.size(), 3u);
  EXPECT_EQ(scene.people[0].path[1][0], 3.0);
  EXPECT_EQ(scene.people[0].speed, 1.1);
  EXPECT_EQ(scene.people[0].pause, 0.5);
  EXPECT_EQ(scene.people[0].start, 2.0);
  EXPECT_EQ(scene.people[1].speed, Person{}.speed);
  EXPECT_TRUE(load_scene_string("name: bare\n", "bare.yaml").people.empty());
}

TEST(SceneDescriptionTest, BadPeopleNameTheirKey) {
  EXPECT_THAT(error_of("people:\n  - {path: [[0, 1]]}\n"), HasSubstr("people[0].path: expected a list of at least 2"));
  EXPECT_THAT(error_of("people:\n  - {path: [[0, 1], [0]]}\n"), HasSubstr("each point is [x, y]"));
  EXPECT_THAT(error_of("people:\n  - {path: [[0, 1], [0, 1]]}\n"), HasSubstr("shorter than 0.1 m"));
  EXPECT_THAT(error_of("people:\n  - {path: [[0, 1], [2, 1]], speed: 0}\n"), HasSubstr("people[0].speed"));
  EXPECT_THAT(error_of("people:\n  - {path: [[0, 1], [2, 1]], start: 3}\n"), HasSubstr("people[0].start"));
  EXPECT_THAT(error_of("people:\n  - {path: [[0, 1], [2, 1]], pace: 1}\n"), HasSubstr("unknown key"));
}

TEST(SceneDescriptionTest, CameraArrivalAndOdometryErrorsHaveRealisticDefaults) {
  const SceneDescription scene = load_scene_string("name: bare\n", "bare.yaml");
  EXPECT_EQ(scene.camera.errors.focal, 0.003);
  EXPECT_EQ(scene.camera.errors.principal_point, 1.0);
  EXPECT_EQ(scene.camera.errors.disparity, 0.1);
  EXPECT_EQ(scene.camera.errors.hand_eye_position, 0.001);
  EXPECT_EQ(scene.camera.errors.hand_eye_rotation, 0.2);
  EXPECT_EQ(scene.camera.errors.noise, 1.5);
  EXPECT_EQ(scene.camera.errors.blur, 0.5);
  EXPECT_EQ(scene.robot.arrival.position, 0.03);
  EXPECT_NEAR(scene.robot.arrival.yaw, units::radians(3.0), 1e-15);
  EXPECT_EQ(scene.robot.arrival.camera_height, 0.01);
  EXPECT_EQ(scene.robot.odometry.scale, 0.01);
  EXPECT_EQ(scene.robot.odometry.position_walk, 0.003);
  EXPECT_NEAR(scene.robot.odometry.yaw_walk, units::radians(0.3), 1e-15);
}

TEST(SceneDescriptionTest, CameraArrivalAndOdometryErrorsAreReadInDegreesWhereAngles) {
  const SceneDescription scene = load_scene_string(
      "camera:\n  errors: {focal: 0.01, principal_point: 2, disparity: 0.3, hand_eye_position: 0.002, "
      "hand_eye_rotation: 0.5,"
      " noise: 0, blur: 1}\n"
      "robot:\n  arrival: {position: 0.05, yaw: 5, camera_height: 0}\n  odometry: {scale: 0.02, yaw_walk: 1}\n",
      "errors.yaml");
  EXPECT_EQ(scene.camera.errors.focal, 0.01);
  EXPECT_EQ(scene.camera.errors.principal_point, 2.0);
  EXPECT_EQ(scene.camera.errors.disparity, 0.3);
  EXPECT_EQ(scene.camera.errors.hand_eye_position, 0.002);
  EXPECT_EQ(scene.camera.errors.hand_eye_rotation, 0.5);  // degrees, as the struct keeps them
  EXPECT_EQ(scene.camera.errors.noise, 0.0);
  EXPECT_EQ(scene.camera.errors.blur, 1.0);
  EXPECT_EQ(scene.camera.width, 640);  // the other camera keys keep their defaults
  EXPECT_EQ(scene.robot.arrival.position, 0.05);
  EXPECT_NEAR(scene.robot.arrival.yaw, units::radians(5.0), 1e-15);
  EXPECT_EQ(scene.robot.arrival.camera_height, 0.0);
  EXPECT_EQ(scene.robot.odometry.scale, 0.02);
  EXPECT_EQ(scene.robot.odometry.position_walk, 0.003);
  EXPECT_NEAR(scene.robot.odometry.yaw_walk, units::radians(1.0), 1e-15);
}

TEST(SceneDescriptionTest, BadErrorSettingsNameTheirKey) {
  EXPECT_THAT(error_of("camera:\n  errors:\n    noise: -1\n"),
              AllOf(HasSubstr("test.yaml:3:"), HasSubstr("camera.errors.noise: value -1 is outside")));
  EXPECT_THAT(error_of("camera: {errors: {focal: 0.5}}\n"), HasSubstr("camera.errors.focal"));
  EXPECT_THAT(error_of("camera: {errors: {gain: 1}}\n"), HasSubstr("unknown key 'camera.errors.gain'"));
  EXPECT_THAT(error_of("robot: {arrival: {yaw: 20}}\n"), HasSubstr("robot.arrival.yaw"));
  EXPECT_THAT(error_of("robot: {odometry: {scale: .nan}}\n"), HasSubstr("robot.odometry.scale: expected a number"));
  EXPECT_THAT(error_of("robot: {odometry: [1]}\n"), HasSubstr("robot.odometry: expected a mapping"));
}

TEST(SceneDescriptionTest, MissingAndMalformedFiles) {
  EXPECT_THAT([] { load_scene_file("/tmp"); }, ::testing::ThrowsMessage<InputError>(HasSubstr("is a folder")));
  EXPECT_THROW(load_scene_file("/nonexistent/scene.yaml"), InputError);
  testing::TempDir dir("scene");
  const auto path = dir.path() / "broken.yaml";
  std::ofstream(path) << "name: x\nshelf: {width: 1.0\n";
  try {
    load_scene_file(path);
    FAIL() << "malformed YAML must throw";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr(path.string()), HasSubstr("YAML syntax error")));
  }
}

}  // namespace
}  // namespace librarian::scene

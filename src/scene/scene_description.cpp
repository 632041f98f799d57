#include "librarian/scene/scene_description.h"

#include <algorithm>
#include <cmath>

#include "librarian/common/embedded_resources.h"
#include "librarian/common/error.h"
#include "librarian/common/units.h"
#include "librarian/common/yaml_fields.h"

namespace librarian::scene {
namespace {

constexpr double kDegree = units::kRadiansPerDegree;
constexpr double kPlinth = 0.08;  // height of the bottom board's underside

template <size_t N>
std::array<double, N> degrees_to_radians(std::array<double, N> values) {
  for (double& v : values) v *= kDegree;
  return values;
}

std::array<double, 3> read_color(const YamlFields& fields, const std::array<double, 3>& fallback) {
  const auto color = fields.numbers<3>("color", fallback);
  for (double c : color) fields.check_range("color", c, 0.0, 1.0);
  return color;
}

CameraErrors read_camera_errors(const YamlFields& fields) {
  fields.allow_only(
      {"focal", "principal_point", "disparity", "hand_eye_position", "hand_eye_rotation", "noise", "blur"});
  CameraErrors errors;
  errors.focal = fields.number_in("focal", errors.focal, 0.0, 0.1);
  errors.principal_point = fields.number_in("principal_point", errors.principal_point, 0.0, 20.0);
  errors.disparity = fields.number_in("disparity", errors.disparity, 0.0, 5.0);
  errors.hand_eye_position = fields.number_in("hand_eye_position", errors.hand_eye_position, 0.0, 0.05);
  errors.hand_eye_rotation = fields.number_in("hand_eye_rotation", errors.hand_eye_rotation, 0.0, 5.0);
  errors.noise = fields.number_in("noise", errors.noise, 0.0, 50.0);
  errors.blur = fields.number_in("blur", errors.blur, 0.0, 5.0);
  return errors;
}

CameraSettings read_camera(const YamlFields& fields) {
  fields.allow_only({"width", "height", "full_readout_factor", "errors"});
  CameraSettings camera;
  camera.errors = read_camera_errors(fields.mapping("errors"));
  camera.width = fields.integer_in("width", camera.width, 16, 4096);
  camera.height = fields.integer_in("height", camera.height, 16, 4096);
  camera.full_readout_factor = fields.integer_in("full_readout_factor", camera.full_readout_factor, 1, 4);
  // the off-screen buffer holds the full read-out; past 8192 px GL drivers refuse it
  constexpr int kLargestBuffer = 8192;
  if (std::max(camera.width, camera.height) * camera.full_readout_factor > kLargestBuffer) {
    fields.fail("full_readout_factor", "the full read-out, " +
                                           std::to_string(camera.width * camera.full_readout_factor) + "x" +
                                           std::to_string(camera.height * camera.full_readout_factor) +
                                           ", is larger than " + std::to_string(kLargestBuffer) + " px a side");
  }
  return camera;
}

ArrivalErrors read_arrival(const YamlFields& fields) {
  fields.allow_only({"position", "yaw", "camera_height"});
  ArrivalErrors arrival;
  arrival.position = fields.number_in("position", arrival.position, 0.0, 0.1);
  arrival.yaw = fields.number_in("yaw", arrival.yaw / kDegree, 0.0, 10.0) * kDegree;
  arrival.camera_height = fields.number_in("camera_height", arrival.camera_height, 0.0, 0.05);
  return arrival;
}

OdometryErrors read_odometry(const YamlFields& fields) {
  fields.allow_only({"scale", "position_walk", "yaw_walk"});
  OdometryErrors odometry;
  odometry.scale = fields.number_in("scale", odometry.scale, 0.0, 0.2);
  odometry.position_walk = fields.number_in("position_walk", odometry.position_walk, 0.0, 0.1);
  odometry.yaw_walk = fields.number_in("yaw_walk", odometry.yaw_walk / kDegree, 0.0, 5.0) * kDegree;
  return odometry;
}

RobotStart read_robot(const YamlFields& fields) {
  fields.allow_only({"base", "arm", "gripper_width", "view", "arrival", "odometry"});
  RobotStart robot;
  const auto base = fields.numbers<3>("base", {0.0, 0.0, 0.0});
  robot.base = {base[0], base[1], base[2] * kDegree};
  robot.arm = degrees_to_radians(fields.numbers<7>("arm", {0, 30, 0, 70, 0, 60, 0}));
  robot.gripper_width = fields.number_in("gripper_width", robot.gripper_width, 0.0, 0.1);
  const YamlFields view = fields.mapping("view");
  view.allow_only({"target", "distance"});
  robot.view.target = view.numbers<3>("target", robot.view.target);
  robot.view.distance = view.number_in("distance", robot.view.distance, 0.1, 1.5);
  robot.arrival = read_arrival(fields.mapping("arrival"));
  robot.odometry = read_odometry(fields.mapping("odometry"));
  return robot;
}

ShelfBox read_box(const YamlFields& fields, const Shelf& shelf, size_t index) {
  fields.allow_only({"name", "board", "offset", "size", "color"});
  ShelfBox box;
  box.name = fields.plain_name("name", "box" + std::to_string(index));
  box.board = fields.integer("board", 0);
  fields.check_range("board", box.board, 0, shelf.boards - 1);
  box.offset = fields.number("offset", 0.0);
  box.size = fields.numbers<3>("size", box.size);
  for (double s : box.size) fields.check_range("size", s, 0.005, 5.0);
  box.color = read_color(fields, box.color);
  const double inner_width = shelf.width - 2.0 * shelf.board_thickness;
  if (box.offset < 0.0 || box.offset + box.size[0] > inner_width + 1e-9) {
    fields.fail("offset", "the box (" + std::to_string(box.size[0]) + " m wide at offset " +
                              std::to_string(box.offset) + ") does not fit the shelf's inner width " +
                              std::to_string(inner_width) + " m");
  }
  // boxes stand 1 cm behind the front edge, in front of the back panel
  if (box.size[1] > shelf.depth - shelf.board_thickness - 0.01) {
    fields.fail("size", "the box is deeper than the shelf");
  }
  // the top board has the top panel above it; the others the next board
  const double spacing = (shelf.height - kPlinth) / shelf.boards;
  const double clearance = spacing - shelf.board_thickness * (box.board == shelf.boards - 1 ? 2 : 1);
  if (box.size[2] > clearance) {
    fields.fail("size", "the box is taller than the space above board " + std::to_string(box.board) + " (" +
                            std::to_string(clearance) + " m)");
  }
  return box;
}

Shelf read_shelf(const YamlFields& fields) {
  fields.allow_only({"position", "yaw", "width", "depth", "height", "boards", "board_thickness", "color", "boxes"});
  Shelf shelf;
  shelf.position = fields.numbers<2>("position", shelf.position);
  shelf.yaw = fields.number("yaw", -90.0) * kDegree;
  shelf.width = fields.number_in("width", shelf.width, 0.2, 5.0);
  shelf.depth = fields.number_in("depth", shelf.depth, 0.1, 1.0);
  shelf.height = fields.number_in("height", shelf.height, 0.3, 3.0);
  shelf.boards = fields.integer_in("boards", shelf.boards, 1, 12);
  shelf.board_thickness = fields.number_in("board_thickness", shelf.board_thickness, 0.005, 0.05);
  if ((shelf.height - kPlinth) / shelf.boards < 0.1) {
    fields.fail("boards", "boards closer than 0.1 m apart leave no room for anything");
  }
  shelf.color = read_color(fields, shelf.color);
  const auto boxes = fields.sequence("boxes");
  for (size_t i = 0; i < boxes.size(); ++i) {
    ShelfBox box = read_box(boxes[i], shelf, i);
    for (const ShelfBox& other : shelf.boxes) {
      if (other.name == box.name) boxes[i].fail("name", "'" + box.name + "' is used by another box");
      const bool overlap = other.board == box.board && box.offset < other.offset + other.size[0] &&
                           other.offset < box.offset + box.size[0];
      if (overlap)
        boxes[i].fail("offset", "the box overlaps box '" + other.name + "' on board " + std::to_string(box.board));
    }
    shelf.boxes.push_back(std::move(box));
  }
  return shelf;
}

Light read_light(const YamlFields& fields) {
  fields.allow_only({"position", "direction", "diffuse", "ambient", "directional", "cast_shadow"});
  Light light;
  light.position = fields.numbers<3>("position", light.position);
  light.direction = fields.numbers<3>("direction", light.direction);
  const auto& d = light.direction;
  if (std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) < 1e-9) fields.fail("direction", "is zero");
  light.diffuse = fields.number_in("diffuse", light.diffuse, 0.0, 1.0);
  light.ambient = fields.number_in("ambient", light.ambient, 0.0, 1.0);
  light.directional = fields.boolean("directional", light.directional);
  light.cast_shadow = fields.boolean("cast_shadow", light.cast_shadow);
  return light;
}

Person read_person(const YamlFields& fields) {
  fields.allow_only({"path", "speed", "pause", "start", "radius", "keep_away", "patience"});
  Person person;
  const YAML::Node path = fields.node()["path"];
  if (!path.IsSequence() || path.size() < 2) fields.fail("path", "expected a list of at least 2 [x, y] points");
  double length = 0.0;
  for (const auto& point : path) {
    std::array<double, 2> p{};
    if (!point.IsSequence() || point.size() != 2 || !YAML::convert<double>::decode(point[0], p[0]) ||
        !YAML::convert<double>::decode(point[1], p[1])) {
      fields.fail("path", "each point is [x, y], two numbers");
    }
    if (!person.path.empty()) length += std::hypot(p[0] - person.path.back()[0], p[1] - person.path.back()[1]);
    person.path.push_back(p);
  }
  if (length < 0.1) fields.fail("path", "is shorter than 0.1 m");
  const double speed = fields.number_in("speed", person.speed, 0.0, 2.0);
  if (speed <= 0.0) fields.fail("speed", "must be more than 0 m/s");
  person.speed = speed;
  person.pause = fields.number_in("pause", person.pause, 0.0, 60.0);
  person.start = fields.number_in("start", person.start, 0.0, length);
  person.radius = fields.number_in("radius", person.radius, 0.1, 0.5);
  person.keep_away = fields.number_in("keep_away", person.keep_away, 0.0, 3.0);
  person.patience = fields.number_in("patience", person.patience, 0.0, 60.0);
  return person;
}

PhysicsSettings read_physics(const YamlFields& fields, const std::optional<library::LibraryDescription>& library) {
  fields.allow_only({"dynamic", "dynamic_radius", "collision_radius", "sleep", "centre"});
  PhysicsSettings physics;
  physics.sleep = fields.boolean("sleep", physics.sleep);
  if (fields.has("centre")) physics.centre = fields.numbers<3>("centre", std::array<double, 3>{});
  physics.dynamic_radius = fields.number_in("dynamic_radius", physics.dynamic_radius, 0.0, 1e9);
  physics.collision_radius = fields.number_in("collision_radius", physics.collision_radius, 0.0, 1e9);
  if (!fields.has("dynamic")) return physics;
  const YAML::Node dynamic = fields.node()["dynamic"];
  if (dynamic.IsScalar() && (dynamic.Scalar() == "all" || dynamic.Scalar() == "none")) {
    physics.all_dynamic = dynamic.Scalar() == "all";
    return physics;
  }
  if (!dynamic.IsSequence()) fields.fail("dynamic", "expected all, none, or a list of bookcase ids");
  physics.all_dynamic = false;
  for (const auto& id : dynamic) {
    if (!id.IsScalar()) fields.fail("dynamic", "expected a list of bookcase ids");
    bool known = false;
    if (library) {
      for (const auto& placed : library->bookcases()) known = known || placed.bookcase->id == id.Scalar();
    }
    if (!known) fields.fail("dynamic", "no bookcase '" + id.Scalar() + "' in the library");
    physics.dynamic_bookcases.push_back(id.Scalar());
  }
  return physics;
}

WristSensorSettings read_sensor(const YamlFields& fields) {
  fields.allow_only({"force_noise", "torque_noise", "force_bias", "torque_bias", "force_drift", "torque_drift",
                     "force_range", "torque_range"});
  constexpr double kLargest = 1e9;  // any finite error is allowed; this only bounds typos
  WristSensorSettings sensor;
  sensor.force_noise = fields.number_in("force_noise", sensor.force_noise, 0.0, kLargest);
  sensor.torque_noise = fields.number_in("torque_noise", sensor.torque_noise, 0.0, kLargest);
  sensor.force_bias = fields.number_in("force_bias", sensor.force_bias, 0.0, kLargest);
  sensor.torque_bias = fields.number_in("torque_bias", sensor.torque_bias, 0.0, kLargest);
  sensor.force_drift = fields.number_in("force_drift", sensor.force_drift, 0.0, kLargest);
  sensor.torque_drift = fields.number_in("torque_drift", sensor.torque_drift, 0.0, kLargest);
  sensor.force_range = fields.number_in("force_range", sensor.force_range, 0.0, kLargest);
  sensor.torque_range = fields.number_in("torque_range", sensor.torque_range, 0.0, kLargest);
  // a zero range would saturate every reading to zero
  if (sensor.force_range <= 0.0) fields.fail("force_range", "must be greater than 0");
  if (sensor.torque_range <= 0.0) fields.fail("torque_range", "must be greater than 0");
  return sensor;
}

std::optional<library::LibraryDescription> read_library_key(const YamlFields& root) {
  if (!root.has("library")) return std::nullopt;
  const YAML::Node value = root.node()["library"];
  if (value.IsScalar()) {
    std::filesystem::path file(value.Scalar());
    if (file.is_relative()) file = std::filesystem::path(root.file()).parent_path() / file;
    return library::load_library_file(file);
  }
  return library::read_library(root.mapping("library"));
}

SceneDescription read_scene(const YamlFields& root) {
  root.allow_only(
      {"name", "camera", "robot", "shelf", "lights", "library", "books", "labels", "physics", "sensor", "people"});
  SceneDescription scene;
  scene.source = root.file();
  scene.name = root.plain_name("name", scene.name);
  scene.camera = read_camera(root.mapping("camera"));
  scene.robot = read_robot(root.mapping("robot"));
  scene.library = read_library_key(root);
  scene.has_shelf = !scene.library || root.has("shelf");
  scene.shelf = read_shelf(root.mapping("shelf"));
  scene.books = read_book_parameters(root.mapping("books"));
  scene.labels = read_label_parameters(root.mapping("labels"));
  scene.physics = read_physics(root.mapping("physics"), scene.library);
  scene.sensor = read_sensor(root.mapping("sensor"));
  for (const char* key : {"books", "labels", "physics"}) {
    if (!scene.library && root.has(key)) root.fail(key, "needs a library (the scene has none)");
  }
  for (const YamlFields& light : root.sequence("lights")) scene.lights.push_back(read_light(light));
  for (const YamlFields& person : root.sequence("people")) scene.people.push_back(read_person(person));
  if (scene.lights.empty()) scene.lights.push_back(Light{});
  return scene;
}

}  // namespace

bool PhysicsSettings::is_dynamic(const std::string& bookcase, const std::array<double, 3>& position,
                                 const std::array<double, 3>& view_target) const {
  const bool listed =
      all_dynamic || std::find(dynamic_bookcases.begin(), dynamic_bookcases.end(), bookcase) != dynamic_bookcases.end();
  const double dx = position[0] - view_target[0], dy = position[1] - view_target[1], dz = position[2] - view_target[2];
  return listed && std::sqrt(dx * dx + dy * dy + dz * dz) <= dynamic_radius;
}

bool PhysicsSettings::is_touchable(const std::array<double, 3>& position,
                                   const std::array<double, 3>& view_target) const {
  const double dx = position[0] - view_target[0], dy = position[1] - view_target[1], dz = position[2] - view_target[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz) <= collision_radius;
}

double SceneDescription::board_top(int index) const {
  const double spacing = (shelf.height - kPlinth) / shelf.boards;
  return kPlinth + index * spacing + shelf.board_thickness;
}

SceneDescription load_scene_file(const std::filesystem::path& file) { return read_scene(YamlFields::load_file(file)); }

SceneDescription load_scene_string(const std::string& yaml, const std::string& source_name) {
  return read_scene(YamlFields::load_string(yaml, source_name));
}

std::string default_scene_yaml() { return std::string(resources::default_scene_yaml()); }

SceneDescription load_scene_or_default(const std::optional<std::filesystem::path>& file) {
  return file ? load_scene_file(*file) : load_scene_string(default_scene_yaml(), "built-in default scene");
}

}  // namespace librarian::scene

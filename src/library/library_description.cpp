#include "librarian/library/library_description.h"

#include <cmath>
#include <set>

#include "librarian/common/error.h"
#include "librarian/common/units.h"
#include "librarian/lcc/call_number.h"

namespace librarian::library {
namespace {

constexpr double kDegree = units::kRadiansPerDegree;

Point2 read_point(const YamlFields& fields, const std::string& key) {
  if (!fields.has(key)) fields.fail(key, "is required");
  const auto xy = fields.numbers<2>(key, {0.0, 0.0});
  return {xy[0], xy[1]};
}

Bookcase read_bookcase(const YamlFields& f) {
  f.allow_only({"id", "pose", "modules", "shelves", "module_width", "depth", "height", "board_thickness",
                "side_thickness", "plinth", "first_call_number"});
  Bookcase b;
  b.id = f.plain_name("id", "");
  if (!f.has("pose")) f.fail("pose", "is required ([x, y, yaw in degrees])");
  const auto pose = f.numbers<3>("pose", {0, 0, 0});
  b.pose = {pose[0], pose[1], pose[2] * kDegree};
  b.modules = f.integer_in("modules", b.modules, 1, 20);
  b.shelves = f.integer_in("shelves", b.shelves, 1, 15);
  b.module_width = f.number_in("module_width", b.module_width, 0.2, 3.0);
  b.depth = f.number_in("depth", b.depth, 0.1, 1.5);
  b.height = f.number_in("height", b.height, 0.3, 4.0);
  b.board_thickness = f.number_in("board_thickness", b.board_thickness, 0.005, 0.08);
  b.side_thickness = f.number_in("side_thickness", b.side_thickness, 0.005, 0.08);
  b.plinth = f.number_in("plinth", b.plinth, 0.0, 0.5);
  if (b.shelf_clearance() < 0.05) f.fail("shelves", "leave less than 5 cm between boards");
  if (f.has("first_call_number")) {
    const std::string code = f.text("first_call_number", "");
    const lcc::ParseResult parsed = lcc::parse(code);
    if (!parsed.ok()) {
      f.fail("first_call_number", "'" + code + "' is not a call number: " + parsed.error.reason + " at character " +
                                      std::to_string(parsed.error.position + 1));
    }
    b.first_call_number = parsed.value->canonical();
  }
  return b;
}

Floor read_floor(const YamlFields& f, std::set<std::string>& bookcase_ids) {
  f.allow_only({"id", "level", "walls", "aisles", "obstacles", "bookcases", "dock", "delivery"});
  Floor floor;
  floor.id = f.text("id", "");
  if (floor.id.empty()) f.fail("id", "is required");
  floor.level = f.integer("level", 0);
  for (const char* key : {"dock", "delivery"}) {
    if (!f.has(key)) continue;
    const auto pose = f.numbers<3>(key, {0, 0, 0});
    (std::string(key) == "dock" ? floor.dock : floor.delivery) = MapPose{pose[0], pose[1], pose[2] * kDegree};
  }
  for (const YamlFields& w : f.sequence("walls")) {
    w.allow_only({"from", "to", "thickness"});
    Wall wall{read_point(w, "from"), read_point(w, "to"), w.number("thickness", 0.2)};
    w.check_range("thickness", wall.thickness, 0.01, 2.0);
    floor.walls.push_back(wall);
  }
  for (const YamlFields& a : f.sequence("aisles")) {
    a.allow_only({"name", "from", "to", "width"});
    Aisle aisle{a.text("name", ""), read_point(a, "from"), read_point(a, "to"), a.number("width", 1.2)};
    a.check_range("width", aisle.width, 0.6, 10.0);
    floor.aisles.push_back(aisle);
  }
  for (const YamlFields& o : f.sequence("obstacles")) {
    o.allow_only({"name", "polygon"});
    Obstacle obstacle{o.text("name", ""), {}};
    const YAML::Node polygon = o.node()["polygon"];
    if (!polygon.IsSequence() || polygon.size() < 3) o.fail("polygon", "expected a list of at least 3 [x, y] points");
    for (const auto& point : polygon) {
      Point2 p;
      if (!point.IsSequence() || point.size() != 2 || !YAML::convert<double>::decode(point[0], p.x) ||
          !YAML::convert<double>::decode(point[1], p.y)) {
        o.fail("polygon", "each point is [x, y], two numbers");
      }
      obstacle.polygon.push_back(p);
    }
    floor.obstacles.push_back(obstacle);
  }
  const auto bookcases = f.sequence("bookcases");
  for (const YamlFields& b : bookcases) {
    Bookcase bookcase = read_bookcase(b);
    if (!bookcase_ids.insert(bookcase.id).second) b.fail("id", "bookcase '" + bookcase.id + "' is defined twice");
    floor.bookcases.push_back(std::move(bookcase));
  }
  return floor;
}

}  // namespace

double Bookcase::shelf_clearance() const { return (height - plinth - board_thickness) / shelves - board_thickness; }

double Bookcase::shelf_top(int shelf) const {
  const double spacing = (height - plinth - board_thickness) / shelves;
  return plinth + (shelves - 1 - shelf) * spacing + board_thickness;
}

double Bookcase::module_left(int module) const {
  return -width() / 2.0 + side_thickness + module * (module_width + side_thickness);
}

std::vector<LibraryDescription::Placed> LibraryDescription::bookcases() const {
  std::vector<Placed> all;
  for (const Building& building : buildings) {
    for (const Floor& floor : building.floors) {
      for (const Bookcase& bookcase : floor.bookcases) all.push_back({&building, &floor, &bookcase});
    }
  }
  return all;
}

LibraryDescription read_library(const YamlFields& f) {
  f.allow_only({"name", "buildings"});
  LibraryDescription library;
  library.source = f.file();
  library.name = f.text("name", "library");
  std::set<std::string> bookcase_ids, building_ids;
  const auto buildings = f.sequence("buildings");
  if (buildings.empty()) f.fail("buildings", "a library needs at least one building");
  for (const YamlFields& b : buildings) {
    b.allow_only({"id", "floors"});
    Building building;
    building.id = b.text("id", "");
    if (building.id.empty()) b.fail("id", "is required");
    if (!building_ids.insert(building.id).second) b.fail("id", "building '" + building.id + "' is defined twice");
    std::set<std::string> floor_ids;
    for (const YamlFields& fl : b.sequence("floors")) {
      Floor floor = read_floor(fl, bookcase_ids);
      if (!floor_ids.insert(floor.id).second) fl.fail("id", "floor '" + floor.id + "' is defined twice");
      building.floors.push_back(std::move(floor));
    }
    library.buildings.push_back(std::move(building));
  }
  if (bookcase_ids.empty()) f.fail("buildings", "the library has no bookcase");
  return library;
}

LibraryDescription load_library_file(const std::filesystem::path& file) {
  return read_library(YamlFields::load_file(file));
}

LibraryDescription load_library_string(const std::string& yaml, const std::string& source_name) {
  return read_library(YamlFields::load_string(yaml, source_name));
}

}  // namespace librarian::library

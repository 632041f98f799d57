#pragma once
/// @file
/// The library as the robot knows it: buildings, floors with a 2-D map, and bookcases made of
/// modules of shelves, read from YAML.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "librarian/common/yaml_fields.h"

namespace librarian::library {

struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

/// A pose on a floor's map: position (m) and heading (rad).
struct MapPose {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

/// A wall segment of the map.
struct Wall {
  Point2 from;
  Point2 to;
  double thickness = 0.2;
};

/// A corridor between bookcases the base can drive along, as its centre line and width.
struct Aisle {
  std::string name;
  Point2 from;
  Point2 to;
  double width = 1.2;
};

/// Something the base must keep clear of (a table, a column), as a polygon.
struct Obstacle {
  std::string name;
  std::vector<Point2> polygon;
};

/// A bookcase: `modules` side by side, each of `shelves` shelves, call numbers increasing left
/// to right along each shelf, shelf by shelf from the top, module by module from the left
/// (seen from the front). Its frame is that of the scene's shelves: origin on the floor at
/// the middle of the front edge, x along the bookcase left to right seen from the front, y
/// into it; `pose.yaw` turns that frame on the map.
struct Bookcase {
  std::string id;
  MapPose pose;
  int modules = 3;
  int shelves = 7;
  double module_width = 0.9;  ///< inner width of one module (m)
  double depth = 0.3;
  double height = 2.0;
  double board_thickness = 0.02;
  double side_thickness = 0.02;
  double plinth = 0.08;  ///< height of the bottom board's underside
  /// The call number of its first book, as entered by hand; may be absent.
  std::optional<std::string> first_call_number;

  double width() const { return modules * module_width + (modules + 1) * side_thickness; }
  /// Height of the top face of `shelf` (0 = top shelf, shelves - 1 = bottom) above the floor.
  double shelf_top(int shelf) const;
  /// Clear height above a shelf's board, up to the next board.
  double shelf_clearance() const;
  /// x of the left inner side of `module` in the bookcase frame.
  double module_left(int module) const;
};

struct Floor {
  std::string id;
  int level = 0;
  std::vector<Wall> walls;
  std::vector<Aisle> aisles;
  std::vector<Obstacle> obstacles;
  std::vector<Bookcase> bookcases;
  /// Where the robot waits for requests, and where the base stands to hand a book to the
  /// reader (before the delivery desk): [x, y, yaw in degrees] in the file.
  std::optional<MapPose> dock{};
  std::optional<MapPose> delivery{};
};

struct Building {
  std::string id;
  std::vector<Floor> floors;
};

/// A whole library. Bookcases are listed in call-number order across buildings and floors.
struct LibraryDescription {
  std::string name;
  std::string source;  ///< file it was read from, for messages
  std::vector<Building> buildings;

  /// Every bookcase with where it stands, in order.
  struct Placed {
    const Building* building;
    const Floor* floor;
    const Bookcase* bookcase;
  };
  std::vector<Placed> bookcases() const;
};

/// Reads a library file. @throws InputError naming the file, the key and the line for unknown
/// keys, wrong types, impossible dimensions, duplicate ids and invalid call numbers.
LibraryDescription load_library_file(const std::filesystem::path& file);
LibraryDescription load_library_string(const std::string& yaml, const std::string& source_name);
/// Reads a library from a YAML mapping (a library file's root, or the `library` key of a
/// scene file).
LibraryDescription read_library(const YamlFields& fields);

}  // namespace librarian::library

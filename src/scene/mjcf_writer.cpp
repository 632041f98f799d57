#include "librarian/scene/mjcf_writer.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "librarian/common/error.h"
#include "librarian/scene/label_art.h"

namespace librarian::scene {
namespace {

// fixed formatting keeps the text byte-identical for the same scene
class MjcfStream {
 public:
  MjcfStream() { out_ << std::setprecision(9); }
  template <typename T>
  MjcfStream& operator<<(const T& value) {
    out_ << value;
    return *this;
  }
  MjcfStream& vec(const double* v, int n) {
    for (int i = 0; i < n; ++i) out_ << (i ? " " : "") << v[i];
    return *this;
  }
  std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

// MuJoCo takes the larger of two geoms' frictions: the furniture has the lowest friction a
// book may have, so that a book's own friction (the scene's `books.friction`) is what holds it
// on a board or against a side. With the default 1.0 every book had 1.0 on the boards.
constexpr const char* kFurnitureFriction = "0.05 0.005 0.0001";

void write_box_geom(MjcfStream& out, const std::string& name, double cx, double cy, double cz, double hx, double hy,
                    double hz, const std::array<double, 3>& color) {
  out << "      <geom name=\"" << name << "\" type=\"box\" pos=\"" << cx << " " << cy << " " << cz << "\" size=\"" << hx
      << " " << hy << " " << hz << "\" friction=\"" << kFurnitureFriction << "\" rgba=\"";
  out.vec(color.data(), 3) << " 1\"/>\n";
}

void write_shelf(MjcfStream& out, const SceneDescription& scene) {
  const Shelf& s = scene.shelf;
  const double t = s.board_thickness;
  const double hw = s.width / 2.0;
  const double hd = s.depth / 2.0;
  out << "    <body name=\"shelf\" pos=\"" << s.position[0] << " " << s.position[1] << " 0\" euler=\"0 0 " << s.yaw
      << "\">\n";
  write_box_geom(out, "shelf_side_left", -hw + t / 2, hd, s.height / 2, t / 2, hd, s.height / 2, s.color);
  write_box_geom(out, "shelf_side_right", hw - t / 2, hd, s.height / 2, t / 2, hd, s.height / 2, s.color);
  write_box_geom(out, "shelf_back", 0, s.depth - t / 2, s.height / 2, hw, t / 2, s.height / 2, s.color);
  write_box_geom(out, "shelf_top", 0, hd, s.height - t / 2, hw, hd, t / 2, s.color);
  write_box_geom(out, "shelf_plinth", 0, hd, (scene.board_top(0) - t) / 2, hw - t, hd, (scene.board_top(0) - t) / 2,
                 s.color);
  for (int i = 0; i < s.boards; ++i) {
    write_box_geom(out, "shelf_board" + std::to_string(i), 0, hd, scene.board_top(i) - t / 2, hw - t, hd - t / 2, t / 2,
                   s.color);
  }
  // boxes stand 1 cm behind the front edge, welded to the shelf for now
  for (const ShelfBox& box : s.boxes) {
    const double left = -hw + t + box.offset;
    write_box_geom(out, "box_" + box.name, left + box.size[0] / 2, 0.01 + box.size[1] / 2,
                   scene.board_top(box.board) + box.size[2] / 2, box.size[0] / 2, box.size[1] / 2, box.size[2] / 2,
                   box.color);
  }
  out << "    </body>\n";
}

// the floors' walls (2.5 m high) and obstacles (prisms of their polygons, 0.75 m high, a
// table's height): what the library map holds besides the bookcases, for the laser to see and
// the base to keep clear of
constexpr double kWallHeight = 2.5;
constexpr double kObstacleHeight = 0.75;

void write_obstacle_meshes(MjcfStream& out, const library::LibraryDescription& library) {
  int index = 0;
  for (const auto& building : library.buildings) {
    for (const auto& floor : building.floors) {
      for (const library::Obstacle& obstacle : floor.obstacles) {
        out << "    <mesh name=\"obstacle" << index++ << "\" vertex=\"";
        for (const library::Point2& p : obstacle.polygon) {
          out << p.x << " " << p.y << " 0 " << p.x << " " << p.y << " " << kObstacleHeight << " ";
        }
        out << "\"/>\n";
      }
    }
  }
}

void write_floor_furniture(MjcfStream& out, const library::LibraryDescription& library) {
  int index = 0, wall_index = 0;
  for (const auto& building : library.buildings) {
    for (const auto& floor : building.floors) {
      for (const library::Wall& wall : floor.walls) {
        const double dx = wall.to.x - wall.from.x, dy = wall.to.y - wall.from.y;
        const double half = std::hypot(dx, dy) / 2.0 + wall.thickness / 2.0;
        out << "    <geom name=\"wall" << wall_index++ << "\" type=\"box\" pos=\"" << (wall.from.x + wall.to.x) / 2
            << " " << (wall.from.y + wall.to.y) / 2 << " " << kWallHeight / 2 << "\" euler=\"0 0 " << std::atan2(dy, dx)
            << "\" size=\"" << half << " " << wall.thickness / 2 << " " << kWallHeight / 2
            << "\" rgba=\"0.86 0.85 0.80 1\" friction=\"" << kFurnitureFriction << "\"/>\n";
      }
      for (std::size_t k = 0; k < floor.obstacles.size(); ++k, ++index) {
        out << "    <geom name=\"obstacle" << index << "\" type=\"mesh\" mesh=\"obstacle" << index
            << "\" rgba=\"0.45 0.32 0.22 1\" friction=\"" << kFurnitureFriction << "\"/>\n";
      }
    }
  }
}

// people: mocap bodies the simulation walks along their paths (sim::PeopleWalker), a capsule
// from the ankles to the head; they start where their `start` puts them
constexpr double kPersonHeight = 1.7;

void write_people(MjcfStream& out, const std::vector<Person>& people) {
  for (std::size_t i = 0; i < people.size(); ++i) {
    const Person& p = people[i];
    const std::array<double, 2>& at = p.path.front();
    out << "    <body name=\"person" << i << "\" mocap=\"true\" pos=\"" << at[0] << " " << at[1] << " 0\">\n"
        << "      <geom name=\"person" << i << "\" type=\"capsule\" fromto=\"0 0 " << p.radius + 0.05 << " 0 0 "
        << kPersonHeight - p.radius << "\" size=\"" << p.radius << "\" rgba=\"0.25 0.3 0.5 1\"/>\n"
        << "    </body>\n";
  }
}

void write_light(MjcfStream& out, const Light& light, size_t index) {
  out << "    <light name=\"light" << index << "\" pos=\"";
  out.vec(light.position.data(), 3) << "\" dir=\"";
  out.vec(light.direction.data(), 3) << "\" diffuse=\"" << light.diffuse << " " << light.diffuse << " " << light.diffuse
                                     << "\" ambient=\"" << light.ambient << " " << light.ambient << " " << light.ambient
                                     << "\" specular=\"0.1 0.1 0.1\" directional=\""
                                     << (light.directional ? "true" : "false") << "\" castshadow=\""
                                     << (light.cast_shadow ? "true" : "false") << "\"/>\n";
}

void write_label_mesh(MjcfStream& out, const GeneratedBook& book, const AtlasPlacement& place);

void write_library_assets(MjcfStream& out, const World& world, const std::vector<AtlasPlacement>& placements) {
  for (std::size_t page = 0; page < world.files.size(); ++page) {
    out << "    <texture name=\"labels" << page << "\" type=\"2d\" file=\"" << world.files[page].first << "\"/>\n"
        << "    <material name=\"labels" << page << "\" texture=\"labels" << page
        << "\" specular=\"0.05\" shininess=\"0.1\"/>\n";
  }
  if (world.library.books.empty()) return;
  // a few cloth textures the spines share; each book tints one with its colour
  constexpr int kSpineTextures = 4;
  for (int k = 0; k < kSpineTextures; ++k) {
    out << "    <texture name=\"spine" << k << "\" type=\"2d\" builtin=\"flat\" mark=\"random\" random=\""
        << 0.05 + 0.05 * k << "\" rgb1=\"1 1 1\" markrgb=\"0.7 0.7 0.7\" width=\"64\" height=\"64\"/>\n";
  }
  for (std::size_t i = 0; i < world.library.books.size(); ++i) {
    const GeneratedBook& book = world.library.books[i];
    if (book.flags.missing) continue;
    out << "    <material name=\"book_" << book.id << "\" texture=\"spine" << book.id % kSpineTextures << "\" rgba=\"";
    out.vec(book.color.data(), 3) << " 1\" specular=\"0.1\"/>\n";
    write_label_mesh(out, book, placements[i]);
  }
}

void write_welded_shelf(MjcfStream& out, const std::string& name, const std::array<double, 3>& origin,
                        const std::vector<std::size_t>& books, const World& world,
                        const std::vector<AtlasPlacement>& placements, const library::Bookcase& b, double sink);

// writes the bookcase and adds its static bodies that can touch something to `static_bodies`;
// its welded books sunk by `sink` (m)
void write_bookcase(MjcfStream& out, const library::Bookcase& b, const World& world,
                    const std::vector<AtlasPlacement>& placements, double sink,
                    std::vector<std::string>& static_bodies) {
  const double t = b.board_thickness, st = b.side_thickness, hd = b.depth / 2;
  const std::array<double, 3> wood{0.50, 0.34, 0.20};
  static_bodies.push_back("bookcase_" + b.id);
  out << "    <body name=\"bookcase_" << b.id << "\" pos=\"" << b.pose.x << " " << b.pose.y << " 0\" euler=\"0 0 "
      << b.pose.yaw << "\">\n";
  const double half_width = b.width() / 2;
  for (int side = 0; side <= b.modules; ++side) {
    const double x = -half_width + st / 2 + side * (b.module_width + st);
    write_box_geom(out, "bookcase_" + b.id + "_side" + std::to_string(side), x, hd, b.height / 2, st / 2, hd,
                   b.height / 2, wood);
  }
  write_box_geom(out, "bookcase_" + b.id + "_back", 0, b.depth - t / 2, b.height / 2, half_width, t / 2, b.height / 2,
                 wood);
  write_box_geom(out, "bookcase_" + b.id + "_top", 0, hd, b.height - t / 2, half_width, hd, t / 2, wood);
  for (int m = 0; m < b.modules; ++m) {
    const double centre = b.module_left(m) + b.module_width / 2;
    write_box_geom(out, "bookcase_" + b.id + "_plinth" + std::to_string(m), centre, hd, (b.plinth) / 2,
                   b.module_width / 2, hd, b.plinth / 2, wood);
    for (int shelf = 0; shelf < b.shelves; ++shelf) {
      write_box_geom(out, "bookcase_" + b.id + "_board" + std::to_string(m) + "_" + std::to_string(shelf), centre,
                     (b.depth - t) / 2, b.shelf_top(shelf) - t / 2, b.module_width / 2, (b.depth - t) / 2, t / 2, wood);
    }
  }
  for (int m = 0; m < b.modules; ++m) {
    for (int shelf = 0; shelf < b.shelves; ++shelf) {
      const std::array<double, 3> origin{b.module_left(m) + b.module_width / 2, hd, b.shelf_top(shelf)};
      std::vector<std::size_t> books;
      bool touchable = false;
      for (std::size_t i = 0; i < world.library.books.size(); ++i) {
        const GeneratedBook& book = world.library.books[i];
        if (book.bookcase != b.id || book.module != m || book.shelf != shelf || book.dynamic || book.flags.missing)
          continue;
        books.push_back(i);
        touchable = touchable || book.touchable;
      }
      if (books.empty()) continue;
      const std::string name = "shelf_" + b.id + "_" + std::to_string(m) + "_" + std::to_string(shelf);
      write_welded_shelf(out, name, origin, books, world, placements, b, sink);
      if (touchable) static_bodies.push_back(name);
    }
  }
  out << "    </body>\n";
}

// the label art as a thin closed box in the book's frame: front face textured from the atlas
void write_label_mesh(MjcfStream& out, const GeneratedBook& book, const AtlasPlacement& place) {
  const auto& c = book.label_centre_in_book;
  const double hw = book.label_size[0] / 2, hh = book.label_size[1] / 2, thin = 2e-4;
  const double front = c[1], back = c[1] + thin;
  const double x0 = c[0] - hw, x1 = c[0] + hw, z0 = c[2] - hh, z1 = c[2] + hh;
  const auto& uv = place.uv;
  // A B C D in front, then behind; texcoords put the art upright on the front face
  out << "    <mesh name=\"label_" << book.id << "\" vertex=\"" << x0 << " " << front << " " << z1 << "  " << x1 << " "
      << front << " " << z1 << "  " << x1 << " " << front << " " << z0 << "  " << x0 << " " << front << " " << z0
      << "  " << x0 << " " << back << " " << z1 << "  " << x1 << " " << back << " " << z1 << "  " << x1 << " " << back
      << " " << z0 << "  " << x0 << " " << back << " " << z0
      << "\" face=\"0 3 2  0 2 1  4 5 6  4 6 7  0 1 5  0 5 4  3 7 6  3 6 2"
      << "  0 4 7  0 7 3  1 2 6  1 6 5\" texcoord=\"";
  const double u0 = uv[0], v0 = uv[1], u1 = uv[2], v1 = uv[3];
  out << u0 << " " << v0 << "  " << u1 << " " << v0 << "  " << u1 << " " << v1 << "  " << u0 << " " << v1 << "  " << u0
      << " " << v0 << "  " << u1 << " " << v0 << "  " << u1 << " " << v1 << "  " << u0 << " " << v1 << "\"/>\n";
}

// a frame in the enclosing body, as MJCF attributes
std::string frame_attributes(const std::array<double, 3>& pos, const std::array<double, 4>& quat) {
  std::ostringstream frame;
  frame << std::setprecision(9) << "pos=\"" << pos[0] << " " << pos[1] << " " << pos[2] << "\" quat=\"" << quat[0]
        << " " << quat[1] << " " << quat[2] << " " << quat[3] << "\"";
  return frame.str();
}

// the book's box, at `frame` in the enclosing body
void write_book_box(MjcfStream& out, const GeneratedBook& book, const std::string& frame, const char* indent) {
  const double w = book.size[0], d = book.size[1], h = book.size[2];
  out << indent << "<geom name=\"book_" << book.id << "\" type=\"box\" " << frame << " size=\"" << w / 2 << " " << d / 2
      << " " << h / 2 << "\" material=\"book_" << book.id << "\" friction=\"" << book.friction << " 0.005 0.0001\""
      << (book.touchable ? "" : " contype=\"0\" conaffinity=\"0\"") << "/>\n";
}

// the book's label, a visual geom at `frame` (the book's) in the enclosing body
void write_label_geom(MjcfStream& out, const GeneratedBook& book, int label_page, const std::string& frame,
                      const char* indent) {
  out << indent << "<geom name=\"label_" << book.id << "\" type=\"mesh\" mesh=\"label_" << book.id << "\" " << frame
      << " material=\"labels" << label_page << "\" mass=\"0\" contype=\"0\" conaffinity=\"0\" group=\"1\"/>\n";
}

// a free book: its own body with a free joint
void write_free_book(MjcfStream& out, const GeneratedBook& book, int label_page, int sleeper) {
  const auto& p = book.position;
  const auto& q = book.quaternion;
  const double w = book.size[0], d = book.size[1], h = book.size[2], m = book.mass;
  out << "    <body name=\"book_" << book.id << "\" pos=\"" << p[0] << " " << p[1] << " " << p[2] << "\" quat=\""
      << q[0] << " " << q[1] << " " << q[2] << " " << q[3] << "\"";
  // sim::BookSleep's numbering; a book leaning on a neighbour starts awake
  if (sleeper > 0) out << " user=\"" << sleeper << " " << (book.tilt != 0.0 ? 1 : 0) << "\"";
  out << ">\n";
  out << "      <freejoint name=\"book_" << book.id << "\"/>\n";
  out << "      <inertial pos=\"0 0 0\" mass=\"" << m << "\" diaginertia=\"" << m * (d * d + h * h) / 12 << " "
      << m * (w * w + h * h) / 12 << " " << m * (w * w + d * d) / 12 << "\"/>\n";
  const std::string frame = frame_attributes({0, 0, 0}, {1, 0, 0, 0});
  write_book_box(out, book, frame, "      ");
  // the label in a body of its own welded to the book: the book's body keeps the one geom that
  // add_pair's type check reads
  out << "      <body name=\"label_" << book.id << "\">\n";
  write_label_geom(out, book, label_page, frame, "        ");
  out << "      </body>\n";
  out << "    </body>\n";
}

// a welded book's frame in its shelf's static body
std::string welded_frame(const GeneratedBook& book, const library::Bookcase& b,
                         const std::array<double, 3>& shelf_origin, double sink) {
  const double c = std::cos(b.pose.yaw), s = std::sin(b.pose.yaw);
  const double dx = book.position[0] - b.pose.x, dy = book.position[1] - b.pose.y;
  const std::array<double, 3> local{c * dx + s * dy - shelf_origin[0], -s * dx + c * dy - shelf_origin[1],
                                    book.position[2] - sink - shelf_origin[2]};
  // q_local = q_z(-yaw) * q
  const double cz = std::cos(b.pose.yaw / 2), sz = -std::sin(b.pose.yaw / 2);
  const auto& q = book.quaternion;
  const std::array<double, 4> quat{cz * q[0] - sz * q[3], cz * q[1] - sz * q[2], cz * q[2] + sz * q[1],
                                   cz * q[3] + sz * q[0]};
  return frame_attributes(local, quat);
}

// a shelf's welded books: their boxes are geoms of the shelf's static body, so the broad phase
// sees one small body per shelf instead of one per book (thousands of static bodies cost
// milliseconds a step, and one body for a whole bookcase makes every robot link test against
// every book); their labels are geoms of one child body, which has no collidable geom and so
// stays out of the broad phase
void write_welded_shelf(MjcfStream& out, const std::string& name, const std::array<double, 3>& origin,
                        const std::vector<std::size_t>& books, const World& world,
                        const std::vector<AtlasPlacement>& placements, const library::Bookcase& b, double sink) {
  out << "      <body name=\"" << name << "\" pos=\"" << origin[0] << " " << origin[1] << " " << origin[2] << "\">\n";
  std::vector<std::string> frames;
  for (const std::size_t i : books) {
    const GeneratedBook& book = world.library.books[i];
    frames.push_back(welded_frame(book, b, origin, book.tilt == 0.0 ? sink : 0.0));
    write_book_box(out, book, frames.back(), "        ");
  }
  // (massless geoms: the body's inertia is given, and welded, nothing reads it)
  out << "        <body name=\"labels_" << name << "\">\n"
      << "          <inertial pos=\"0 0 0\" mass=\"1e-6\" diaginertia=\"1e-9 1e-9 1e-9\"/>\n";
  for (std::size_t k = 0; k < books.size(); ++k) {
    write_label_geom(out, world.library.books[books[k]], placements[books[k]].page, frames[k], "          ");
  }
  out << "        </body>\n      </body>\n";
}

// MuJoCo 2.2.2's broad phase pairs static bodies whose boxes overlap and then tests each pair of
// their geoms, only to find them welded together: thousands of tests a step for a bookcase's
// shelves. It pairs the world's own geoms (the floor, walls, tables) with every body, the static
// ones too. An exclusion skips such a pair before its geoms
void write_static_excludes(MjcfStream& out, const std::vector<std::string>& static_bodies) {
  if (static_bodies.empty()) return;
  out << "  <contact>\n";
  for (std::size_t i = 0; i < static_bodies.size(); ++i) {
    out << "    <exclude body1=\"world\" body2=\"" << static_bodies[i] << "\"/>\n";
    for (std::size_t j = i + 1; j < static_bodies.size(); ++j) {
      out << "    <exclude body1=\"" << static_bodies[i] << "\" body2=\"" << static_bodies[j] << "\"/>\n";
    }
  }
  out << "  </contact>\n";
}

}  // namespace

static std::string world_mjcf_text(const SceneDescription& scene, const World& world,
                                   const std::vector<AtlasPlacement>& placements);

std::string world_mjcf(const SceneDescription& scene) { return build_world(scene, 0).mjcf; }

// the most a label's art resolution is raised for its small text (LabelParameters::min_text_pixels)
constexpr int kMaxLabelArtScale = 8;

World build_world(const SceneDescription& scene, std::uint64_t seed) {
  World world;
  std::vector<AtlasPlacement> placements;
  if (scene.library) {
    try {
      world.library = generate_books(*scene.library, scene.books, scene.labels, seed);
    } catch (const InputError& e) {
      throw InputError(scene.source + ": " + e.what());
    }
    LabelPrinter printer;
    Atlas atlas;
    const double ppm = scene.labels.pixels_per_metre;
    const std::array<double, 3>& centre = scene.physics.centre_or(scene.robot.view.target);
    for (GeneratedBook& book : world.library.books) {
      book.dynamic = !book.flags.missing && scene.physics.is_dynamic(book.bookcase, book.position, centre);
      book.touchable = book.dynamic || (!book.flags.missing && scene.physics.is_touchable(book.position, centre));
      const int width = std::max(4, static_cast<int>(std::lround(book.label_size[0] * ppm)));
      const int height = std::max(4, static_cast<int>(std::lround(book.label_size[1] * ppm)));
      try {
        // small text printed finer, so that the art is never what blurs it: the least multiple
        // of the resolution that brings it to the size, within a page
        const std::vector<std::string> lines = lay_out(book.label_lines, book.label_style.layout);
        int scale = 1;
        while (
            scale < kMaxLabelArtScale && std::max(width, height) * (scale + 1) <= atlas.page_size() - atlas.padding() &&
            printer.text_size(lines, book.label_style, width * scale, height * scale) < scene.labels.min_text_pixels) {
          ++scale;
        }
        placements.push_back(
            atlas.add(printer.print(lines, book.label_style, width * scale, height * scale, book.label_brightness)));
      } catch (const InputError& e) {
        throw InputError(scene.source + ": labels: " + e.what());
      }
    }
    for (std::size_t page = 0; page < atlas.pages().size(); ++page) {
      std::vector<unsigned char> png;
      if (!cv::imencode(".png", atlas.pages()[page], png)) throw RuntimeError("cannot encode a label atlas page");
      world.files.emplace_back("labels" + std::to_string(page) + ".png", std::string(png.begin(), png.end()));
    }
    if (world.files.size() > 80) {
      throw InputError(
          scene.source + ": " + std::to_string(world.files.size()) +
          " label atlas pages; MuJoCo 2.2.2 renders at most 100 textures. Lower labels.pixels_per_metre or "
          "labels.min_text_pixels");
    }
  }
  world.mjcf = world_mjcf_text(scene, world, placements);
  return world;
}

static std::string world_mjcf_text(const SceneDescription& scene, const World& world,
                                   const std::vector<AtlasPlacement>& placements) {
  MjcfStream out;
  out << "<mujoco model=\"" << scene.name << "\">\n"
      << "  <include file=\"" << kRobotModelFile << "\"/>\n"
      << "  <visual>\n"
      << "    <global offwidth=\"" << scene.camera.width * scene.camera.full_readout_factor << "\" offheight=\""
      << scene.camera.height * scene.camera.full_readout_factor << "\"/>\n"
      << "    <headlight active=\"0\"/>\n"
      << "    <quality shadowsize=\"2048\"/>\n"
      << "  </visual>\n";
  // contacts and constraint rows: 2.2.2 preallocates 100 and 500, free books need more. Its
  // mjData holds an njmax x njmax matrix, so room grows with the books awake only (welded ones
  // never touch each other, asleep ones touch only what is awake): all free ones, or, asleep,
  // as many as kAwakeRoom (more awake at once is MuJoCo's warning that the room is full)
  constexpr std::size_t kAwakeRoom = 100;
  std::size_t free_books = 0;
  for (const GeneratedBook& book : world.library.books) free_books += book.dynamic && !book.flags.missing ? 1 : 0;
  const std::size_t awake = scene.physics.sleep ? std::min(free_books, kAwakeRoom) : free_books;
  // beside books asleep, welded ones stand at the same rest (scene::kBookRestSink)
  const double welded_sink = scene.physics.sleep && free_books > 0 ? kBookRestSink : 0.0;
  out << "  <size nconmax=\"" << 300 + 6 * awake << "\" njmax=\"" << 800 + 13 * awake << "\"";
  if (scene.physics.sleep && free_books > 0) out << " nuser_body=\"2\" nuserdata=\"" << 1 + free_books << "\"";
  out << "/>\n"
      << "  <option jacobian=\"sparse\"/>\n"
      << "  <asset>\n"
      << "    <texture name=\"floor\" type=\"2d\" builtin=\"checker\" width=\"256\" height=\"256\" "
         "rgb1=\"0.42 0.42 0.40\" rgb2=\"0.36 0.36 0.34\"/>\n"
      << "    <material name=\"floor\" texture=\"floor\" texrepeat=\"8 8\" reflectance=\"0\"/>\n";
  write_library_assets(out, world, placements);
  if (scene.library) write_obstacle_meshes(out, *scene.library);
  out << "  </asset>\n"
      << "  <worldbody>\n"
      << "    <geom name=\"floor\" type=\"plane\" size=\"20 20 0.1\" material=\"floor\"/>\n";
  for (size_t i = 0; i < scene.lights.size(); ++i) write_light(out, scene.lights[i], i);
  if (scene.has_shelf) write_shelf(out, scene);
  std::vector<std::string> static_bodies;
  if (scene.library) {
    write_floor_furniture(out, *scene.library);
    for (const auto& placed : scene.library->bookcases()) {
      write_bookcase(out, *placed.bookcase, world, placements, welded_sink, static_bodies);
    }
    int sleeper = 0;
    for (std::size_t i = 0; i < world.library.books.size(); ++i) {
      const GeneratedBook& book = world.library.books[i];
      if (!book.dynamic || book.flags.missing) continue;
      write_free_book(out, book, placements[i].page, scene.physics.sleep ? ++sleeper : 0);
    }
  }
  write_people(out, scene.people);
  out << "  </worldbody>\n";
  write_static_excludes(out, static_bodies);
  out << "</mujoco>\n";
  return out.str();
}

}  // namespace librarian::scene

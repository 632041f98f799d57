#include "librarian/scene/mjcf_writer.h"

#include <cmath>
#include <iomanip>
#include <sstream>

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

void write_box_geom(MjcfStream& out, const std::string& name, double cx, double cy, double cz,
                    double hx, double hy, double hz, const std::array<double, 3>& color) {
  out << "      <geom name=\"" << name << "\" type=\"box\" pos=\"" << cx << " " << cy << " " << cz
      << "\" size=\"" << hx << " " << hy << " " << hz << "\" rgba=\"";
  out.vec(color.data(), 3) << " 1\"/>\n";
}

void write_shelf(MjcfStream& out, const SceneDescription& scene) {
  const Shelf& s = scene.shelf;
  const double t = s.board_thickness;
  const double hw = s.width / 2.0;
  const double hd = s.depth / 2.0;
  out << "    <body name=\"shelf\" pos=\"" << s.position[0] << " " << s.position[1]
      << " 0\" euler=\"0 0 " << s.yaw << "\">\n";
  write_box_geom(out, "shelf_side_left", -hw + t / 2, hd, s.height / 2, t / 2, hd, s.height / 2, s.color);
  write_box_geom(out, "shelf_side_right", hw - t / 2, hd, s.height / 2, t / 2, hd, s.height / 2, s.color);
  write_box_geom(out, "shelf_back", 0, s.depth - t / 2, s.height / 2, hw, t / 2, s.height / 2, s.color);
  write_box_geom(out, "shelf_top", 0, hd, s.height - t / 2, hw, hd, t / 2, s.color);
  write_box_geom(out, "shelf_plinth", 0, hd, (scene.board_top(0) - t) / 2, hw - t, hd,
                 (scene.board_top(0) - t) / 2, s.color);
  for (int i = 0; i < s.boards; ++i) {
    write_box_geom(out, "shelf_board" + std::to_string(i), 0, hd, scene.board_top(i) - t / 2,
                   hw - t, hd - t / 2, t / 2, s.color);
  }
  // boxes stand 1 cm behind the front edge, welded to the shelf for now
  for (const ShelfBox& box : s.boxes) {
    const double left = -hw + t + box.offset;
    write_box_geom(out, "box_" + box.name, left + box.size[0] / 2, 0.01 + box.size[1] / 2,
                   scene.board_top(box.board) + box.size[2] / 2, box.size[0] / 2, box.size[1] / 2,
                   box.size[2] / 2, box.color);
  }
  out << "    </body>\n";
}

void write_light(MjcfStream& out, const Light& light, size_t index) {
  out << "    <light name=\"light" << index << "\" pos=\"";
  out.vec(light.position.data(), 3) << "\" dir=\"";
  out.vec(light.direction.data(), 3) << "\" diffuse=\"" << light.diffuse << " " << light.diffuse
                                     << " " << light.diffuse << "\" ambient=\"" << light.ambient
                                     << " " << light.ambient << " " << light.ambient
                                     << "\" specular=\"0.1 0.1 0.1\" directional=\""
                                     << (light.directional ? "true" : "false") << "\" castshadow=\""
                                     << (light.cast_shadow ? "true" : "false") << "\"/>\n";
}

}  // namespace

std::string world_mjcf(const SceneDescription& scene) {
  MjcfStream out;
  out << "<mujoco model=\"" << scene.name << "\">\n"
      << "  <include file=\"" << kRobotModelFile << "\"/>\n"
      << "  <visual>\n"
      << "    <global offwidth=\"" << scene.camera.width << "\" offheight=\"" << scene.camera.height
      << "\"/>\n"
      << "    <headlight active=\"0\"/>\n"
      << "    <quality shadowsize=\"2048\"/>\n"
      << "  </visual>\n"
      << "  <asset>\n"
      << "    <texture name=\"floor\" type=\"2d\" builtin=\"checker\" width=\"256\" height=\"256\" "
         "rgb1=\"0.42 0.42 0.40\" rgb2=\"0.36 0.36 0.34\"/>\n"
      << "    <material name=\"floor\" texture=\"floor\" texrepeat=\"8 8\" reflectance=\"0\"/>\n"
      << "  </asset>\n"
      << "  <worldbody>\n"
      << "    <geom name=\"floor\" type=\"plane\" size=\"20 20 0.1\" material=\"floor\"/>\n";
  for (size_t i = 0; i < scene.lights.size(); ++i) write_light(out, scene.lights[i], i);
  write_shelf(out, scene);
  out << "  </worldbody>\n"
      << "</mujoco>\n";
  return out.str();
}

}  // namespace librarian::scene

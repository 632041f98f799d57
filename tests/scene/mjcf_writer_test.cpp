#include "librarian/scene/mjcf_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include <algorithm>
#include <cmath>
#include <map>
#include <regex>
#include <sstream>

#include "librarian/scene/label_art.h"
#include "librarian/sim/book_sleep.h"
#include "librarian/sim/sim_backend.h"

namespace librarian::scene {
namespace {

TEST(MjcfWriterTest, SameSceneGivesSameText) {
  const SceneDescription scene = load_scene_string(default_scene_yaml(), "default");
  EXPECT_EQ(world_mjcf(scene), world_mjcf(scene));
  EXPECT_THAT(world_mjcf(scene), ::testing::HasSubstr("<include file=\"librarian_robot.xml\"/>"));
}

TEST(MjcfWriterTest, WorldLoadsInMujocoWithShelfBoxesAndBuffer) {
  const SceneDescription scene = load_scene_string(
      "camera: {width: 800, height: 300}\nshelf:\n  boards: 3\n  boxes:\n    - {name: a, board: 1}\n", "s");
  const auto model = sim::load_scene_model(scene);
  const mjModel* m = model->get();
  EXPECT_GE(mj_name2id(m, mjOBJ_GEOM, "box_a"), 0);
  EXPECT_GE(mj_name2id(m, mjOBJ_GEOM, "shelf_board2"), 0);
  EXPECT_LT(mj_name2id(m, mjOBJ_GEOM, "shelf_board3"), 0);
  // the buffer holds the camera's full read-out, twice the video frame each way
  EXPECT_EQ(m->vis.global.offwidth, 1600);
  EXPECT_EQ(m->vis.global.offheight, 600);
  EXPECT_GE(mj_name2id(m, mjOBJ_CAMERA, "camera_left"), 0);
  const auto plain =
      sim::load_scene_model(load_scene_string("camera: {width: 800, height: 300, full_readout_factor: 1}\n", "s"));
  EXPECT_EQ(plain->get()->vis.global.offwidth, 800);
  EXPECT_EQ(plain->get()->vis.global.offheight, 300);
}

TEST(MjcfWriterTest, BoxesStandOnTheirBoard) {
  const SceneDescription scene = load_scene_string(
      "shelf:\n  position: [2, 1]\n  yaw: 0\n  boxes:\n    - {name: a, board: 2, offset: 0.1, size: [0.1, 0.2, 0.3]}\n",
      "s");
  const auto model = sim::load_scene_model(scene);
  sim::Data data(model);
  mj_forward(model->get(), data.get());
  const int geom = model->id(mjOBJ_GEOM, "box_a");
  const mjtNum* center = data->geom_xpos + 3 * geom;
  // shelf frame: x along the shelf from its middle, y into it; yaw 0 keeps the world's axes
  EXPECT_NEAR(center[0], 2.0 - 0.5 + 0.02 + 0.1 + 0.05, 1e-9);
  EXPECT_NEAR(center[1], 1.0 + 0.01 + 0.1, 1e-9);
  EXPECT_NEAR(center[2], scene.board_top(2) + 0.15, 1e-9);
}

// what keeps MuJoCo 2.2.2's broad phase cheap: a free book's body holds its one collidable
// geom (the label hangs in a child body that never collides) with the book's own mass, and
// no two static bodies are ever paired
TEST(MjcfWriterTest, FreeBooksHaveOneGeomAndStaticBodiesAreNeverPaired) {
  const SceneDescription scene = load_scene_string(default_scene_yaml(), "default");
  const World world = build_world(scene, 2);
  const auto model = sim::load_world_model(world, "default");
  const mjModel* m = model->get();
  int free_books = 0;
  for (const GeneratedBook& book : world.library.books) {
    if (!book.dynamic || book.flags.missing) continue;
    ++free_books;
    const int body = model->id(mjOBJ_BODY, "book_" + std::to_string(book.id));
    EXPECT_EQ(m->body_geomnum[body], 1) << book.call_number;
    EXPECT_NEAR(m->body_subtreemass[body], book.mass, 1e-8) << book.call_number;
    const int label = model->id(mjOBJ_GEOM, "label_" + std::to_string(book.id));
    EXPECT_EQ(m->body_weldid[m->geom_bodyid[label]], body) << book.call_number;
  }
  EXPECT_GT(free_books, 20);
  int static_bodies = 0;
  for (int b = 1; b < m->nbody; ++b) {
    bool collides = false;
    for (int g = m->body_geomadr[b]; g < m->body_geomadr[b] + m->body_geomnum[b]; ++g) {
      collides = collides || m->geom_contype[g] != 0 || m->geom_conaffinity[g] != 0;
    }
    if (m->body_weldid[b] == 0 && collides) ++static_bodies;
  }
  EXPECT_GT(static_bodies, 10);  // the bookcase and its shelves of welded books
  // each pair of them, and each with the world's own geoms (the floor)
  EXPECT_EQ(m->nexclude, static_bodies * (static_bodies - 1) / 2 + static_bodies);
  // a welded book's label is a geom of its shelf's one label body, which nothing collides with
  std::set<int> label_bodies;
  for (const GeneratedBook& book : world.library.books) {
    if (book.dynamic || book.flags.missing) continue;
    const int label = model->id(mjOBJ_GEOM, "label_" + std::to_string(book.id));
    const std::string body = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[label]);
    EXPECT_EQ(body.rfind("labels_shelf_", 0), 0u) << body;
    EXPECT_EQ(m->geom_contype[label] | m->geom_conaffinity[label], 0);
    label_bodies.insert(m->geom_bodyid[label]);
  }
  EXPECT_LE(label_bodies.size(), 21u);  // one a shelf, not one a book
}

// a welded book stands where a free one asleep is held: its generated pose sunk as MuJoCo's
// contacts rest it
TEST(MjcfWriterTest, WeldedBooksStandWhereSleepingOnesRest) {
  SceneDescription scene = load_scene_string(default_scene_yaml(), "default");
  const World world = build_world(scene, 1);
  const auto model = sim::load_world_model(world, "default");
  const sim::BookSleep sleep(model->get());
  ASSERT_TRUE(sleep.enabled());
  // the writer's figure is what the robot model's contacts give
  EXPECT_NEAR(sleep.measure_rest_sink(), kBookRestSink, 1e-5);
  sim::Data data(model);
  sleep.reset(data.get());
  mj_forward(model->get(), data.get());
  int welded = 0;
  for (const GeneratedBook& book : world.library.books) {
    if (book.flags.missing || book.tilt != 0.0 || !book.touchable) continue;
    const int geom = model->id(mjOBJ_GEOM, "book_" + std::to_string(book.id));
    const double z = data->geom_xpos[3 * geom + 2];
    EXPECT_NEAR(z, book.position[2] - kBookRestSink, 1e-7) << book.call_number << (book.dynamic ? " free" : " welded");
    welded += book.dynamic ? 0 : 1;
  }
  EXPECT_GT(welded, 100);
}

// the art's width in pixels of each label, from its mesh's texture coordinates
std::map<int, int> label_art_widths(const World& world) {
  std::map<int, int> widths;
  const std::regex mesh("<mesh name=\"label_(\\d+)\"[^>]*texcoord=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(world.mjcf.begin(), world.mjcf.end(), mesh); it != std::sregex_iterator(); ++it) {
    std::istringstream uv((*it)[2].str());
    double u0 = 1.0, u1 = 0.0, u = 0.0, v = 0.0;
    while (uv >> u >> v) {
      u0 = std::min(u0, u);
      u1 = std::max(u1, u);
    }
    widths[std::stoi((*it)[1].str())] = static_cast<int>(std::lround((u1 - u0) * 2048));
  }
  return widths;
}

TEST(MjcfWriterTest, SmallLabelTextIsPrintedFiner) {
  SceneDescription scene = load_scene_string(default_scene_yaml(), "default");
  const double ppm = scene.labels.pixels_per_metre;
  LabelPrinter printer;
  int finer = 0;
  const World world = build_world(scene, 3);
  const std::map<int, int> widths = label_art_widths(world);
  for (const GeneratedBook& book : world.library.books) {
    if (book.flags.missing) continue;
    const int base_width = static_cast<int>(std::lround(book.label_size[0] * ppm));
    const int base_height = static_cast<int>(std::lround(book.label_size[1] * ppm));
    ASSERT_EQ(widths.count(book.id), 1u) << book.id;
    const int width = widths.at(book.id);
    ASSERT_EQ(width % base_width, 0) << book.id << ": art " << width << " px wide, not a multiple of " << base_width;
    const int scale = width / base_width;
    const int text = printer.text_size(book.label_lines, book.font, width, base_height * scale);
    if (scale == 1) {
      EXPECT_GE(text, scene.labels.min_text_pixels) << book.call_number;
    } else {
      ++finer;
      // the least multiple that brings the text to the size
      EXPECT_GE(text, scene.labels.min_text_pixels) << book.call_number;
      EXPECT_LT(printer.text_size(book.label_lines, book.font, base_width * (scale - 1), base_height * (scale - 1)),
                scene.labels.min_text_pixels)
          << book.call_number;
    }
  }
  EXPECT_GT(finer, 0);  // the default bookcase has narrow books

  // with no least size, every label is printed at the scene's resolution
  scene.labels.min_text_pixels = 1;
  const World plain = build_world(scene, 3);
  const std::map<int, int> plain_widths = label_art_widths(plain);
  for (const GeneratedBook& book : plain.library.books) {
    if (book.flags.missing) continue;
    EXPECT_EQ(plain_widths.at(book.id), static_cast<int>(std::lround(book.label_size[0] * ppm))) << book.call_number;
  }
}

}  // namespace
}  // namespace librarian::scene

#include "librarian/library/library_description.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "librarian/common/error.h"
#include "support/paths.h"

namespace librarian::library {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr const char* kTwoBookcases = R"(name: test library
buildings:
  - id: main
    floors:
      - id: ground
        walls: [{from: [0, 0], to: [10, 0]}]
        aisles: [{name: a1, from: [1, 1], to: [9, 1], width: 1.5}]
        obstacles: [{name: table, polygon: [[2, 2], [3, 2], [3, 3]]}]
        bookcases:
          - {id: B1, pose: [2, 3, 90], first_call_number: "QA 76.73 .C15 1995"}
          - {id: B2, pose: [4, 3, 90], modules: 2, shelves: 5}
)";

std::string error_of(const std::string& yaml) {
  try {
    load_library_string(yaml, "lib.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(LibraryDescriptionTest, ReadsBuildingsFloorsMapAndBookcases) {
  const LibraryDescription library = load_library_string(kTwoBookcases, "lib.yaml");
  EXPECT_EQ(library.name, "test library");
  ASSERT_EQ(library.bookcases().size(), 2u);
  const Floor& floor = library.buildings[0].floors[0];
  EXPECT_EQ(floor.walls.size(), 1u);
  EXPECT_DOUBLE_EQ(floor.aisles[0].width, 1.5);
  EXPECT_EQ(floor.obstacles[0].polygon.size(), 3u);
  const Bookcase& b1 = floor.bookcases[0];
  EXPECT_NEAR(b1.pose.yaw, M_PI / 2, 1e-12);
  EXPECT_EQ(b1.modules, 3);  // the UJI library's bookcases: 3 modules of 7 shelves
  EXPECT_EQ(b1.shelves, 7);
  EXPECT_EQ(*b1.first_call_number, "QA76.73 .C15 1995");  // canonical
  EXPECT_FALSE(floor.bookcases[1].first_call_number.has_value());
}

TEST(LibraryDescriptionTest, ShelvesCountFromTheTop) {
  Bookcase b;
  b.height = 2.0;
  b.shelves = 7;
  EXPECT_GT(b.shelf_top(0), b.shelf_top(1));
  EXPECT_NEAR(b.shelf_top(6), b.plinth + b.board_thickness, 1e-12);
  EXPECT_NEAR(b.shelf_top(0) + b.shelf_clearance(), b.height - b.board_thickness, 1e-12);  // under the top panel
  EXPECT_NEAR(b.module_left(0), -b.width() / 2 + b.side_thickness, 1e-12);
  EXPECT_NEAR(b.module_left(2) + b.module_width + b.side_thickness, b.width() / 2, 1e-12);
}

TEST(LibraryDescriptionTest, ErrorsNameTheKeyAndLine) {
  EXPECT_THAT(error_of("name: x\nbuildings:\n  - id: m\n    floor: []\n"),
              AllOf(HasSubstr("lib.yaml:4:"), HasSubstr("unknown key 'buildings[0].floor'")));
  EXPECT_THAT(error_of("buildings:\n  - id: m\n    floors:\n      - id: g\n        bookcases:\n          - {id: B1}\n"),
              HasSubstr("pose: is required"));
  EXPECT_THAT(error_of("buildings:\n  - id: m\n    floors:\n      - id: g\n        bookcases:\n"
                       "          - {id: B1, pose: [0, 0, 0], first_call_number: 'IA 1'}\n"),
              AllOf(HasSubstr("lib.yaml:6:"), HasSubstr("'IA 1' is not a call number")));
  EXPECT_THAT(error_of("buildings:\n  - id: m\n    floors:\n      - id: g\n        bookcases:\n"
                       "          - {id: B1, pose: [0, 0, 0]}\n          - {id: B1, pose: [1, 0, 0]}\n"),
              HasSubstr("bookcase 'B1' is defined twice"));
  EXPECT_THAT(error_of("buildings:\n  - id: m\n    floors:\n      - id: g\n        bookcases:\n"
                       "          - {id: B1, pose: [0, 0, 0], shelves: 40}\n"),
              HasSubstr("shelves: value 40 is outside"));
  EXPECT_THAT(error_of("name: empty\nbuildings: []\n"), HasSubstr("at least one building"));
  // ids become MJCF names
  EXPECT_THAT(error_of("buildings:\n  - id: m\n    floors:\n      - id: g\n        bookcases:\n"
                       "          - {id: 'S\"1', pose: [0, 0, 0]}\n"),
              HasSubstr("may hold only letters, digits"));
}

TEST(LibraryDescriptionTest, TheUjiLibraryFileLoads) {
  const LibraryDescription library = load_library_file(testing::source_dir() / "scenes/libraries/uji.yaml");
  EXPECT_GE(library.bookcases().size(), 4u);
  for (const auto& placed : library.bookcases()) {
    EXPECT_EQ(placed.bookcase->modules, 3);
    EXPECT_EQ(placed.bookcase->shelves, 7);
  }
}

}  // namespace
}  // namespace librarian::library

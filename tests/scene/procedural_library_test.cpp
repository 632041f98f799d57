#include "librarian/scene/procedural_library.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "librarian/common/error.h"
#include "librarian/common/units.h"
#include "librarian/lcc/call_number.h"

namespace librarian::scene {
namespace {

library::LibraryDescription one_bookcase(double yaw_degrees = -90, int modules = 3) {
  return library::load_library_string(
      "buildings:\n  - id: m\n    floors:\n      - id: g\n        bookcases:\n"
      "          - {id: A1, pose: [1.2, 0.0, " +
          std::to_string(yaw_degrees) + "], modules: " + std::to_string(modules) + "}\n",
      "test");
}

TEST(ProceduralLibraryTest, BooksStandInShelfOrderExceptTheMisplacedOnes) {
  const GeneratedLibrary library = generate_books(one_bookcase(), {}, {}, 7);
  ASSERT_GT(library.books.size(), 300u);  // a full UJI bookcase holds several hundred books
  const lcc::CallNumber* previous = nullptr;
  lcc::CallNumber number;
  for (const GeneratedBook& book : library.books) {
    if (book.flags.misplaced) continue;
    lcc::CallNumber current = lcc::parse_or_throw(book.call_number);
    if (previous) {
      EXPECT_TRUE(lcc::compare(*previous, current) < 0) << book.call_number;
    }
    number = current;
    previous = &number;
  }
  EXPECT_EQ(library.first_call_numbers.size(), 1u);
  EXPECT_EQ(library.first_call_numbers[0].second, library.books[0].call_number);
}

TEST(ProceduralLibraryTest, OrderRunsLeftToRightTopToBottomModuleByModule) {
  const GeneratedLibrary library = generate_books(one_bookcase(), {}, {}, 3);
  for (std::size_t i = 1; i < library.books.size(); ++i) {
    const GeneratedBook& a = library.books[i - 1];
    const GeneratedBook& b = library.books[i];
    const auto place = [](const GeneratedBook& x) { return std::tuple(x.module, x.shelf, x.slot); };
    EXPECT_LT(place(a), place(b));
    if (a.module == b.module && a.shelf == b.shelf) {
      // seen from the robot (bookcase yaw -90), left to right is world -y
      EXPECT_GT(a.position[1], b.position[1]);
    }
    if (a.module == b.module && b.shelf == a.shelf + 1) {
      EXPECT_GT(a.position[2], b.position[2]);  // top first
    }
  }
}

TEST(ProceduralLibraryTest, BooksFitTheirShelvesWithoutOverlapping) {
  const BookParameters params;
  const GeneratedLibrary library = generate_books(one_bookcase(), params, {}, 11);
  std::map<std::tuple<int, int>, double> right_edge;
  for (const GeneratedBook& b : library.books) {
    EXPECT_GE(b.size[0], params.width_min);
    EXPECT_LE(b.size[0], params.width_max);
    EXPECT_LE(b.size[2], 0.30);
    // along the shelf the bookcase's x is world -y here; tilted books take their footprint
    const double footprint = b.size[0] * std::cos(b.tilt) + b.size[2] * std::sin(std::abs(b.tilt));
    const double left = -b.position[1] - footprint / 2;
    const auto key = std::tuple(b.module, b.shelf);
    if (right_edge.count(key)) {
      EXPECT_GT(left, right_edge[key]) << "book " << b.id << " overlaps its left neighbour";
    }
    right_edge[key] = left + footprint;
    EXPECT_GT(b.mass, 0.05);
  }
}

TEST(ProceduralLibraryTest, LabelsSitOnTheSpineFacingOut) {
  const GeneratedLibrary library = generate_books(one_bookcase(), {}, {}, 5);
  for (const GeneratedBook& b : library.books) {
    const auto& A = b.label_corners[0];
    const auto& B = b.label_corners[1];
    const auto& C = b.label_corners[2];
    const auto& D = b.label_corners[3];
    // seen from the robot (looking along +x): A left of B (+y), A above D
    EXPECT_GT(A[1], B[1]);
    EXPECT_GT(A[2], D[2]);
    EXPECT_NEAR(std::hypot(A[1] - B[1], A[2] - B[2]), b.label_size[0], 1e-9);
    EXPECT_NEAR(std::hypot(C[1] - B[1], C[2] - B[2], C[0] - B[0]), b.label_size[1], 1e-9);
    // in front of the spine face, within the spine's width
    if (!b.flags.tilted) {
      EXPECT_NEAR(A[0], b.position[0] - b.size[1] / 2 - 3e-4, 1e-9);
      EXPECT_LE(std::abs(A[1] - b.position[1]), b.size[0] / 2 + 1e-9);
    }
    EXPECT_LT(D[2], b.position[2]);  // labels sit low on the spine
  }
}

TEST(ProceduralLibraryTest, ALeaningBookRestsPastItsBalanceOnAnUprightNeighbourThatHoldsIt) {
  BookParameters params;
  params.tilt_probability = 1.0;
  params.tilt_max = units::radians(10.0);
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const GeneratedLibrary library = generate_books(one_bookcase(), params, {}, seed);
    int leaning = 0;
    const auto footprint = [](const GeneratedBook& b) {
      return b.size[0] * std::cos(b.tilt) + b.size[2] * std::sin(std::abs(b.tilt));
    };
    for (std::size_t i = 0; i < library.books.size(); ++i) {
      const GeneratedBook& b = library.books[i];
      if (b.tilt == 0.0) continue;
      ++leaning;
      EXPECT_TRUE(b.flags.tilted);
      EXPECT_LE(std::abs(b.tilt), params.tilt_max + 1e-12);
      // its centre of mass 3 degrees past the bottom corner it stands on
      EXPECT_GE(std::abs(b.tilt), std::atan(b.size[0] / b.size[2]) + units::radians(3.0) - 1e-9);
      // the neighbour it leans toward is on its shelf, upright, and tall enough that the top
      // corner rests on its side 0.2 mm away (along the shelf, world -y here)
      const std::size_t other = b.tilt > 0.0 ? i + 1 : i - 1;
      ASSERT_LT(other, library.books.size());
      const GeneratedBook& n = library.books[other];
      ASSERT_EQ(n.shelf, b.shelf);
      ASSERT_EQ(n.module, b.module);
      EXPECT_EQ(n.tilt, 0.0);
      EXPECT_GE(n.size[2], b.size[2] * std::cos(b.tilt) + 0.005 - 1e-9);
      const double side_gap = b.tilt > 0.0 ? (-n.position[1] - n.size[0] / 2) - (-b.position[1] + footprint(b) / 2)
                                           : (-b.position[1] - footprint(b) / 2) - (-n.position[1] + n.size[0] / 2);
      EXPECT_NEAR(side_gap, 2e-4, 1e-9) << b.call_number;
      // and heavy enough not to tip under it: the leaning book's overturning moment about its
      // corner, held twice over by the neighbour's weight about its far corner (volumes for
      // masses: one density)
      const double overturning = b.size[0] * b.size[1] * b.size[2] *
                                 (0.5 * b.size[2] * std::sin(std::abs(b.tilt)) - 0.5 * b.size[0] * std::cos(b.tilt));
      EXPECT_GT(overturning, 0.0) << b.call_number;
      EXPECT_LE(2.0 * overturning, n.size[0] * n.size[1] * n.size[2] * 0.5 * n.size[0] + 1e-15) << b.call_number;
    }
    EXPECT_GT(leaning, 5) << "seed " << seed;
  }
}

TEST(ProceduralLibraryTest, FlagsFollowTheirFractions) {
  BookParameters params;
  params.misplaced_fraction = 0.04;
  params.missing_fraction = 0.03;
  params.tilt_probability = 0.3;
  params.tilt_max = units::radians(10.0);  // the default 2.9 degrees is short of any book's balance
  LabelParameters labels;
  labels.aged_fraction = 0.2;
  const GeneratedLibrary library = generate_books(one_bookcase(), params, labels, 2);
  const double n = static_cast<double>(library.books.size());
  int misplaced = 0, missing = 0, tilted = 0, faded = 0, pressed = 0;
  for (const GeneratedBook& b : library.books) {
    misplaced += b.flags.misplaced;
    missing += b.flags.missing;
    tilted += b.flags.tilted;
    faded += b.flags.faded_label;
    pressed += b.flags.pressed;
    if (b.flags.faded_label) {
      EXPECT_LE(b.label_brightness, labels.aged_brightness_max);
    }
  }
  EXPECT_NEAR(misplaced / n, 0.04, 0.015);
  EXPECT_NEAR(missing / n, 0.03, 0.015);
  // a book leans only where it can rest on a neighbour (the test above): fewer than are drawn
  EXPECT_GT(tilted, 0);
  EXPECT_LT(tilted / n, 0.3);
  EXPECT_NEAR(faded / n, 0.2, 0.06);
  EXPECT_GT(pressed, 0);
}

TEST(ProceduralLibraryTest, EqualBoundsAndHeavyMisplacementStillWork) {
  BookParameters fixed;
  fixed.width_min = fixed.width_max = fixed.width_mode = 0.02;  // one width for all
  fixed.misplaced_fraction = 0.5;
  const GeneratedLibrary library = generate_books(one_bookcase(), fixed, {}, 1);
  std::vector<std::string> sorted;
  for (const GeneratedBook& b : library.books) sorted.push_back(b.call_number);
  std::sort(sorted.begin(), sorted.end(), [](const std::string& a, const std::string& b) {
    return lcc::compare(lcc::parse_or_throw(a), lcc::parse_or_throw(b)) < 0;
  });
  int misplaced = 0;
  for (std::size_t i = 0; i < library.books.size(); ++i) {
    EXPECT_DOUBLE_EQ(library.books[i].size[0], 0.02);
    if (!library.books[i].flags.misplaced) continue;
    ++misplaced;
    EXPECT_NE(library.books[i].call_number, sorted[i]) << "book " << i << " is flagged misplaced in its own place";
  }
  EXPECT_GT(misplaced, static_cast<int>(library.books.size()) / 3);
}

TEST(ProceduralLibraryTest, LabelsThatCannotFitAreInputErrors) {
  LabelParameters high;
  high.bottom = 0.29;
  EXPECT_THAT([&] { generate_books(one_bookcase(), {}, high, 1); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("labels.bottom")));
}

TEST(ProceduralLibraryTest, SameSeedSameBooks) {
  const GeneratedLibrary a = generate_books(one_bookcase(), {}, {}, 21), b = generate_books(one_bookcase(), {}, {}, 21);
  ASSERT_EQ(a.books.size(), b.books.size());
  for (std::size_t i = 0; i < a.books.size(); ++i) {
    EXPECT_EQ(a.books[i].call_number, b.books[i].call_number);
    EXPECT_EQ(a.books[i].position, b.books[i].position);
  }
}

TEST(ProceduralLibraryTest, ImpossibleShelvesAreInputErrors) {
  BookParameters tall;
  tall.height_min = 0.4;
  tall.height_max = 0.5;
  EXPECT_THAT([&] { generate_books(one_bookcase(), tall, {}, 1); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("too low or too shallow")));
  BookParameters wide;
  wide.width_min = 0.85;
  wide.width_max = 0.89;
  wide.width_mode = 0.87;
  EXPECT_THAT([&] { generate_books(one_bookcase(), wide, {}, 1); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("too narrow for a single book")));
}

TEST(ProceduralLibraryTest, ParametersReadFromYamlWithRanges) {
  const YamlFields books = YamlFields::load_string("width: [0.02, 0.05]\ntilt_max: 4\n", "s.yaml");
  const BookParameters p = read_book_parameters(books);
  EXPECT_DOUBLE_EQ(p.width_min, 0.02);
  EXPECT_NEAR(p.tilt_max, units::radians(4.0), 1e-12);
  EXPECT_THROW(read_book_parameters(YamlFields::load_string("width: [0.05, 0.02]\n", "s.yaml")), InputError);
  EXPECT_THROW(read_book_parameters(YamlFields::load_string("colour: red\n", "s.yaml")), InputError);
  EXPECT_THROW(read_label_parameters(YamlFields::load_string("fonts: []\n", "s.yaml")), InputError);
  EXPECT_EQ(read_label_parameters(YamlFields::load_string("variety: held_out\n", "s.yaml")).variety, "held_out");
  EXPECT_THAT([] { read_label_parameters(YamlFields::load_string("variety: fancy\n", "s.yaml")); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("variety")));
  EXPECT_THAT(
      [] {
        read_label_parameters(YamlFields::load_string("variety: development\nfonts: [DejaVuSans.ttf]\n", "s.yaml"));
      },
      ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("fonts")));
}

TEST(ProceduralLibraryTest, ALabelVarietyChangesTheArtAndNothingElse) {
  LabelParameters plain, varied;
  varied.variety = "held_out";
  const GeneratedLibrary a = generate_books(one_bookcase(), {}, plain, 5);
  const GeneratedLibrary b = generate_books(one_bookcase(), {}, varied, 5);
  ASSERT_EQ(a.books.size(), b.books.size());
  std::set<std::string> fonts;
  for (std::size_t i = 0; i < a.books.size(); ++i) {
    EXPECT_EQ(a.books[i].call_number, b.books[i].call_number);
    EXPECT_EQ(a.books[i].position, b.books[i].position);
    EXPECT_EQ(a.books[i].label_size, b.books[i].label_size);
    EXPECT_TRUE(a.books[i].label_style.plain());
    EXPECT_EQ(a.books[i].label_style.font, a.books[i].font);
    EXPECT_EQ(b.books[i].label_style.font, b.books[i].font);
    fonts.insert(b.books[i].font);
  }
  const std::vector<std::string>& held_out = held_out_label_variety().fonts;
  for (const std::string& font : fonts) EXPECT_THAT(held_out, ::testing::Contains(font));
  EXPECT_GT(fonts.size(), 5u);
}

}  // namespace
}  // namespace librarian::scene

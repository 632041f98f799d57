#include "librarian/scene/collection.h"

#include <gtest/gtest.h>

#include <set>

#include "librarian/lcc/shelf_key.h"

namespace librarian::scene {
namespace {

TEST(CollectionTest, DistinctCallNumbersInShelfOrder) {
  const auto items = generate_collection(800, 5);
  ASSERT_EQ(items.size(), 800u);
  std::set<std::string> keys;
  for (std::size_t i = 0; i < items.size(); ++i) {
    EXPECT_TRUE(keys.insert(lcc::shelf_key(items[i].call_number)).second) << items[i].call_number.canonical();
    if (i > 0) {
      EXPECT_TRUE(lcc::compare(items[i - 1].call_number, items[i].call_number) < 0);
    }
    EXPECT_FALSE(items[i].title.empty());
  }
}

TEST(CollectionTest, NeighboursShareClassesAndCutterLetters) {
  const auto items = generate_collection(1000, 9);
  int same_class = 0, same_cutter_letter = 0, volumes = 0;
  for (std::size_t i = 1; i < items.size(); ++i) {
    const auto& a = items[i - 1].call_number;
    const auto& b = items[i].call_number;
    if (a.class_letters == b.class_letters && a.class_integer == b.class_integer) {
      ++same_class;
      if (!a.cutters.empty() && !b.cutters.empty() && a.cutters[0].letter == b.cutters[0].letter) ++same_cutter_letter;
    }
    if (!b.extras.empty()) ++volumes;
  }
  // the hard cases for search and OCR: most neighbours differ only after the class
  EXPECT_GT(same_class, 600);
  EXPECT_GT(same_cutter_letter, 300);
  EXPECT_GT(volumes, 10);
}

TEST(CollectionTest, SameSeedSameCollection) {
  const auto a = generate_collection(200, 42), b = generate_collection(200, 42), c = generate_collection(200, 43);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].call_number, b[i].call_number);
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) differs = differs || !(a[i].call_number == c[i].call_number);
  EXPECT_TRUE(differs);
}

TEST(CollectionTest, ShelflistingFormsAreDrawnApartAndFileInOrder) {
  // at 0 the collection is the one the seed gave before the forms (they draw from their own stream)
  const auto plain = generate_collection(300, 42), zero = generate_collection(300, 42, 0.0);
  for (std::size_t i = 0; i < plain.size(); ++i) EXPECT_EQ(plain[i].call_number, zero[i].call_number);
  const auto items = generate_collection(1500, 7, 0.5);
  int maps = 0, scores = 0, ordinals = 0;
  std::set<std::string> keys;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const lcc::CallNumber& n = items[i].call_number;
    EXPECT_TRUE(keys.insert(lcc::shelf_key(n)).second) << n.canonical();
    if (i > 0) {
      EXPECT_TRUE(lcc::compare(items[i - 1].call_number, n) < 0) << n.canonical();
    }
    // what the label prints reads back as the same call number
    const lcc::ParseResult back = lcc::parse(n.canonical());
    ASSERT_TRUE(back.ok()) << n.canonical() << ": " << back.error.reason;
    EXPECT_EQ(*back.value, n) << n.canonical();
    std::string printed;
    for (const std::string& line : n.label_lines()) {
      if (line.empty()) continue;
      if (!printed.empty()) printed.push_back(' ');
      printed.append(line);
    }
    EXPECT_EQ(lcc::parse_or_throw(printed), n) << printed;
    maps += n.class_letters == "G" && n.cutters.size() == 2 && !n.cutters[0].date.empty();
    scores += n.class_letters == "M" && !n.extras.empty() &&
              std::string_view("op k b d bwv").find(n.extras.front().word) != std::string_view::npos;
    ordinals += n.class_letters == "D" && !n.class_date.empty() && n.class_date.back() >= 'a';
  }
  EXPECT_GT(maps, 50);
  EXPECT_GT(scores, 50);
  EXPECT_GT(ordinals, 50);
}

}  // namespace
}  // namespace librarian::scene

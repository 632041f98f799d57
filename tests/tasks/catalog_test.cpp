#include "librarian/tasks/catalog.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "librarian/common/error.h"
#include "support/paths.h"

namespace librarian::tasks {
namespace {

using ::testing::HasSubstr;

TEST(CatalogTest, RecordsAreFoundByCallNumberAndOrderedAsTheShelves) {
  const Catalog catalog({{"QA76.73 .C15 1995", "Programming in C", "Kernighan", 1995, 24},
                         {"PQ585 .H568 2021", {}, {}, std::nullopt, std::nullopt},
                         {"QA76.5 .B3", "Computers", {}, std::nullopt, 31}});
  EXPECT_EQ(catalog.size(), 3u);
  ASSERT_NE(catalog.find("QA76.73 .C15 1995"), nullptr);
  EXPECT_EQ(catalog.find("QA76.73 .C15 1995")->title, "Programming in C");
  EXPECT_EQ(catalog.find("QA76.73 .C15 1995")->height_cm, std::optional<int>(24));
  EXPECT_EQ(catalog.find("QA 76.73 .C15 1995"), nullptr);  // canonical numbers only
  EXPECT_EQ(catalog.find("ZZ1 .A1"), nullptr);
  EXPECT_EQ(catalog.in_shelf_order(),
            (std::vector<std::string>{"PQ585 .H568 2021", "QA76.5 .B3", "QA76.73 .C15 1995"}));
  // the index matches a misread against the records
  const auto match = catalog.index().match("QA76.73 .C1S 1995");
  ASSERT_TRUE(match.has_value());
  EXPECT_EQ(match->call_number, "QA76.73 .C15 1995");
}

TEST(CatalogTest, ARecordThatIsNoCanonicalCallNumberIsAnInputError) {
  EXPECT_THROW(Catalog({{"QA 76.73 .C15 1995", {}, {}, std::nullopt, std::nullopt}}), InputError);
  EXPECT_THROW(Catalog({{"not a call number", {}, {}, std::nullopt, std::nullopt}}), InputError);
  EXPECT_THAT(
      [] {
        Catalog({{"QA76 .A1", {}, {}, std::nullopt, 0}});
      },
      ::testing::ThrowsMessage<InputError>(HasSubstr("a height of 0 cm")));
  // a number listed twice is found as its first record
  const Catalog twice({{"QA76 .A1", "first", {}, std::nullopt, 20}, {"QA76 .A1", "second", {}, std::nullopt, 21}});
  EXPECT_EQ(twice.find("QA76 .A1")->title, "first");
}

TEST(CatalogTest, AFileListsCallNumbersOneALineAndNamesTheLineOfABadOne) {
  testing::TempDir dir("catalog");
  const auto file = dir.path() / "codes.txt";
  std::ofstream(file) << "# the shelf\nQA 76.73 .C15 1995\n\n  PQ585 .H568 2021  # a comment\n";
  const Catalog catalog = Catalog::load_file(file);
  EXPECT_EQ(catalog.size(), 2u);
  EXPECT_NE(catalog.find("QA76.73 .C15 1995"), nullptr);
  EXPECT_FALSE(catalog.find("QA76.73 .C15 1995")->height_cm.has_value());
  std::ofstream(file) << "QA76 .A1\nQQ .\n";
  try {
    Catalog::load_file(file);
    FAIL() << "a bad line was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("codes.txt:2"));
  }
  std::ofstream(file) << "# nothing\n";
  EXPECT_THAT([&] { Catalog::load_file(file); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("lists no call numbers")));
  EXPECT_THROW(Catalog::load_file(dir.path() / "missing.txt"), InputError);
}

TEST(CatalogTest, AFileRecordsHeightYearTitleAndAuthorInTabSeparatedFields) {
  testing::TempDir dir("catalog_tsv");
  const auto file = dir.path() / "catalog.tsv";
  std::ofstream(file) << "QA76.73 .C15 1995\t24\t1995\tProgramming in C #2\tKernighan\nPQ585 .H568 2021\t\t\t\t\n"
                      << "QA76.5 .B3\t31\n";
  const Catalog catalog = Catalog::load_file(file);
  ASSERT_EQ(catalog.size(), 3u);
  const CatalogRecord* c = catalog.find("QA76.73 .C15 1995");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->height_cm, std::optional<int>(24));
  EXPECT_EQ(c->year, std::optional<int>(1995));
  EXPECT_EQ(c->title, "Programming in C #2");  // a '#' past the call number is the title's
  EXPECT_EQ(c->author, "Kernighan");
  EXPECT_FALSE(catalog.find("PQ585 .H568 2021")->height_cm.has_value());
  EXPECT_EQ(catalog.find("QA76.5 .B3")->height_cm, std::optional<int>(31));
  // what catalog_file_text writes reads back the same
  std::ofstream(file) << catalog_file_text(catalog);
  const Catalog again = Catalog::load_file(file);
  ASSERT_EQ(again.size(), 3u);
  EXPECT_EQ(again.find("QA76.73 .C15 1995")->title, "Programming in C #2");
  EXPECT_EQ(again.find("QA76.5 .B3")->height_cm, std::optional<int>(31));
}

TEST(CatalogTest, AFieldOutOfRangeNamesTheFileAndLine) {
  testing::TempDir dir("catalog_bad_tsv");
  const auto file = dir.path() / "catalog.tsv";
  const auto error_of = [&](const std::string& text) {
    std::ofstream(file) << text;
    try {
      Catalog::load_file(file);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error_of("QA76 .A1\n QA77 .B2\ttall\n"), HasSubstr("catalog.tsv:2: the height (cm) 'tall'"));
  EXPECT_THAT(error_of("QA76 .A1\t0\n"), HasSubstr("catalog.tsv:1: a height of 0 cm"));
  EXPECT_THAT(error_of("QA76 .A1\t20\t19x5\n"), HasSubstr("the year '19x5'"));
  EXPECT_THAT(error_of("\t20\n"), HasSubstr("catalog.tsv:1: fields without a call number"));
  EXPECT_THAT(error_of("QA76 .A1\t1\t2\t3\t4\t5\n"), HasSubstr("more than 5"));
}

}  // namespace
}  // namespace librarian::tasks

#include "librarian/library/library_database.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sqlite3.h>

#include <fstream>

#include "librarian/common/error.h"
#include "support/paths.h"

namespace librarian::library {
namespace {

using ::testing::HasSubstr;

LibraryDescription three_bookcases() {
  return load_library_string(R"(name: test
buildings:
  - id: main
    floors:
      - id: ground
        bookcases:
          - {id: B1, pose: [1, 0, 0], first_call_number: "A 1"}
          - {id: B2, pose: [3, 0, 0], first_call_number: "QA 76 .C15"}
          - {id: B3, pose: [5, 0, 0], first_call_number: "TJ 211"}
)",
                             "test");
}

lcc::CallNumber cn(const char* text) { return lcc::parse_or_throw(text); }

TEST(LibraryDatabaseTest, LocatesTheBookcaseByItsFirstCallNumber) {
  testing::TempDir dir("library_db");
  LibraryDatabase db = LibraryDatabase::create(dir.path() / "library.sqlite", three_bookcases());
  EXPECT_EQ(db.locate(cn("QA 76 .C15"))->bookcase, "B2");  // its own first book
  EXPECT_EQ(db.locate(cn("QA 76 .C14"))->bookcase, "B1");
  EXPECT_EQ(db.locate(cn("QL 669.2 .I58 1987"))->bookcase, "B2");
  EXPECT_EQ(db.locate(cn("Z 1"))->bookcase, "B3");
  EXPECT_DOUBLE_EQ(db.locate(cn("Z 1"))->pose.x, 5.0);
  EXPECT_EQ(db.locate(cn("Z 1"))->floor, "ground");
}

TEST(LibraryDatabaseTest, CatalogAnswersTitleAndCallNumberQueries) {
  testing::TempDir dir("library_catalog");
  LibraryDatabase db = LibraryDatabase::create(dir.path() / "library.sqlite", three_bookcases());
  db.add_to_catalog({{"Robot Vision", "Horn", "TA1634 .H67 1986", "B3"},
                     {"The Art of Computer Programming", "Knuth", "QA76.6 .K64 1997 v.1", "B2"},
                     {"The Art of Computer Programming", "Knuth", "QA76.6 .K64 1997 v.2", "B2"}});
  EXPECT_EQ(db.catalog_size(), 3u);
  const auto found = db.find_title("  the art of computer programming ");
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].call_number, "QA76.6 .K64 1997 v.1");  // in shelf order
  EXPECT_EQ(db.find_call_number(cn("TA 1634 .H67 1986"))->title, "Robot Vision");
  EXPECT_FALSE(db.find_call_number(cn("TA 1634 .H68")).has_value());
  EXPECT_TRUE(db.find_title("No Such Book").empty());
}

TEST(LibraryDatabaseTest, AFailedWriteLeavesNothingHalfWritten) {
  testing::TempDir dir("library_atomic");
  LibraryDatabase db = LibraryDatabase::create(dir.path() / "library.sqlite", three_bookcases());
  db.add_to_catalog({{"First", "A", "QA1", "B2"}});
  EXPECT_THAT(
      [&] {
        db.add_to_catalog({{"Second", "B", "QA2", "B2"}, {"Broken", "C", "IA 1", "B2"}});
      },
      ::testing::ThrowsMessage<InputError>(HasSubstr("catalog entry 2 ('Broken')")));
  EXPECT_EQ(db.catalog_size(), 1u);  // "Second" was rolled back with "Broken"
  EXPECT_THROW(db.add_to_catalog({{"Lost", "D", "QA3", "B9"}}), InputError);
  EXPECT_EQ(db.catalog_size(), 1u);
}

TEST(LibraryDatabaseTest, ObservationsUpdateTheRepresentationAndPersist) {
  testing::TempDir dir("library_observe");
  const auto path = dir.path() / "library.sqlite";
  {
    LibraryDatabase db = LibraryDatabase::create(path, three_bookcases());
    db.record_observations({{"B2", 0, 0, "QA 70 .A1", 12.5}, {"B2", 0, 0, "QA 71", 13.0}, {"B2", 1, 3, "QB 1", 14.0}});
    // the robot saw that B2 really starts earlier
    db.set_first_call_number("B2", cn("QA 70 .A1"));
    EXPECT_THROW(db.set_first_call_number("B9", cn("QA 1")), InputError);
    EXPECT_THAT(
        [&] {
          db.record_observations({{"B2", 7, 0, "QA 1", 1.0}});
        },
        ::testing::ThrowsMessage<InputError>(HasSubstr("has no module 7")));
  }
  const LibraryDatabase reopened = LibraryDatabase::open(path);
  const auto seen = reopened.observations("B2", 0, 0);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].call_number, "QA70 .A1");
  EXPECT_DOUBLE_EQ(seen[1].seen_at, 13.0);
  EXPECT_EQ(reopened.locate(cn("QA 70 .B1"))->bookcase, "B2");
}

TEST(LibraryDatabaseTest, MissingForeignAndCorruptFilesAreClearErrors) {
  testing::TempDir dir("library_bad");
  EXPECT_THAT([&] { LibraryDatabase::open(dir.path() / "missing.sqlite"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("no such library database")));
  const auto text = dir.path() / "text.sqlite";
  std::ofstream(text) << "this is not a database, just some text that is long enough to have a header........\n";
  EXPECT_THAT([&] { LibraryDatabase::open(text); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("not an SQLite database")));
  // a real database, truncated in the middle
  const auto good = dir.path() / "good.sqlite";
  {
    LibraryDatabase db = LibraryDatabase::create(good, three_bookcases());
    std::vector<CatalogEntry> many;
    for (int i = 1; i <= 2000; ++i) many.push_back({"Title " + std::to_string(i), "X", "QA" + std::to_string(i), "B2"});
    db.add_to_catalog(many);
  }
  std::filesystem::resize_file(good, std::filesystem::file_size(good) / 2);
  EXPECT_THROW(LibraryDatabase::open(good), InputError);
  EXPECT_THAT([&] { LibraryDatabase::create(good, three_bookcases()); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("already there")));
}

TEST(LibraryDatabaseTest, TheRarerFormsAreFoundByTheirKeysAndAFormerSchemaIsRefused) {
  testing::TempDir dir("library_forms");
  const auto path = dir.path() / "library.sqlite";
  {
    LibraryDatabase db = LibraryDatabase::create(path, three_bookcases());
    db.add_to_catalog({{"Atlas of the Nile", "Smith", "G4364.C6 1922 .S3", "B1"},
                       {"String quartets", "Beethoven", "M452 .B42 op.59 1990", "B1"},
                       {"The 77th Division", "Keane", "D570.3 77TH .K5", "B1"}});
    EXPECT_EQ(db.find_call_number(cn("G4364 .C6 1922 S3"))->title, "Atlas of the Nile");
    EXPECT_EQ(db.find_call_number(cn("M452.B42 OP. 59, 1990"))->author, "Beethoven");
    EXPECT_EQ(db.find_call_number(cn("D570.3 77th .K5"))->call_number, "D570.3 77th .K5");
    EXPECT_FALSE(db.find_call_number(cn("G4364 .C6 1923 .S3")).has_value());
  }
  // a database written with the keys of schema version 1 is not read with today's keys
  sqlite3* handle = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &handle), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(handle, "UPDATE meta SET value = '1' WHERE key = 'version'", nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(handle);
  EXPECT_THAT(
      [&] { LibraryDatabase::open(path); },
      ::testing::ThrowsMessage<InputError>(HasSubstr("another schema version (this program reads versions 2 and 3)")));
}

TEST(LibraryDatabaseTest, ObservationsKeepWhereAlongTheShelfTheCodeWasSeen) {
  testing::TempDir dir("library_positions");
  LibraryDatabase db = LibraryDatabase::create(dir.path() / "library.sqlite", three_bookcases());
  Observation placed{"B2", 1, 3, "QA 76.9 .A2", 12.0};
  placed.position = 0.42;
  db.record_observations({placed, {"B2", 1, 3, "QA 77 .B1", 13.0}});
  const auto seen = db.observations("B2", 1, 3);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].call_number, "QA76.9 .A2");
  ASSERT_TRUE(seen[0].position.has_value());
  EXPECT_DOUBLE_EQ(*seen[0].position, 0.42);
  EXPECT_FALSE(seen[1].position.has_value());
  EXPECT_EQ(db.first_call_number("B2"), "QA76 .C15");
  EXPECT_THAT([&] { db.first_call_number("B9"); }, ::testing::ThrowsMessage<InputError>(HasSubstr("no bookcase 'B9'")));
}

TEST(LibraryDatabaseTest, ADatabaseOfVersion2GainsThePositionsOfObservations) {
  testing::TempDir dir("library_v2");
  const auto path = dir.path() / "library.sqlite";
  {
    LibraryDatabase db = LibraryDatabase::create(path, three_bookcases());
    db.record_observations({{"B1", 0, 0, "A 5", 1.0}});
  }
  // what version 2 wrote: no position column
  sqlite3* handle = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &handle), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(handle,
                         "ALTER TABLE observations DROP COLUMN position; "
                         "UPDATE meta SET value = '2' WHERE key = 'version'",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(handle);
  LibraryDatabase db = LibraryDatabase::open(path);
  ASSERT_EQ(db.observations("B1", 0, 0).size(), 1u);
  EXPECT_FALSE(db.observations("B1", 0, 0)[0].position.has_value());
  Observation placed{"B1", 0, 0, "A 6", 2.0};
  placed.position = 0.1;
  db.record_observations({placed});
  EXPECT_DOUBLE_EQ(*LibraryDatabase::open(path).observations("B1", 0, 0)[1].position, 0.1);
}

}  // namespace
}  // namespace librarian::library

#include "librarian/search/bookcase_search.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "librarian/common/error.h"
#include "search/scripted_library.h"
#include "support/paths.h"

namespace librarian::search {
namespace {

using ::testing::HasSubstr;
using testing::ScriptedLibrary;

// three bookcases of 3 modules of 7 shelves, 25 books a shelf: QA1..QA525, QA526.., QA1051..
constexpr int kPerShelf = 25;
constexpr int kPerBookcase = 3 * 7 * kPerShelf;

library::LibraryDescription three_bookcases() {
  return library::load_library_string(R"(name: scripted
buildings:
  - id: main
    floors:
      - id: ground
        bookcases:
          - {id: A, pose: [1, 0, 0], first_call_number: "QA 1"}
          - {id: B, pose: [4, 0, 0], first_call_number: "QA 526"}
          - {id: C, pose: [7, 0, 0], first_call_number: "QA 1051"}
)",
                                      "scripted.yaml");
}

class BookcaseSearchTest : public ::testing::Test {
 protected:
  BookcaseSearchTest()
      : dir_("bookcase_search"),
        library_(three_bookcases()),
        database_(library::LibraryDatabase::create(dir_.path() / "library.sqlite", library_)),
        shelves_(ScriptedLibrary::filled(library_, kPerShelf)) {}

  SearchResult search(int n, SearchOptions options = {}) {
    options.use_memory = options.use_memory && memory_;
    return search_book(library_, database_, lcc::parse_or_throw(ScriptedLibrary::code(n)), shelves_, options);
  }

  ::librarian::testing::TempDir dir_;
  library::LibraryDescription library_;
  library::LibraryDatabase database_;
  ScriptedLibrary shelves_;
  bool memory_ = false;  // each search as if the first, unless a test says otherwise
};

TEST_F(BookcaseSearchTest, FindsEveryBookWhereTheShelfOrderPutsIt) {
  // every 7th book of bookcase B, so every shelf, first, middle and last places included
  for (int n = kPerBookcase + 1; n <= 2 * kPerBookcase; n += 7) {
    const SearchResult result = search(n);
    const auto truth = shelves_.find(ScriptedLibrary::code(n));
    ASSERT_EQ(result.verdict, SearchVerdict::found) << n << "\n" << to_json(result).dump(1);
    EXPECT_EQ(*result.place, truth->first) << n;
    EXPECT_EQ(result.bookcases_visited, std::vector<std::string>{"B"}) << n;
  }
}

TEST_F(BookcaseSearchTest, TakesFewerLooksThanTheNaiveScanOfEveryShelf) {
  double smart = 0.0, naive = 0.0;
  int searches = 0;
  for (int n = kPerBookcase + 3; n <= 2 * kPerBookcase; n += 11, ++searches) {
    const double start = shelves_.clock;
    ASSERT_EQ(search(n).verdict, SearchVerdict::found);
    smart += shelves_.clock - start;
    const double naive_start = shelves_.clock;
    const SearchResult baseline =
        naive_search(library_, database_, lcc::parse_or_throw(ScriptedLibrary::code(n)), shelves_);
    ASSERT_EQ(baseline.verdict, SearchVerdict::found);
    naive += shelves_.clock - naive_start;
  }
  // the issue's target is 3x on a full bookcase; on this model of the looks the margin is wide
  EXPECT_LT(3.0 * smart, naive) << "search " << smart / searches << " s, naive " << naive / searches << " s";
}

TEST_F(BookcaseSearchTest, ABookNotOnTheShelvesIsAbsentAfterTheAreaAroundItsPlace) {
  const int n = kPerBookcase + 300;
  shelves_.remove(ScriptedLibrary::code(n));
  const SearchResult result = search(n);
  EXPECT_EQ(result.verdict, SearchVerdict::absent);
  EXPECT_FALSE(result.place.has_value());
  ASSERT_TRUE(result.predicted.has_value());
  // the place the order predicts: where its neighbour stands
  EXPECT_EQ(*result.predicted, shelves_.find(ScriptedLibrary::code(n - 1))->first);
  EXPECT_THAT(result.steps.back(), HasSubstr("absent"));
}

TEST_F(BookcaseSearchTest, AMisplacedBookNearItsPlaceIsFoundInTheArea) {
  // put back a few books too far, and one on the shelf below
  const int n = kPerBookcase + 310, m = kPerBookcase + 420;
  const auto near = shelves_.find(ScriptedLibrary::code(n + 5));
  shelves_.move(ScriptedLibrary::code(n), near->first, near->second + 1);
  const auto home = shelves_.find(ScriptedLibrary::code(m))->first;
  shelves_.move(ScriptedLibrary::code(m), {home.bookcase, home.module, home.shelf + 1}, 18);
  for (const int book : {n, m}) {
    const SearchResult result = search(book);
    EXPECT_EQ(result.verdict, SearchVerdict::misplaced_found) << book << "\n" << to_json(result).dump(1);
    EXPECT_EQ(*result.place, shelves_.find(ScriptedLibrary::code(book))->first);
  }
  // one taken far away is not looked for there: absent
  const int far = kPerBookcase + 100;
  shelves_.move(ScriptedLibrary::code(far), {"B", 2, 6}, 10);
  EXPECT_EQ(search(far).verdict, SearchVerdict::absent);
}

TEST_F(BookcaseSearchTest, OneMisplacedCodeAmongTheFirstDoesNotMisleadADecision) {
  // a book of module 1 stands first on the bottom shelf of module 0, and one of module 0's
  // first shelf leads the bottom shelf of module 1
  const int target = kPerBookcase + 7 * kPerShelf + 40;  // module 1, shelf 1
  shelves_.move(ScriptedLibrary::code(target + 60), {"B", 0, 6}, 0);
  shelves_.move(ScriptedLibrary::code(kPerBookcase + 3), {"B", 1, 6}, 0);
  const SearchResult result = search(target);
  EXPECT_EQ(result.verdict, SearchVerdict::found) << to_json(result).dump(1);
  // trusting a single code, the same search is misled into module 0
  SearchOptions trusting;
  trusting.few = 1;
  EXPECT_NE(search(target, trusting).verdict, SearchVerdict::found);
}

TEST_F(BookcaseSearchTest, AnUnsureReadingIsLookedAtFromCloserBeforeItDecides) {
  const int n = kPerBookcase + 333;
  auto at = shelves_.find(ScriptedLibrary::code(n));
  shelves_.shelves[at->first][at->second].first_reading = SeenLabel{ScriptedLibrary::code(n), 0.4, 0.0};
  // and a neighbour misread as the target, unsure: the closer look tells them apart
  shelves_.shelves[at->first][at->second - 2].first_reading = SeenLabel{ScriptedLibrary::code(n), 0.5, 0.0};
  const SearchResult result = search(n);
  ASSERT_EQ(result.verdict, SearchVerdict::found);
  EXPECT_EQ(result.label.position, shelves_.shelves[at->first][at->second].position);
  EXPECT_GE(result.closer_looks, 2);
  EXPECT_GE(result.label.confidence, 0.8);
}

TEST_F(BookcaseSearchTest, AStaleFirstCodeSendsTheSearchBackAndIsCorrected) {
  // books QA518..QA525 moved on into bookcase B: the database still says B begins at QA526
  for (int n = 525; n >= 518; --n) shelves_.move(ScriptedLibrary::code(n), {"B", 0, 0}, 0);
  // QA520 is in B now, which the database puts in A; A ends before it
  const SearchResult result = search(520);
  EXPECT_EQ(result.verdict, SearchVerdict::found) << to_json(result).dump(1);
  EXPECT_EQ(result.place->bookcase, "B");
  EXPECT_EQ(result.bookcases_visited, (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(database_.first_call_number("B"), "QA518");
  // the next search goes there at once
  EXPECT_EQ(search(521).bookcases_visited, std::vector<std::string>{"B"});
}

TEST_F(BookcaseSearchTest, ABookcaseThatBeginsAfterTheBookSendsItToThePreviousOne) {
  // the database believes C begins at QA900 (it begins at QA1051): QA1000 is sought in C first
  database_.set_first_call_number("C", lcc::parse_or_throw("QA900"));
  const SearchResult result = search(1000);
  EXPECT_EQ(result.verdict, SearchVerdict::found) << to_json(result).dump(1);
  EXPECT_EQ(result.bookcases_visited, (std::vector<std::string>{"C", "B"}));
  EXPECT_EQ(database_.first_call_number("C"), "QA1051");
}

TEST_F(BookcaseSearchTest, ASecondRequestToTheSameBookcaseIsFaster) {
  memory_ = true;
  double first = 0.0, second = 0.0;
  for (int n = kPerBookcase + 20; n < 2 * kPerBookcase - 40; n += 97) {
    const double start = shelves_.clock;
    ASSERT_EQ(search(n).verdict, SearchVerdict::found);
    first += shelves_.clock - start;
  }
  int remembered = 0;
  for (int n = kPerBookcase + 25; n < 2 * kPerBookcase - 40; n += 97) {
    const double start = shelves_.clock;
    const SearchResult result = search(n);
    ASSERT_EQ(result.verdict, SearchVerdict::found);
    remembered += result.from_memory ? 1 : 0;
    second += shelves_.clock - start;
  }
  EXPECT_LT(second, 0.5 * first);
  EXPECT_GT(remembered, 0);
}

TEST_F(BookcaseSearchTest, ABookOnAShelfOutOfSightIsOutOfReachNotAbsent) {
  // the bottom two shelves of every module of B cannot be seen
  for (int m = 0; m < 3; ++m) shelves_.out_of_sight.insert({{"B", m, 5}, {"B", m, 6}});
  const int on_bottom = kPerBookcase + 7 * kPerShelf + 6 * kPerShelf + 10;  // module 1, shelf 6
  const SearchResult result = search(on_bottom);
  EXPECT_EQ(result.verdict, SearchVerdict::out_of_reach) << to_json(result).dump(1);
  ASSERT_TRUE(result.predicted.has_value());
  EXPECT_EQ(*result.predicted, (ShelfPlace{"B", 1, 5}));
  EXPECT_EQ(to_json(result)["verdict"], "out-of-reach");
  // one on a shelf it sees is found as before, and nothing out of sight was looked at
  const int seen = kPerBookcase + 2 * 7 * kPerShelf + 3 * kPerShelf + 7;  // module 2, shelf 3
  EXPECT_EQ(search(seen).verdict, SearchVerdict::found);
  const int views_before = shelves_.views + shelves_.sweeps;
  EXPECT_EQ(naive_search(library_, database_, lcc::parse_or_throw(ScriptedLibrary::code(on_bottom)), shelves_).verdict,
            SearchVerdict::absent);
  EXPECT_GT(shelves_.views + shelves_.sweeps, views_before);
  EXPECT_EQ(shelves_.looked_out_of_sight, 0);
}

TEST_F(BookcaseSearchTest, AStaleCodeThatSendsItEarlyIsCaughtWhereTheShelvesInSightEnd) {
  // the bottom two shelves of every module out of sight; books QA1051..QA1058 stand at C's
  // start while the database believes C begins at QA1059: A and B's ends are out of sight, so
  // B's last shelf in sight ends before QA1055, which might be below it or in C
  for (const char* id : {"A", "B", "C"}) {
    for (int m = 0; m < 3; ++m) shelves_.out_of_sight.insert({{id, m, 5}, {id, m, 6}});
  }
  database_.set_first_call_number("C", lcc::parse_or_throw("QA1059"));
  const SearchResult result = search(1055);
  EXPECT_EQ(result.verdict, SearchVerdict::found) << to_json(result).dump(1);
  EXPECT_EQ(result.place->bookcase, "C");
  EXPECT_EQ(result.bookcases_visited, (std::vector<std::string>{"B", "C"}));
  EXPECT_EQ(database_.first_call_number("C"), "QA1051");
  // one truly at B's end, out of sight, is still out of reach: C begins after it
  const SearchResult bottom = search(2 * kPerBookcase - 3);
  EXPECT_EQ(bottom.verdict, SearchVerdict::out_of_reach) << to_json(bottom).dump(1);
  EXPECT_EQ(bottom.predicted->bookcase, "B");
}

TEST_F(BookcaseSearchTest, RecordsWhatItReadWithWhereItStood) {
  const SearchResult result = search(kPerBookcase + 200);
  ASSERT_FALSE(result.observations.empty());
  const library::Observation& o = result.observations.front();
  const auto stored = database_.observations(o.bookcase, o.module, o.shelf);
  ASSERT_FALSE(stored.empty());
  EXPECT_TRUE(stored.front().position.has_value());
}

TEST_F(BookcaseSearchTest, OptionsOutOfRangeAreNamed) {
  SearchOptions options;
  options.few = 0;
  EXPECT_THAT([&] { search(5, options); }, ::testing::ThrowsMessage<InputError>(HasSubstr("'few'")));
  options = {};
  options.sure_confidence = 1.5;
  EXPECT_THAT([&] { search(5, options); }, ::testing::ThrowsMessage<InputError>(HasSubstr("'sure_confidence'")));
}

TEST(BookcaseSearchJsonTest, TheResultCarriesTheVerdictAndWhere) {
  SearchResult result;
  result.target = "QA5";
  result.verdict = SearchVerdict::misplaced_found;
  result.place = ShelfPlace{"A", 1, 2};
  result.label.position = 0.25;
  const nlohmann::json json = to_json(result);
  EXPECT_EQ(json["verdict"], "misplaced-found");
  EXPECT_EQ(json["place"]["module"], 1);
  EXPECT_DOUBLE_EQ(json["place"]["position"].get<double>(), 0.25);
  EXPECT_TRUE(json["predicted"].is_null());
}

}  // namespace
}  // namespace librarian::search

#include "librarian/search/bookcase_search.h"

#include <algorithm>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "librarian/common/error.h"

namespace librarian::search {

std::string to_string(const ShelfPlace& place) {
  return fmt::format("{} module {} shelf {}", place.bookcase, place.module, place.shelf);
}

const char* to_string(SearchVerdict verdict) {
  switch (verdict) {
    case SearchVerdict::found:
      return "found";
    case SearchVerdict::misplaced_found:
      return "misplaced-found";
    case SearchVerdict::absent:
      return "absent";
    case SearchVerdict::out_of_reach:
      return "out-of-reach";
  }
  return "absent";
}

void check_search_options(const SearchOptions& options) {
  const auto check = [](bool ok, const char* field, const std::string& range) {
    if (!ok) throw InputError(fmt::format("search option '{}' out of range: must be in {}", field, range));
  };
  check(options.few >= 1 && options.few <= 9, "few", "[1, 9]");
  check(options.sure_confidence >= 0.0 && options.sure_confidence <= 1.0, "sure_confidence", "[0, 1]");
  check(options.neighbourhood_half_width >= 0.0 && options.neighbourhood_half_width <= 2.0, "neighbourhood_half_width",
        "[0, 2] m");
  check(options.neighbourhood_shelves >= 0 && options.neighbourhood_shelves <= 3, "neighbourhood_shelves", "[0, 3]");
  check(options.max_bookcases >= 1 && options.max_bookcases <= 20, "max_bookcases", "[1, 20]");
  check(options.memory_margin >= 0.0 && options.memory_margin <= 1.0, "memory_margin", "[0, 1] m");
}

nlohmann::json to_json(const SearchResult& result) {
  nlohmann::json json{{"target", result.target},
                      {"verdict", to_string(result.verdict)},
                      {"views", result.views},
                      {"sweeps", result.sweeps},
                      {"closer_looks", result.closer_looks},
                      {"labels_read", result.labels_read},
                      {"from_memory", result.from_memory},
                      {"bookcases_visited", result.bookcases_visited},
                      {"steps", result.steps}};
  const auto place_json = [](const ShelfPlace& p) {
    return nlohmann::json{{"bookcase", p.bookcase}, {"module", p.module}, {"shelf", p.shelf}};
  };
  json["place"] = result.place ? place_json(*result.place) : nlohmann::json(nullptr);
  if (result.place) {
    json["place"]["position"] = result.label.position;
    json["place"]["confidence"] = result.label.confidence;
  }
  json["predicted"] = result.predicted ? place_json(*result.predicted) : nlohmann::json(nullptr);
  if (result.predicted) json["predicted"]["position"] = result.predicted_position;
  return json;
}

namespace {

/// A label's code against the target's, in shelf order.
enum class Relation { unread, before, target, after };

/// What a decision on a few codes says.
enum class Majority { none, before, after };

/// One search: the bookcase search of paper 001 with its stages as member functions.
class Searcher {
 public:
  Searcher(const library::LibraryDescription& library, library::LibraryDatabase* database,
           const lcc::CallNumber& target, ShelfViewer& viewer, const SearchOptions& options)
      : library_(library), database_(database), target_(target), viewer_(viewer), options_(options) {
    for (const auto& placed : library.bookcases()) bookcases_.push_back(placed.bookcase);
    if (bookcases_.empty()) throw InputError(library.source + ": the library has no bookcases to search");
    result_.target = target.canonical();
  }

  SearchResult search(int first_bookcase);
  SearchResult naive(int bookcase);

 private:
  /// How a stage ended: the search goes on (to another stage or bookcase) or it is over.
  enum class Next { done, previous_bookcase, next_bookcase, not_in_place, shelf_end };

  Next search_bookcase(int b);
  std::optional<Next> check_bookcase(int b);
  std::optional<Next> find_module(int b, int& module, int& lowest);
  std::optional<Next> find_shelf(int b, int module, int lowest, int& shelf);
  std::optional<std::pair<ShelfPlace, const std::vector<SeenLabel>*>> next_module_start(int b, int m);
  std::optional<Next> peek_next_bookcase(int b);
  Next sweep_for_target(const ShelfPlace& place, double from, double to);
  bool search_from_memory(int b);
  void search_neighbourhood();
  bool sweep_area(const ShelfPlace& place, double from, double to, bool misplaced);
  void correct_first_code(int b, const std::vector<SeenLabel>& labels);

  // the robot's eyes, counted and recorded
  const std::vector<SeenLabel>& view_start(const ShelfPlace& place);
  SeenLabel closer(const ShelfPlace& place, const SeenLabel& label);
  Relation relation(const SeenLabel& label) const;
  bool sure(const SeenLabel& label) const;
  void record(const ShelfPlace& place, const SeenLabel& label);
  Majority decide(const ShelfPlace& place, const std::vector<SeenLabel>& labels);
  bool found_in(const ShelfPlace& place, const std::vector<SeenLabel>& labels, bool misplaced);
  bool confirm(const ShelfPlace& place, const SeenLabel& label, bool misplaced);
  void predict(const ShelfPlace& place, double position);
  void step(const std::string& text) { result_.steps.push_back(text); }

  const library::Bookcase& bookcase(int b) const { return *bookcases_[static_cast<std::size_t>(b)]; }
  ShelfPlace place(int b, int module, int shelf) const { return {bookcase(b).id, module, shelf}; }
  int index_of(const std::string& id) const;
  std::optional<ShelfPlace> next_in_order(const ShelfPlace& place) const;
  std::optional<ShelfPlace> previous_in_order(const ShelfPlace& place) const;

  const library::LibraryDescription& library_;
  library::LibraryDatabase* database_;  // null: record nothing (the naive baseline)
  lcc::CallNumber target_;
  ShelfViewer& viewer_;
  SearchOptions options_;
  std::vector<const library::Bookcase*> bookcases_;
  std::map<ShelfPlace, std::vector<SeenLabel>> starts_;  // views at the shelves' left ends
  SearchResult result_;
};

int Searcher::index_of(const std::string& id) const {
  for (std::size_t i = 0; i < bookcases_.size(); ++i) {
    if (bookcases_[i]->id == id) return static_cast<int>(i);
  }
  throw InputError(fmt::format("{}: the database's bookcase '{}' is not in the library", library_.source, id));
}

std::optional<ShelfPlace> Searcher::next_in_order(const ShelfPlace& p) const {
  const library::Bookcase& b = bookcase(index_of(p.bookcase));
  if (p.shelf + 1 < b.shelves) return ShelfPlace{p.bookcase, p.module, p.shelf + 1};
  if (p.module + 1 < b.modules) return ShelfPlace{p.bookcase, p.module + 1, 0};
  return std::nullopt;
}

std::optional<ShelfPlace> Searcher::previous_in_order(const ShelfPlace& p) const {
  const library::Bookcase& b = bookcase(index_of(p.bookcase));
  if (p.shelf > 0) return ShelfPlace{p.bookcase, p.module, p.shelf - 1};
  if (p.module > 0) return ShelfPlace{p.bookcase, p.module - 1, b.shelves - 1};
  return std::nullopt;
}

Relation Searcher::relation(const SeenLabel& label) const {
  const lcc::ParseResult parsed = lcc::parse(label.text);
  if (!parsed.ok()) return Relation::unread;
  const auto order = lcc::compare(*parsed.value, target_);
  if (order < 0) return Relation::before;
  if (order > 0) return Relation::after;
  return Relation::target;
}

bool Searcher::sure(const SeenLabel& label) const {
  return label.confidence >= options_.sure_confidence && relation(label) != Relation::unread;
}

void Searcher::record(const ShelfPlace& place, const SeenLabel& label) {
  if (!sure(label)) return;
  library::Observation o{place.bookcase, place.module, place.shelf, label.text, viewer_.now()};
  o.position = label.position;
  result_.observations.push_back(o);
}

const std::vector<SeenLabel>& Searcher::view_start(const ShelfPlace& place) {
  auto cached = starts_.find(place);
  if (cached != starts_.end()) return cached->second;
  std::vector<SeenLabel> labels = viewer_.view(place, 0.0);
  ++result_.views;
  result_.labels_read += static_cast<int>(labels.size());
  for (const SeenLabel& label : labels) record(place, label);
  return starts_.emplace(place, std::move(labels)).first->second;
}

SeenLabel Searcher::closer(const ShelfPlace& place, const SeenLabel& label) {
  SeenLabel better = viewer_.look_closer(place, label);
  ++result_.closer_looks;
  ++result_.labels_read;
  record(place, better);
  return better;
}

void Searcher::predict(const ShelfPlace& place, double position) {
  result_.predicted = place;
  result_.predicted_position = position;
}

bool Searcher::confirm(const ShelfPlace& place, const SeenLabel& label, bool misplaced) {
  const SeenLabel checked = sure(label) ? label : closer(place, label);
  if (!sure(checked) || relation(checked) != Relation::target) return false;
  result_.verdict = misplaced ? SearchVerdict::misplaced_found : SearchVerdict::found;
  result_.place = place;
  result_.label = checked;
  step(fmt::format("{} at {:.2f} m of {}", misplaced ? "found out of place" : "found", checked.position,
                   to_string(place)));
  return true;
}

bool Searcher::found_in(const ShelfPlace& place, const std::vector<SeenLabel>& labels, bool misplaced) {
  for (const SeenLabel& label : labels) {
    if (relation(label) == Relation::target && confirm(place, label, misplaced)) return true;
  }
  return false;
}

Majority Searcher::decide(const ShelfPlace& place, const std::vector<SeenLabel>& labels) {
  // the first few sure codes, an unsure one looked at from closer first
  int before = 0, after = 0, counted = 0;
  for (const SeenLabel& label : labels) {
    if (counted == options_.few) break;
    const SeenLabel checked = sure(label) ? label : closer(place, label);
    if (!sure(checked)) continue;
    ++counted;
    (relation(checked) == Relation::after ? after : before) += 1;
  }
  if (counted == 0) return Majority::none;
  return 2 * after > counted ? Majority::after : Majority::before;
}

SearchResult Searcher::search(int first) {
  int b = first;
  step(fmt::format("the database puts {} in bookcase {}", result_.target, bookcase(b).id));
  if (options_.use_memory && search_from_memory(b)) return result_;
  std::vector<int> visited;
  while (true) {
    visited.push_back(b);
    result_.bookcases_visited.push_back(bookcase(b).id);
    const Next next = search_bookcase(b);
    if (next == Next::done) return result_;
    if (next == Next::previous_bookcase || next == Next::next_bookcase) {
      const int other = next == Next::previous_bookcase ? b - 1 : b + 1;
      const bool unvisited = std::find(visited.begin(), visited.end(), other) == visited.end();
      if (other >= 0 && other < static_cast<int>(bookcases_.size()) && unvisited &&
          static_cast<int>(visited.size()) < options_.max_bookcases) {
        step(fmt::format("on to bookcase {}", bookcase(other).id));
        b = other;
        continue;
      }
      step("no other bookcase to try: the book should stand here");
    }
    search_neighbourhood();
    return result_;
  }
}

SearchResult Searcher::naive(int b) {
  result_.bookcases_visited.push_back(bookcase(b).id);
  step(fmt::format("naive: every shelf of bookcase {} swept left to right", bookcase(b).id));
  const library::Bookcase& bc = bookcase(b);
  for (int m = 0; m < bc.modules; ++m) {
    for (int s = 0; s < bc.shelves; ++s) {
      if (!viewer_.can_view(place(b, m, s))) {
        step(fmt::format("{} is out of sight", to_string(place(b, m, s))));
        continue;
      }
      if (sweep_area(place(b, m, s), 0.0, bc.module_width, false)) return result_;
    }
  }
  step("not on any shelf");
  return result_;
}

Searcher::Next Searcher::search_bookcase(int b) {
  if (auto next = check_bookcase(b)) return *next;
  int module = 0, lowest = 0;
  if (auto next = find_module(b, module, lowest)) return *next;
  int shelf = 0;
  if (auto next = find_shelf(b, module, lowest, shelf)) return *next;
  // step 4: along the shelf, from the last label its first view showed
  const ShelfPlace p = place(b, module, shelf);
  const std::vector<SeenLabel>& start = view_start(p);
  const Next swept = sweep_for_target(p, start.empty() ? 0.0 : start.back().position, bookcase(b).module_width);
  if (swept == Next::shelf_end) step(fmt::format("{} ends before the book", to_string(p)));
  return swept == Next::shelf_end ? Next::not_in_place : swept;
}

std::optional<Searcher::Next> Searcher::check_bookcase(int b) {
  // step 1: the first codes of the uppermost shelf with books
  const library::Bookcase& bc = bookcase(b);
  for (int m = 0; m < bc.modules; ++m) {
    for (int s = 0; s < bc.shelves; ++s) {
      const ShelfPlace p = place(b, m, s);
      if (!viewer_.can_view(p)) continue;
      const std::vector<SeenLabel>& labels = view_start(p);
      if (labels.empty()) continue;
      correct_first_code(b, labels);
      if (found_in(p, labels, false)) return Next::done;
      if (decide(p, labels) == Majority::after) {
        step(fmt::format("bookcase {} begins after the book: it is in an earlier one", bc.id));
        predict(p, 0.0);
        return Next::previous_bookcase;
      }
      step(fmt::format("bookcase {} begins before the book", bc.id));
      return std::nullopt;
    }
  }
  step(fmt::format("bookcase {} holds no books", bc.id));
  predict(place(b, 0, 0), 0.0);
  return Next::next_bookcase;
}

std::optional<Searcher::Next> Searcher::find_module(int b, int& module, int& lowest) {
  // step 2: the first codes of each module's lowest shelf with books
  const library::Bookcase& bc = bookcase(b);
  for (int m = 0; m < bc.modules; ++m) {
    int s = bc.shelves - 1;
    while (s >= 0 && (!viewer_.can_view(place(b, m, s)) || view_start(place(b, m, s)).empty())) --s;
    if (s < 0) continue;
    // shelves below it the robot cannot see: the book may be there
    int unseen = -1;
    for (int below = bc.shelves - 1; below > s; --below) {
      if (!viewer_.can_view(place(b, m, below))) unseen = below;
    }
    const ShelfPlace p = place(b, m, s);
    const std::vector<SeenLabel>& labels = view_start(p);
    if (found_in(p, labels, false)) return Next::done;
    if (decide(p, labels) == Majority::after) {
      step(fmt::format("{} begins after the book: it is in module {}", to_string(p), m));
      module = m;
      lowest = s;
      return std::nullopt;
    }
    step(fmt::format("{} begins before the book: reading it", to_string(p)));
    const Next swept = sweep_for_target(p, labels.back().position, bc.module_width);
    if (swept != Next::shelf_end) return swept;
    if (unseen >= 0) {
      // below it the shelves out of sight, then the next module: its first codes tell
      if (const auto next = next_module_start(b, m)) {
        if (found_in(next->first, *next->second, false)) return Next::done;
        if (decide(next->first, *next->second) == Majority::before) continue;
      } else if (m + 1 == bc.modules) {
        if (const auto onward = peek_next_bookcase(b)) return *onward;
      }
      step(fmt::format("{} ends before the book: it would be on a shelf below, out of sight", to_string(p)));
      predict(place(b, m, unseen), 0.0);
      result_.verdict = SearchVerdict::out_of_reach;
      return Next::done;
    }
  }
  step(fmt::format("bookcase {} ends before the book", bc.id));
  predict(place(b, bc.modules - 1, bc.shelves - 1), bc.module_width);
  return Next::next_bookcase;
}

// the bookcase's last shelves in sight end before the book: before calling it out of reach,
// the next bookcase's first codes (a stale first code may have sent the search one early)
std::optional<Searcher::Next> Searcher::peek_next_bookcase(int b) {
  if (b + 1 >= static_cast<int>(bookcases_.size())) return std::nullopt;
  const library::Bookcase& next = bookcase(b + 1);
  for (int m = 0; m < next.modules; ++m) {
    for (int s = 0; s < next.shelves; ++s) {
      const ShelfPlace p = place(b + 1, m, s);
      if (!viewer_.can_view(p)) continue;
      const std::vector<SeenLabel>& labels = view_start(p);
      if (labels.empty()) continue;
      correct_first_code(b + 1, labels);
      if (found_in(p, labels, false)) {
        result_.bookcases_visited.push_back(next.id);
        return Next::done;
      }
      if (decide(p, labels) != Majority::before) {
        step(fmt::format("bookcase {} begins after the book", next.id));
        return std::nullopt;
      }
      step(fmt::format("bookcase {} begins before the book too: it is there", next.id));
      return Next::next_bookcase;
    }
  }
  return std::nullopt;
}

std::optional<std::pair<ShelfPlace, const std::vector<SeenLabel>*>> Searcher::next_module_start(int b, int m) {
  const library::Bookcase& bc = bookcase(b);
  if (m + 1 >= bc.modules) return std::nullopt;
  for (int s = 0; s < bc.shelves; ++s) {
    const ShelfPlace p = place(b, m + 1, s);
    if (!viewer_.can_view(p)) continue;
    const std::vector<SeenLabel>& labels = view_start(p);
    if (!labels.empty()) return std::make_pair(p, &labels);
  }
  return std::nullopt;
}

std::optional<Searcher::Next> Searcher::find_shelf(int b, int module, int lowest, int& shelf) {
  // step 3: up from the lowest shelf, the first whose first codes come before the book
  for (int s = lowest - 1; s >= 0; --s) {
    const ShelfPlace p = place(b, module, s);
    if (!viewer_.can_view(p)) continue;
    const std::vector<SeenLabel>& labels = view_start(p);
    if (labels.empty()) continue;
    if (found_in(p, labels, false)) return Next::done;
    if (decide(p, labels) == Majority::before) {
      step(fmt::format("{} begins before the book: it is on this shelf", to_string(p)));
      shelf = s;
      return std::nullopt;
    }
  }
  step(fmt::format("every shelf of module {} begins after the book", module));
  predict(place(b, module, 0), 0.0);
  return Next::not_in_place;
}

Searcher::Next Searcher::sweep_for_target(const ShelfPlace& p, double from, double to) {
  ++result_.sweeps;
  std::vector<Relation> recent;  // the last few sure codes
  double last_before = from;
  bool past = false;
  std::optional<SeenLabel> candidate;
  double resume = from;
  while (true) {
    candidate.reset();
    viewer_.sweep(p, resume, to, [&](const SeenLabel& label) {
      ++result_.labels_read;
      record(p, label);
      const Relation r = relation(label);
      if (r == Relation::target) {
        candidate = label;  // sure or not, it is confirmed with the sweep stopped
        return false;
      }
      if (!sure(label)) return true;
      recent.push_back(r);
      if (static_cast<int>(recent.size()) > options_.few) recent.erase(recent.begin());
      if (r == Relation::before) last_before = label.position;
      past = std::count(recent.begin(), recent.end(), Relation::after) >= options_.few / 2 + 1;
      return !past;
    });
    if (!candidate) break;
    if (confirm(p, *candidate, false)) return Next::done;
    resume = std::max(resume, candidate->position) + 0.001;
    if (resume >= to) break;
  }
  predict(p, last_before);
  if (!past) return Next::shelf_end;
  step(fmt::format("codes after the book at {:.2f} m of {}: it is not where it should be", last_before, to_string(p)));
  return Next::not_in_place;
}

bool Searcher::sweep_area(const ShelfPlace& p, double from, double to, bool misplaced) {
  ++result_.sweeps;
  std::optional<SeenLabel> candidate;
  double resume = from;
  while (resume < to) {
    candidate.reset();
    viewer_.sweep(p, resume, to, [&](const SeenLabel& label) {
      ++result_.labels_read;
      record(p, label);
      if (relation(label) != Relation::target) return true;
      candidate = label;
      return false;
    });
    if (!candidate) return false;
    if (confirm(p, *candidate, misplaced)) return true;
    resume = std::max(resume, candidate->position) + 0.001;
  }
  return false;
}

void Searcher::search_neighbourhood() {
  const ShelfPlace centre = *result_.predicted;
  const double x = result_.predicted_position, half = options_.neighbourhood_half_width;
  const library::Bookcase& bc = bookcase(index_of(centre.bookcase));
  step(fmt::format("searching {:.2f} m each side of {:.2f} m of {} and {} shelves above and below", half, x,
                   to_string(centre), options_.neighbourhood_shelves));
  // the predicted shelf first, then the nearest shelves above and below
  std::vector<int> shelves{centre.shelf};
  for (int d = 1; d <= options_.neighbourhood_shelves; ++d) {
    shelves.push_back(centre.shelf - d);
    shelves.push_back(centre.shelf + d);
  }
  for (const int shelf : shelves) {
    if (shelf < 0 || shelf >= bc.shelves) continue;
    const ShelfPlace p{centre.bookcase, centre.module, shelf};
    if (!viewer_.can_view(p)) continue;
    if (sweep_area(p, std::max(0.0, x - half), std::min(bc.module_width, x + half), true)) return;
  }
  // where the area runs off the shelf's end, the shelf order goes on at the next one's start
  if (const auto next = next_in_order(centre); next && x + half > bc.module_width && viewer_.can_view(*next)) {
    if (sweep_area(*next, 0.0, x + half - bc.module_width, true)) return;
  }
  if (const auto previous = previous_in_order(centre); previous && x - half < 0.0 && viewer_.can_view(*previous)) {
    if (sweep_area(*previous, bc.module_width - (half - x), bc.module_width, true)) return;
  }
  result_.verdict = SearchVerdict::absent;
  step("not in the area around where it should be: absent");
}

void Searcher::correct_first_code(int b, const std::vector<SeenLabel>& labels) {
  if (!database_ || labels.empty() || !sure(labels.front())) return;
  const lcc::CallNumber first = *lcc::parse(labels.front().text).value;
  // a first book out of order with the next sure one is not taken as the bookcase's first
  for (std::size_t i = 1; i < labels.size(); ++i) {
    if (!sure(labels[i])) continue;
    if (lcc::compare(first, *lcc::parse(labels[i].text).value) > 0) return;
    break;
  }
  const std::string& id = bookcase(b).id;
  const std::optional<std::string> held = database_->first_call_number(id);
  if (held && lcc::compare(lcc::parse_or_throw(*held), first) == 0) return;
  database_->set_first_call_number(id, first);
  step(fmt::format("bookcase {} begins at {} (the database had {}): corrected", id, first.canonical(),
                   held.value_or("none")));
}

bool Searcher::search_from_memory(int b) {
  if (!database_) return false;
  // the sure codes seen in this bookcase before, in the order they stand
  struct Remembered {
    ShelfPlace place;
    double position;
    Relation relation;
  };
  std::vector<Remembered> seen;
  const library::Bookcase& bc = bookcase(b);
  for (int m = 0; m < bc.modules; ++m) {
    for (int s = 0; s < bc.shelves; ++s) {
      for (const library::Observation& o : database_->observations(bc.id, m, s)) {
        if (o.position) seen.push_back({{bc.id, m, s}, *o.position, relation({o.call_number, 1.0, 0.0})});
      }
    }
  }
  // the last code before the book that the next one seen after it follows at once
  std::optional<std::size_t> lower, upper;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    if (seen[i].relation == Relation::before || seen[i].relation == Relation::target) lower = i;
    if (seen[i].relation == Relation::after && lower) {
      upper = i;
      break;
    }
  }
  if (!lower || !upper) return false;
  const Remembered& from = seen[*lower];
  const Remembered& to = seen[*upper];
  const bool same_shelf = from.place == to.place;
  if (!same_shelf && next_in_order(from.place) != to.place) return false;
  step(fmt::format("the database saw codes around the book at {:.2f} m of {}", from.position, to_string(from.place)));
  const double end = same_shelf ? std::min(bc.module_width, to.position + options_.memory_margin) : bc.module_width;
  if (sweep_area(from.place, std::max(0.0, from.position - options_.memory_margin), end, false) ||
      (!same_shelf &&
       sweep_area(to.place, 0.0, std::min(bc.module_width, to.position + options_.memory_margin), false))) {
    result_.from_memory = true;
    result_.bookcases_visited.push_back(bc.id);
    return true;
  }
  step("not where the database saw it: the full search");
  return false;
}

int first_bookcase(const library::LibraryDescription& library, const library::LibraryDatabase& database,
                   const lcc::CallNumber& target) {
  const std::optional<library::BookcaseLocation> located = database.locate(target);
  if (!located) return 0;
  int index = 0;
  for (const auto& placed : library.bookcases()) {
    if (placed.bookcase->id == located->bookcase) return index;
    ++index;
  }
  throw InputError(
      fmt::format("{}: the database's bookcase '{}' is not in the library", library.source, located->bookcase));
}

}  // namespace

SearchResult search_book(const library::LibraryDescription& library, library::LibraryDatabase& database,
                         const lcc::CallNumber& target, ShelfViewer& viewer, const SearchOptions& options) {
  check_search_options(options);
  Searcher searcher(library, &database, target, viewer, options);
  SearchResult result = searcher.search(first_bookcase(library, database, target));
  database.record_observations(result.observations);
  return result;
}

SearchResult naive_search(const library::LibraryDescription& library, const library::LibraryDatabase& database,
                          const lcc::CallNumber& target, ShelfViewer& viewer, const SearchOptions& options) {
  check_search_options(options);
  Searcher searcher(library, nullptr, target, viewer, options);
  return searcher.naive(first_bookcase(library, database, target));
}

}  // namespace librarian::search

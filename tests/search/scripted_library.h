#pragma once
// A library of scripted shelves for the search's tests: the codes that stand on each shelf and
// how they read, served through the search's ShelfViewer with no rendering; a model of what
// each look costs on a clock.

#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "librarian/lcc/call_number.h"
#include "librarian/library/library_description.h"
#include "librarian/search/shelf_viewer.h"

namespace librarian::search::testing {

/// A book on a scripted shelf.
struct ScriptedBook {
  std::string code;     ///< canonical
  double position = 0;  ///< m from the module's left inner side
  /// How its label reads before a closer look (the code, confidence 0.99, when not set).
  std::optional<SeenLabel> first_reading;
};

/// The seconds each kind of look costs on the viewer's clock: a model of the robot, for
/// comparing searches, not a measurement.
struct LookCosts {
  double bookcase_move = 20.0;  ///< s, the base to another bookcase
  double module_move = 5.0;     ///< s, the base to another module
  double shelf_move = 2.0;      ///< s, the arm to another shelf
  double view = 1.0;            ///< s, one still image segmented
  double ocr = 0.03;            ///< s a label
  double sweep_speed = 0.05;    ///< m/s along a shelf
  double closer_look = 2.0;     ///< s
  double view_width = 0.35;     ///< m of shelf in one view
};

/// `modules` x `shelves` shelves of every bookcase of `library`, filled left to right.
class ScriptedLibrary final : public ShelfViewer {
 public:
  std::map<ShelfPlace, std::vector<ScriptedBook>> shelves;
  LookCosts costs;

  /// Books "QA<n>" (n from `first`) on every shelf of `library` in shelf order, `per_shelf`
  /// of them, 2-4 cm wide (seeded); fills `first_codes` with each bookcase's first.
  static ScriptedLibrary filled(const library::LibraryDescription& library, int per_shelf, int first = 1,
                                unsigned seed = 1) {
    ScriptedLibrary scripted;
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> width(0.02, 0.04);
    int n = first;
    for (const auto& placed : library.bookcases()) {
      const library::Bookcase& b = *placed.bookcase;
      for (int m = 0; m < b.modules; ++m) {
        for (int s = 0; s < b.shelves; ++s) {
          double x = 0.01;
          auto& books = scripted.shelves[{b.id, m, s}];
          for (int i = 0; i < per_shelf; ++i) {
            const double w = width(random);
            books.push_back({code(n++), x + w / 2, std::nullopt});
            x += w;
          }
        }
      }
    }
    return scripted;
  }
  static std::string code(int n) { return lcc::parse_or_throw(fmt::format("QA{}", n)).canonical(); }

  /// Where `code` stands, if it does.
  std::optional<std::pair<ShelfPlace, std::size_t>> find(const std::string& text) const {
    for (const auto& [place, books] : shelves) {
      for (std::size_t i = 0; i < books.size(); ++i) {
        if (books[i].code == text) return std::make_pair(place, i);
      }
    }
    return std::nullopt;
  }
  /// Takes a book off its shelf (the library's gaps close up: the positions stay).
  void remove(const std::string& text) {
    const auto at = find(text);
    if (at) shelves[at->first].erase(shelves[at->first].begin() + static_cast<long>(at->second));
  }
  /// Moves a book to stand at `index` of `place`; the books there close up to 24 mm apart.
  void move(const std::string& text, const ShelfPlace& place, std::size_t index) {
    const auto at = find(text);
    ScriptedBook book = shelves[at->first][at->second];
    remove(text);
    auto& books = shelves[place];
    books.insert(books.begin() + static_cast<long>(std::min(index, books.size())), book);
    for (std::size_t i = 0; i < books.size(); ++i) books[i].position = 0.022 + 0.024 * static_cast<double>(i);
  }

  std::vector<SeenLabel> view(const ShelfPlace& place, double from) override {
    looked_out_of_sight += out_of_sight.count(place) ? 1 : 0;
    go_to(place, from);
    std::vector<SeenLabel> seen;
    for (const ScriptedBook& book : books(place)) {
      if (book.position >= from && book.position <= from + costs.view_width) seen.push_back(reading(book));
    }
    clock += costs.view + costs.ocr * static_cast<double>(seen.size());
    ++views;
    return seen;
  }

  void sweep(const ShelfPlace& place, double from, double to,
             const std::function<bool(const SeenLabel&)>& on_label) override {
    looked_out_of_sight += out_of_sight.count(place) ? 1 : 0;
    go_to(place, from);
    ++sweeps;
    for (const ScriptedBook& book : books(place)) {
      if (book.position < from || book.position > to) continue;
      clock += (book.position - x) / costs.sweep_speed + costs.ocr;
      x = book.position;
      if (!on_label(reading(book))) return;
    }
    clock += std::max(0.0, to - x) / costs.sweep_speed;
    x = to;
  }

  SeenLabel look_closer(const ShelfPlace& place, const SeenLabel& label) override {
    ++closer_looks;
    clock += costs.closer_look;
    for (const ScriptedBook& book : books(place)) {
      if (book.position == label.position) return {book.code, 0.99, book.position};
    }
    return {"", 0.0, label.position};
  }

  double now() const override { return clock; }
  bool can_view(const ShelfPlace& place) const override { return !out_of_sight.count(place); }

  /// Shelves the scripted robot cannot see.
  std::set<ShelfPlace> out_of_sight;

  double clock = 0.0;
  int views = 0, sweeps = 0, closer_looks = 0;
  int looked_out_of_sight = 0;  ///< views and sweeps of shelves out of sight: the search must ask none

 private:
  const std::vector<ScriptedBook>& books(const ShelfPlace& place) {
    static const std::vector<ScriptedBook> none;
    const auto found = shelves.find(place);
    return found == shelves.end() ? none : found->second;
  }
  static SeenLabel reading(const ScriptedBook& book) {
    if (book.first_reading) {
      SeenLabel label = *book.first_reading;
      label.position = book.position;
      return label;
    }
    return {book.code, 0.99, book.position};
  }
  void go_to(const ShelfPlace& place, double to) {
    if (!at_ || at_->bookcase != place.bookcase) {
      clock += at_ ? costs.bookcase_move : 0.0;
    } else if (at_->module != place.module) {
      clock += costs.module_move;
    } else if (at_->shelf != place.shelf) {
      clock += costs.shelf_move;
    } else {
      clock += std::abs(to - x) / (4 * costs.sweep_speed);
    }
    at_ = place;
    x = to;
  }
  std::optional<ShelfPlace> at_;
  double x = 0.0;
};

}  // namespace librarian::search::testing

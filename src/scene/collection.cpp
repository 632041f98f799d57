#include "librarian/scene/collection.h"

#include <algorithm>
#include <array>
#include <set>

#include "librarian/lcc/shelf_key.h"

namespace librarian::scene {
namespace {

// subclasses a university library holds many books in, and how often they occur
struct ClassWeight {
  const char* letters;
  int weight;
};
constexpr ClassWeight kClasses[] = {
    {"B", 3},  {"BF", 4}, {"BJ", 1}, {"D", 2},  {"DP", 3}, {"E", 1},   {"F", 1},  {"G", 2},  {"GE", 1},
    {"H", 1},  {"HB", 4}, {"HC", 2}, {"HD", 5}, {"HF", 4}, {"HM", 2},  {"HQ", 2}, {"J", 1},  {"JA", 1},
    {"K", 2},  {"KJ", 1}, {"L", 1},  {"LB", 3}, {"M", 1},  {"N", 1},   {"NA", 1}, {"P", 2},  {"PC", 3},
    {"PE", 2}, {"PN", 3}, {"PQ", 4}, {"PR", 2}, {"Q", 3},  {"QA", 10}, {"QB", 1}, {"QC", 4}, {"QD", 3},
    {"QH", 3}, {"QK", 1}, {"QL", 2}, {"QP", 2}, {"R", 1},  {"RC", 2},  {"S", 1},  {"T", 3},  {"TA", 5},
    {"TJ", 5}, {"TK", 6}, {"TL", 1}, {"TP", 2}, {"TS", 2}, {"U", 1},   {"Z", 1}};

constexpr std::array<const char*, 24> kTitleWords = {
    "Introduction", "Robotics", "Vision",  "Control",    "Systems",  "Theory",    "Analysis", "Methods",
    "Handbook",     "Modern",   "Applied", "Principles", "Design",   "Mechanics", "History",  "Economics",
    "Language",     "Networks", "Signals", "Structures", "Learning", "Geometry",  "Algebra",  "Society"};
constexpr std::array<const char*, 16> kAuthors = {"Garcia", "Martinez", "Smith",     "Sanz",      "Chaumette", "Corke",
                                                  "Craig",  "Hartley",  "Szeliski",  "Siciliano", "Khatib",    "Spong",
                                                  "Murray", "Lopez",    "Fernandez", "Mason"};

class Drawer {
 public:
  explicit Drawer(std::uint64_t seed) : rng_(seed) {
    for (const ClassWeight& c : kClasses) weights_.push_back(c.weight);
  }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  bool chance(double p) { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < p; }
  std::string class_letters() {
    std::discrete_distribution<std::size_t> pick(weights_.begin(), weights_.end());
    return kClasses[pick(rng_)].letters;
  }
  // digits of a cutter or decimal: real ones neither start nor end with 0
  std::string digits(int count) {
    std::string d;
    for (int i = 0; i < count; ++i) d += static_cast<char>('0' + integer(i == 0 || i == count - 1 ? 1 : 0, 9));
    return d;
  }
  std::string title() {
    std::string t = kTitleWords[static_cast<std::size_t>(integer(0, kTitleWords.size() - 1))];
    t += " of ";
    t += kTitleWords[static_cast<std::size_t>(integer(0, kTitleWords.size() - 1))];
    if (chance(0.5))
      t += std::string(" and ") + kTitleWords[static_cast<std::size_t>(integer(0, kTitleWords.size() - 1))];
    return t;
  }
  std::string author() { return kAuthors[static_cast<std::size_t>(integer(0, kAuthors.size() - 1))]; }

 private:
  std::mt19937_64 rng_;
  std::vector<int> weights_;
};

// the forms of LC's shelflisting practice that a general collection holds in a few
// subjects: maps (G3160-G9999: a place cutter, the date of the map, an author cutter),
// scores (M: a composer cutter and a work number, sometimes its date) and classes with an
// ordinal (D570.3: a unit's number, "77th", then a cutter). Drawn from their own stream, so
// that a collection without them is the one the seed always gave.
class FormDrawer {
 public:
  FormDrawer(std::uint64_t seed, double fraction) : rng_(seed ^ 0x5bd1e9955bd1e995ULL), fraction_(fraction) {}

  // the form of the next run; none when the fraction is 0 (nothing is drawn then)
  CallNumberForm next_run() {
    if (!(fraction_ > 0.0) || !chance(fraction_)) return CallNumberForm::common;
    run_integer_ = 0;
    switch (integer(0, 2)) {
      case 0:
        run_integer_ = integer(3160, 9999);
        run_cutter_ = {static_cast<char>('A' + integer(0, 25)), std::to_string(integer(1, 9)), ""};
        return CallNumberForm::map;
      case 1:
        run_integer_ = integer(1, 1999);
        return CallNumberForm::score;
      default:
        run_integer_ = integer(501, 810);
        return CallNumberForm::ordinal;
    }
  }

  // `n`, drawn as a common call number, remade in `form`: its class replaced, its cutters
  // and year kept where the form has them
  void remake(CallNumberForm form, lcc::CallNumber& n) {
    if (form == CallNumberForm::common) return;
    const lcc::Cutter author = {n.cutters.front().letter, n.cutters.front().digits, ""};
    n.class_integer = run_integer_;
    n.class_decimal.clear();
    n.cutters.clear();
    if (form == CallNumberForm::map) {
      n.class_letters = "G";
      lcc::Cutter place = run_cutter_;
      place.date = std::to_string(integer(1750, 2024));
      n.cutters = {place, author};
      n.year.clear();
    } else if (form == CallNumberForm::score) {
      n.class_letters = "M";
      n.cutters = {author};
      constexpr std::array<std::pair<const char*, int>, 5> kWorks = {
          {{"op", 130}, {"k", 626}, {"b", 206}, {"d", 998}, {"bwv", 1120}}};
      const auto& [word, last] = kWorks[static_cast<std::size_t>(integer(0, kWorks.size() - 1))];
      n.extras.insert(n.extras.begin(), lcc::ExtraPart{word, integer(1, last), chance(0.7) ? n.year : ""});
      n.year.clear();
    } else {
      n.class_letters = "D";
      n.class_decimal = std::to_string(integer(1, 9));
      const int unit = integer(1, 120);
      n.class_date = std::to_string(unit) + ordinal_suffix(unit);
      n.cutters = {author};
    }
  }

 private:
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  bool chance(double p) { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < p; }
  // as LC prints them: 1st, 2d, 3d, 4th, 11th, 21st, 22d
  static const char* ordinal_suffix(int n) {
    if (n % 100 >= 11 && n % 100 <= 13) return "th";
    switch (n % 10) {
      case 1:
        return "st";
      case 2:
      case 3:
        return "d";
      default:
        return "th";
    }
  }

  std::mt19937_64 rng_;
  double fraction_;
  int run_integer_ = 0;
  lcc::Cutter run_cutter_;
};

// a run of books on one subject: same class, cutters around one letter
void add_run(Drawer& draw, CallNumberForm form, FormDrawer& forms, std::vector<CollectionItem>& items) {
  lcc::CallNumber base;
  base.class_letters = draw.class_letters();
  base.class_integer = draw.chance(0.5) ? draw.integer(1, 999) : draw.integer(1000, 9999);
  if (draw.chance(0.35)) base.class_decimal = draw.digits(draw.integer(1, 2));
  const char cutter_letter = static_cast<char>('A' + draw.integer(0, 25));
  const int books = draw.integer(1, 12);
  for (int i = 0; i < books; ++i) {
    lcc::CallNumber n = base;
    // sub-topics: sometimes the decimal moves on within a run
    if (draw.chance(0.15)) n.class_decimal = draw.digits(draw.integer(1, 2));
    const char letter = draw.chance(0.7) ? cutter_letter : static_cast<char>('A' + draw.integer(0, 25));
    n.cutters.push_back({letter, draw.digits(draw.integer(1, 3)), ""});
    if (draw.chance(0.25))
      n.cutters.push_back({static_cast<char>('A' + draw.integer(0, 25)), draw.digits(draw.integer(1, 2)), ""});
    if (draw.chance(0.9)) n.year = std::to_string(draw.integer(1950, 2024));
    forms.remake(form, n);
    const std::string title = draw.title();
    const std::string author = draw.author();
    if (draw.chance(0.06)) {
      // a multi-volume set: v.1 .. v.k side by side
      const int volumes = draw.integer(2, 5);
      for (int v = 1; v <= volumes; ++v) {
        lcc::CallNumber volume = n;
        volume.extras.push_back({"v", v, ""});
        items.push_back({volume, title + ", volume " + std::to_string(v), author});
      }
    } else {
      items.push_back({n, title, author});
    }
  }
}

}  // namespace

std::vector<CollectionItem> generate_collection(std::size_t count, std::uint64_t seed, double shelflisting_forms) {
  Drawer draw(seed);
  FormDrawer forms(seed, shelflisting_forms);
  std::vector<CollectionItem> items;
  std::set<std::string> keys;
  std::vector<CollectionItem> unique;
  while (unique.size() < count) {
    items.clear();
    const CallNumberForm form = forms.next_run();
    add_run(draw, form, forms, items);
    for (CollectionItem& item : items) {
      if (unique.size() < count && keys.insert(lcc::shelf_key(item.call_number)).second)
        unique.push_back(std::move(item));
    }
  }
  std::stable_sort(unique.begin(), unique.end(), [](const CollectionItem& a, const CollectionItem& b) {
    return lcc::compare(a.call_number, b.call_number) < 0;
  });
  return unique;
}

}  // namespace librarian::scene

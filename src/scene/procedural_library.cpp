#include "librarian/scene/procedural_library.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>

#include "librarian/common/error.h"
#include "librarian/common/seed_streams.h"
#include "librarian/common/units.h"
#include "librarian/lcc/call_number.h"
#include "librarian/scene/collection.h"

namespace librarian::scene {
namespace {

constexpr double kDegree = units::kRadiansPerDegree;
constexpr double kSpineInset = 0.01;     // spines stand 1 cm behind the bookcase's front edge
constexpr double kLabelStandoff = 3e-4;  // label art floats this far in front of the spine
constexpr double kRestClearance = 0.0;   // books start on the board: no drop, no burst of contacts

using Vec3 = std::array<double, 3>;

struct Pose {
  Vec3 position;
  double yaw;   // of the bookcase
  double tilt;  // of the book about its depth axis
  Vec3 apply(const Vec3& p) const {
    // R_z(yaw) R_y(tilt) p + position
    const double ct = std::cos(tilt), st = std::sin(tilt), cy = std::cos(yaw), sy = std::sin(yaw);
    const Vec3 tilted{ct * p[0] + st * p[2], p[1], -st * p[0] + ct * p[2]};
    return {cy * tilted[0] - sy * tilted[1] + position[0], sy * tilted[0] + cy * tilted[1] + position[1],
            tilted[2] + position[2]};
  }
  std::array<double, 4> quaternion() const {
    // q = q_z(yaw) * q_y(tilt)
    const double cz = std::cos(yaw / 2), sz = std::sin(yaw / 2), cy = std::cos(tilt / 2), sy = std::sin(tilt / 2);
    return {cz * cy, -sz * sy, cz * sy, sz * cy};
  }
};

class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed) {}
  double uniform(double lo, double hi) { return lo >= hi ? lo : std::uniform_real_distribution<double>(lo, hi)(rng_); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  double triangular(double lo, double mode, double hi) {
    // equal bounds would make a distribution of zero width (NaN); mode at a bound is fine
    if (hi - lo < 1e-9) return lo;
    const std::array<double, 3> x{lo, std::clamp(mode, lo + 1e-12, hi - 1e-12), hi};
    const std::array<double, 3> w{0.0, 1.0, 0.0};
    std::piecewise_linear_distribution<double> d(x.begin(), x.end(), w.begin());
    return d(rng_);
  }
  std::array<double, 3> color() {
    // a muted colour from hue, saturation and value
    const double h = uniform(0.0, 6.0), s = uniform(0.25, 0.8), v = uniform(0.25, 0.85);
    const double c = v * s, x = c * (1 - std::abs(std::fmod(h, 2.0) - 1)), m = v - c;
    const int sector = static_cast<int>(h) % 6;
    const std::array<std::array<double, 3>, 6> rgb{{{c, x, 0}, {x, c, 0}, {0, c, x}, {0, x, c}, {x, 0, c}, {c, 0, x}}};
    return {rgb[sector][0] + m, rgb[sector][1] + m, rgb[sector][2] + m};
  }

 private:
  std::mt19937_64 rng_;
};

// a place on a shelf, before a call number is given to it
struct Slot {
  const library::Bookcase* bookcase;
  Pose bookcase_pose;
  int module, shelf, slot;
  Vec3 centre_in_bookcase;
  Vec3 size;
  double tilt;
  bool pressed;
};

// a leaning book's top corner stands this far off the side of the book it leans on (it
// starts without overlapping), and at least this far below that book's top (on its side, not
// its edge)
constexpr double kLeanContactGap = 2e-4;
constexpr double kLeanContactBelowTop = 0.005;
// a leaning book rests on a neighbour only when its centre of mass lies past the bottom corner
// it stands on, tan(tilt) > width / height: a thicker book, or a smaller lean, stands back up.
// The lean is raised to that, and kLeanPastBalance more, where tilt_max allows, or the book
// stands upright; a pose the physics does not keep would put the ground truth off the
// simulation. Barely past its balance, a book is knocked upright by any touch: a degree past,
// a 0.4 kg book 21 cm tall stood up under the 0.3 N a sliding fingertip drags
constexpr double kLeanPastBalance = 3.0 * kDegree;
double resting_tilt(double tilt, double width, double height, double tilt_max) {
  if (tilt == 0.0) return 0.0;
  const double least = std::atan(width / height) + kLeanPastBalance;
  if (std::abs(tilt) >= least) return tilt;
  return least <= tilt_max ? std::copysign(least, tilt) : 0.0;
}

// the upright book leaned on must not tip over in turn: the leaning book's push on its side
// turns it about its far bottom corner with the leaning book's own overturning moment,
// m g ((h/2) sin|tilt| - (w/2) cos tilt), which the leaned-on book's weight, m' g w'/2, must
// hold kLeanSupportMargin times over (why twice: docs/scenes.md, leaning books). Densities are
// alike, so volumes stand in for masses.
constexpr double kLeanSupportMargin = 2.0;
bool holds_lean(const Vec3& leaning, double tilt, const Vec3& support) {
  const double w = leaning[0], h = leaning[2];
  const double overturning = w * leaning[1] * h * (0.5 * h * std::sin(std::abs(tilt)) - 0.5 * w * std::cos(tilt));
  const double holding = support[0] * support[1] * support[2] * 0.5 * support[0];
  return kLeanSupportMargin * overturning <= holding;
}

// the shelf's width a book tilted by `tilt` takes, and its height above the board
double footprint(double width, double height, double tilt) {
  return width * std::cos(std::abs(tilt)) + height * std::sin(std::abs(tilt));
}
double rest_height(double width, double height, double tilt) {
  return height * std::cos(tilt) + width * std::sin(std::abs(tilt));
}

double before_right(const Slot& s) { return s.centre_in_bookcase[0] + footprint(s.size[0], s.size[2], s.tilt) / 2; }

void stand_upright(Slot& s) {
  const double left = before_right(s) - footprint(s.size[0], s.size[2], s.tilt);
  s.centre_in_bookcase[0] = left + s.size[0] / 2;
  s.centre_in_bookcase[2] += (s.size[2] - rest_height(s.size[0], s.size[2], s.tilt)) / 2;
  s.tilt = 0.0;
}

std::vector<Slot> fill_shelves(const library::LibraryDescription& library, const BookParameters& p, Draw& draw) {
  std::vector<Slot> slots;
  for (const auto& placed : library.bookcases()) {
    const library::Bookcase& b = *placed.bookcase;
    const Pose bookcase_pose{{b.pose.x, b.pose.y, 0.0}, b.pose.yaw, 0.0};
    const double max_height = std::min(p.height_max, b.shelf_clearance() - 0.01);
    const double max_depth = std::min(p.depth_max, b.depth - b.board_thickness - kSpineInset - 0.005);
    if (max_height < p.height_min || max_depth < p.depth_min) {
      throw InputError("library: bookcase '" + b.id +
                       "' has shelves too low or too shallow for the books (books.height, books.depth)");
    }
    for (int module = 0; module < b.modules; ++module) {
      for (int shelf = 0; shelf < b.shelves; ++shelf) {
        const double left = b.module_left(module);
        const double end = left + b.module_width * p.fill;
        double x = left + draw.uniform(0.001, 0.01);
        int pressed_left = 0;
        int slot = 0;
        // the book before on this shelf, for one that leans on it or that it leans on
        std::optional<std::size_t> previous;
        for (;;) {
          const double w = draw.triangular(p.width_min, p.width_mode, p.width_max);
          double h = draw.uniform(p.height_min, max_height);
          const double d = draw.uniform(p.depth_min, max_depth);
          double tilt = 0.0;
          if (pressed_left == 0 && draw.chance(p.tilt_probability)) {
            tilt = (draw.chance(0.5) ? 1 : -1) * draw.uniform(0.5 * p.tilt_max, p.tilt_max);
          }
          const Slot* before = previous ? &slots[*previous] : nullptr;
          const bool leaned_on = before && before->tilt > 0.0;
          if (leaned_on) {
            // the book before leans on this one: it stands upright, tall enough that the
            // corner rests on its side, and heavy enough not to tip under it (else the book
            // before stands upright in its room)
            tilt = 0.0;
            h = std::max(h, std::min(before->size[2] * std::cos(before->tilt) + kLeanContactBelowTop, max_height));
            // (this book stays as tall as the lean asked; no draw depends on it)
            if (!holds_lean(before->size, before->tilt, {w, d, h})) stand_upright(slots[*previous]);
          }
          // the room the book takes on the shelf as drawn: where it cannot rest leaning, it
          // stands upright in it (the rest of the shelf is laid out as drawn)
          const double room = footprint(w, h, tilt);
          tilt = resting_tilt(tilt, w, h, p.tilt_max);
          if (tilt < 0.0 &&
              !(before && before->tilt == 0.0 && before->size[2] >= h * std::cos(tilt) + kLeanContactBelowTop &&
                holds_lean({w, d, h}, tilt, before->size))) {
            tilt = 0.0;  // nothing upright, tall and heavy enough at its left to lean on
          }
          // the book at its right, drawn next, is made tall enough, as the shelf allows
          if (tilt > 0.0 && h * std::cos(tilt) + kLeanContactBelowTop > max_height) tilt = 0.0;
          if (tilt < 0.0) x = before_right(*before) + kLeanContactGap;  // its top corner on that book's side
          const double taken = tilt != 0.0 ? footprint(w, h, tilt) : room;
          if (x + taken > end) break;
          if (pressed_left == 0 && draw.chance(p.pressed_run_probability)) pressed_left = p.pressed_run_length;
          const bool pressed = pressed_left > 0;
          const Vec3 centre{x + taken / 2, kSpineInset + draw.uniform(0.0, 0.003) + d / 2,
                            b.shelf_top(shelf) + rest_height(w, h, tilt) / 2 + kRestClearance};
          previous = slots.size();
          slots.push_back({&b, bookcase_pose, module, shelf, slot++, centre, {w, d, h}, tilt, pressed});
          // pressed books keep a 0.2 mm gap so they start without overlapping; the next book
          // stands as near one leaning right on it
          const double gap = pressed ? 2e-4 : draw.uniform(5e-4, std::max(5e-4, p.gap_max));
          x += taken + (tilt > 0.0 ? kLeanContactGap : gap);
          if (pressed_left > 0) --pressed_left;
        }
        if (previous && slots[*previous].tilt > 0.0) stand_upright(slots[*previous]);  // no book at its right
        if (slot == 0) {
          throw InputError("library: bookcase '" + b.id + "' module " + std::to_string(module) +
                           " is too narrow for a single book");
        }
      }
    }
  }
  return slots;
}

void place_label(GeneratedBook& book, const LabelParameters& labels, Draw& draw) {
  const double w = book.size[0], d = book.size[1], h = book.size[2];
  const double width = std::max(0.004, std::min(labels.max_width, w - 2 * labels.margin));
  const double lateral = std::clamp(draw.uniform(-labels.jitter, labels.jitter), -(w - width) / 2, (w - width) / 2);
  const double bottom = std::max(0.002, labels.bottom + draw.uniform(-labels.jitter, labels.jitter));
  // the label stays on the spine, 5 mm below its top
  const double height = std::min(labels.height, h - bottom - 0.005);
  if (height < 0.008) {
    throw InputError("labels.bottom (" + std::to_string(labels.bottom) + " m) leaves no room for a label on a book " +
                     std::to_string(h) + " m tall");
  }
  book.label_size = {width, height};
  book.label_centre_in_book = {lateral, -d / 2 - kLabelStandoff, -h / 2 + bottom + height / 2};
}

}  // namespace

GeneratedLibrary generate_books(const library::LibraryDescription& library, const BookParameters& params,
                                const LabelParameters& labels, std::uint64_t seed) {
  if (labels.fonts.empty()) throw InputError("labels.fonts is empty");
  Draw draw(seed);
  std::mt19937_64 style_draw(stream_seed(seed, streams::kLabelStyle));
  const LabelVariety* variety = labels.variety == "none" ? nullptr : &label_variety(labels.variety);
  const std::vector<Slot> slots = fill_shelves(library, params, draw);
  const std::vector<CollectionItem> collection =
      generate_collection(slots.size(), seed * 7919 + 17, params.shelflisting_forms);

  GeneratedLibrary result;
  result.books.reserve(slots.size());
  for (std::size_t i = 0; i < slots.size(); ++i) {
    const Slot& s = slots[i];
    GeneratedBook book;
    book.id = static_cast<int>(i);
    book.call_number = collection[i].call_number.canonical();
    book.label_lines = collection[i].call_number.label_lines();
    book.title = collection[i].title;
    book.author = collection[i].author;
    book.bookcase = s.bookcase->id;
    book.module = s.module;
    book.shelf = s.shelf;
    book.slot = s.slot;
    book.size = s.size;
    book.tilt = s.tilt;
    book.flags.tilted = s.tilt != 0.0;
    book.flags.pressed = s.pressed;
    book.color = draw.color();
    book.mass = params.density * s.size[0] * s.size[1] * s.size[2];
    book.friction = draw.uniform(params.friction_min, params.friction_max);
    book.font = labels.fonts[static_cast<std::size_t>(draw.integer(0, static_cast<int>(labels.fonts.size()) - 1))];
    book.flags.faded_label = draw.chance(labels.aged_fraction);
    book.label_brightness = book.flags.faded_label
                                ? draw.uniform(labels.aged_brightness_min, labels.aged_brightness_max)
                                : draw.uniform(0.93, 1.0);
    if (variety) {
      book.label_style = draw_label_style(*variety, style_draw);
      book.font = book.label_style.font;
    }
    book.label_style.font = book.font;
    place_label(book, labels, draw);
    result.books.push_back(std::move(book));
    if (result.first_call_numbers.empty() || result.first_call_numbers.back().first != s.bookcase->id) {
      result.first_call_numbers.emplace_back(s.bookcase->id, result.books.back().call_number);
    }
  }

  // misplaced books: pairs swapped across at least ten places
  const std::size_t n = result.books.size();
  // each book is swapped at most once, so a flagged book is never back in its own place
  const auto swaps = static_cast<std::size_t>(std::lround(n * params.misplaced_fraction / 2.0));
  for (std::size_t k = 0, tries = 0; k < swaps && n > 20 && tries < 100 * swaps; ++tries) {
    const auto a = static_cast<std::size_t>(draw.integer(0, static_cast<int>(n) - 1));
    const auto b = static_cast<std::size_t>(draw.integer(0, static_cast<int>(n) - 1));
    if ((a > b ? a - b : b - a) < 10 || result.books[a].flags.misplaced || result.books[b].flags.misplaced) continue;
    ++k;
    GeneratedBook& x = result.books[a];
    GeneratedBook& y = result.books[b];
    std::swap(x.call_number, y.call_number);
    std::swap(x.label_lines, y.label_lines);
    std::swap(x.title, y.title);
    std::swap(x.author, y.author);
    x.flags.misplaced = y.flags.misplaced = true;
  }
  const auto missing = static_cast<std::size_t>(std::lround(n * params.missing_fraction));
  for (std::size_t k = 0; k < missing && n > 0; ++k) {
    const auto i = static_cast<std::size_t>(draw.integer(0, static_cast<int>(n) - 1));
    GeneratedBook& book = result.books[i];
    // a book another leans on stays: without it the leaning book would fall
    const auto same_shelf = [&](std::size_t j) {
      return slots[j].bookcase == slots[i].bookcase && slots[j].module == slots[i].module &&
             slots[j].shelf == slots[i].shelf;
    };
    const bool leaned_on = (i > 0 && same_shelf(i - 1) && slots[i - 1].tilt > 0.0) ||
                           (i + 1 < n && same_shelf(i + 1) && slots[i + 1].tilt < 0.0);
    if (!book.flags.misplaced && !leaned_on) book.flags.missing = true;
  }

  // world poses of the books and of their labels' corners
  for (std::size_t i = 0; i < n; ++i) {
    GeneratedBook& book = result.books[i];
    const Slot& s = slots[i];
    const Pose in_bookcase{s.centre_in_bookcase, 0.0, s.tilt};
    const Pose& bookcase = s.bookcase_pose;
    const Pose world{bookcase.apply(s.centre_in_bookcase), bookcase.yaw, s.tilt};
    book.position = world.position;
    book.quaternion = world.quaternion();
    const auto& c = book.label_centre_in_book;
    const double hw = book.label_size[0] / 2, hh = book.label_size[1] / 2;
    const std::array<Vec3, 4> corners{{{c[0] - hw, c[1], c[2] + hh},
                                       {c[0] + hw, c[1], c[2] + hh},
                                       {c[0] + hw, c[1], c[2] - hh},
                                       {c[0] - hw, c[1], c[2] - hh}}};
    for (std::size_t k = 0; k < 4; ++k) book.label_corners[k] = bookcase.apply(in_bookcase.apply(corners[k]));
  }
  return result;
}

BookParameters read_book_parameters(const YamlFields& f) {
  f.allow_only({"width", "height", "depth", "width_mode", "gap_max", "pressed_run_probability", "pressed_run_length",
                "tilt_probability", "tilt_max", "misplaced_fraction", "missing_fraction", "fill", "density", "friction",
                "shelflisting_forms"});
  BookParameters p;
  const auto range = [&](const char* key, double& lo, double& hi, double min_allowed, double max_allowed) {
    const auto values = f.numbers<2>(key, {lo, hi});
    f.check_range(key, values[0], min_allowed, max_allowed);
    f.check_range(key, values[1], values[0], max_allowed);
    lo = values[0];
    hi = values[1];
  };
  range("width", p.width_min, p.width_max, 0.005, 0.2);
  range("height", p.height_min, p.height_max, 0.05, 0.6);
  range("depth", p.depth_min, p.depth_max, 0.03, 0.6);
  range("friction", p.friction_min, p.friction_max, 0.05, 2.0);
  p.width_mode = f.number("width_mode", std::clamp(p.width_mode, p.width_min, p.width_max));
  f.check_range("width_mode", p.width_mode, p.width_min, p.width_max);
  p.gap_max = f.number_in("gap_max", p.gap_max, 0.0, 0.05);
  p.pressed_run_probability = f.number_in("pressed_run_probability", p.pressed_run_probability, 0.0, 1.0);
  p.pressed_run_length = f.integer_in("pressed_run_length", p.pressed_run_length, 1, 100);
  p.tilt_probability = f.number_in("tilt_probability", p.tilt_probability, 0.0, 1.0);
  p.tilt_max = f.number("tilt_max", p.tilt_max / kDegree) * kDegree;
  f.check_range("tilt_max", p.tilt_max / kDegree, 0.0, 10.0);
  p.misplaced_fraction = f.number_in("misplaced_fraction", p.misplaced_fraction, 0.0, 0.5);
  p.missing_fraction = f.number_in("missing_fraction", p.missing_fraction, 0.0, 0.5);
  p.fill = f.number_in("fill", p.fill, 0.1, 0.99);
  p.density = f.number_in("density", p.density, 50.0, 3000.0);
  p.shelflisting_forms = f.number_in("shelflisting_forms", p.shelflisting_forms, 0.0, 1.0);
  return p;
}

LabelParameters read_label_parameters(const YamlFields& f) {
  f.allow_only({"bottom", "jitter", "height", "max_width", "margin", "aged_fraction", "aged_brightness", "fonts",
                "pixels_per_metre", "min_text_pixels", "variety"});
  LabelParameters p;
  p.bottom = f.number_in("bottom", p.bottom, 0.0, 0.3);
  p.jitter = f.number_in("jitter", p.jitter, 0.0, 0.03);
  p.height = f.number_in("height", p.height, 0.01, 0.15);
  p.max_width = f.number_in("max_width", p.max_width, 0.005, 0.15);
  p.margin = f.number_in("margin", p.margin, 0.0, 0.02);
  p.aged_fraction = f.number_in("aged_fraction", p.aged_fraction, 0.0, 1.0);
  const auto aged = f.numbers<2>("aged_brightness", {p.aged_brightness_min, p.aged_brightness_max});
  f.check_range("aged_brightness", aged[0], 0.2, 1.0);
  f.check_range("aged_brightness", aged[1], aged[0], 1.0);
  p.aged_brightness_min = aged[0];
  p.aged_brightness_max = aged[1];
  if (f.has("fonts")) {
    const YAML::Node fonts = f.node()["fonts"];
    if (!fonts.IsSequence() || fonts.size() == 0) f.fail("fonts", "expected a list of font file names");
    p.fonts.clear();
    for (const auto& font : fonts) {
      if (!font.IsScalar()) f.fail("fonts", "expected a list of font file names");
      p.fonts.push_back(font.Scalar());
    }
  }
  p.pixels_per_metre = f.integer_in("pixels_per_metre", p.pixels_per_metre, 500, 10000);
  p.min_text_pixels = f.integer_in("min_text_pixels", p.min_text_pixels, 1, 64);
  if (f.has("variety")) {
    p.variety = f.node()["variety"].IsScalar() ? f.node()["variety"].Scalar() : std::string();
    try {
      if (p.variety != "none") label_variety(p.variety);
    } catch (const InputError& e) {
      f.fail("variety", e.what());
    }
    if (p.variety != "none" && f.has("fonts"))
      f.fail("fonts", "a label variety draws its own fonts; give one or the other");
  }
  return p;
}

}  // namespace librarian::scene

#pragma once
/// @file
/// Procedural books on the shelves of a library: sizes, gaps, pressed runs, tilts, misplaced
/// and missing books, labels; everything from one seed. The ground truth of what it makes.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "librarian/common/yaml_fields.h"
#include "librarian/library/library_description.h"
#include "librarian/scene/label_style.h"

namespace librarian::scene {

/// How books are drawn (lengths in metres, angles in degrees in YAML, radians here).
struct BookParameters {
  double width_min = 0.01;  ///< spine width
  double width_max = 0.08;
  double width_mode = 0.025;  ///< most common spine width (triangular distribution)
  double height_min = 0.16;
  double height_max = 0.30;  ///< capped by each shelf's clearance
  double depth_min = 0.12;
  double depth_max = 0.26;                ///< capped by the bookcase's depth
  double gap_max = 0.005;                 ///< gaps between books are drawn in [0.5 mm, gap_max]
  double pressed_run_probability = 0.03;  ///< a book starts a run pressed against its neighbours
  int pressed_run_length = 6;
  /// A book drawn to lean leans on its upright neighbour, its top corner against that book's
  /// side, and only past its balance (tan(tilt) > width / height, by 3 degrees): its lean is
  /// raised to that, or it stands upright where tilt_max does not allow it. Under the default
  /// 0.05 rad no book leans; scenes set tilt_max (up to 10 degrees) for leaning books.
  double tilt_probability = 0.04;
  double tilt_max = 0.05;  ///< rad
  double misplaced_fraction = 0.01;
  double missing_fraction = 0.01;
  double fill = 0.9;       ///< fraction of each shelf's width filled
  double density = 600.0;  ///< kg/m^3, paper and board
  double friction_min = 0.4;
  double friction_max = 0.6;
  /// Fraction (0-1) of the collection's subject runs whose call numbers take the rarer forms
  /// of LC's shelflisting practice: maps with a date between cutters, scores with work
  /// numbers, classes with an ordinal (scene::CallNumberForm). 0 keeps every call number in
  /// the common form, as the benchmark scenes print them.
  double shelflisting_forms = 0.0;
};

/// How labels look.
struct LabelParameters {
  double bottom = 0.015;  ///< label's lower edge above the book's bottom (m)
  double jitter = 0.004;  ///< +- on that height and on the sideways position (m)
  double height = 0.042;
  double max_width = 0.036;
  double margin = 0.002;       ///< spine left free on each side of the label (m)
  double aged_fraction = 0.1;  ///< labels darkened by age
  double aged_brightness_min = 0.55;
  double aged_brightness_max = 0.8;
  /// Font files (in Debian's font packages) the labels are printed with, chosen per book.
  std::vector<std::string> fonts{"DejaVuSans-Bold.ttf", "LiberationSans-Bold.ttf", "DejaVuSansMono-Bold.ttf",
                                 "LiberationMono-Bold.ttf"};
  int pixels_per_metre = 2400;  ///< resolution of the label art
  /// A label whose text would print smaller than this font size, in pixels of the art, at
  /// `pixels_per_metre` is printed at a whole multiple of that resolution (up to 8 times)
  /// that brings it there: the art must resolve the characters more finely than the camera
  /// at its closest. At 2400 px/m a 6 mm label's digits are 4 px high, a blur from any
  /// distance, where a printed label's are sharp.
  int min_text_pixels = 16;
  /// The set of label styles each label is drawn from (LabelVariety): "none" prints every
  /// label plain in one of `fonts`; "development" or "held_out" draw each label's font,
  /// layout, paper, ink and wear from that set, in a random stream of their own, so the
  /// books and their places are those of "none" for the same seed.
  std::string variety = "none";
};

/// Ground truth flags of one book.
struct BookFlags {
  bool misplaced = false;  ///< not where its call number says it belongs
  bool tilted = false;
  bool pressed = false;  ///< in a run without gaps
  bool faded_label = false;
  bool missing = false;  ///< its place is empty: the book is not on the shelf
};

/// One generated book, in the world frame (metres, quaternions w x y z).
struct GeneratedBook {
  int id = 0;
  std::string call_number;  ///< canonical
  std::vector<std::string> label_lines;
  std::string title;
  std::string author;
  std::string bookcase;
  int module = 0;
  int shelf = 0;  ///< 0 is the top shelf
  int slot = 0;   ///< 0 is the leftmost book of the shelf
  std::array<double, 3> position{};
  std::array<double, 4> quaternion{1, 0, 0, 0};
  std::array<double, 3> size{};  ///< width along the shelf, depth, height
  std::array<std::array<double, 3>, 4>
      label_corners{};                 ///< A top-left, B top-right, C bottom-right, D bottom-left, seen from the front
  std::array<double, 2> label_size{};  ///< width, height (m)
  std::array<double, 3> label_centre_in_book{};  ///< in the book's own frame
  std::array<double, 3> color{};
  double label_brightness = 1.0;
  std::string font;
  LabelStyle label_style;  ///< how its label is printed (its font is `font`)
  double tilt = 0.0;       ///< rad about the depth axis, positive leans right
  double mass = 0.0;
  double friction = 0.5;
  bool dynamic = true;    ///< a free body, or welded to its shelf
  bool touchable = true;  ///< false: welded and visual only, nothing collides with it
  BookFlags flags;
};

/// Everything the generator made.
struct GeneratedLibrary {
  std::vector<GeneratedBook> books;  ///< in shelf order (a misplaced book is where it stands)
  /// The true first call number of each bookcase, in order (what a librarian would enter).
  std::vector<std::pair<std::string, std::string>> first_call_numbers;
};

/// Fills every shelf of `library` with books, deterministically for `seed`.
/// @throws InputError when a shelf cannot hold the thinnest book.
GeneratedLibrary generate_books(const library::LibraryDescription& library, const BookParameters& books,
                                const LabelParameters& labels, std::uint64_t seed);

/// Reads the `books` and `labels` mappings of a scene file (lengths in m, angles in degrees).
BookParameters read_book_parameters(const YamlFields& fields);
LabelParameters read_label_parameters(const YamlFields& fields);

}  // namespace librarian::scene

#pragma once
/// @file
/// Label styles: how one call-number label is printed (font, the call number's split over
/// lines, paper, ink and wear), and the sets of styles real libraries' labels are drawn
/// from. The sets split into a development set and a held-out one (other font families and
/// other layouts), so that vision is measured on label art no change was tuned on.

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace librarian::scene {

/// How a label splits its call number over lines, as libraries print them. From the
/// standard lines (class letters / class number / cutters / date and marks):
enum class LabelLayout {
  standard,           ///< QA / 76.73 / .C15 S6 / 1999 v.2
  class_with_number,  ///< QA76.73 / .C15 S6 / 1999 v.2
  cutters_apart,      ///< QA / 76.73 / .C15 / S6 / 1999 v.2 (each cutter on its own line)
  two_lines,          ///< QA76.73 / .C15 S6 1999 v.2
  spaced_class,       ///< QA 76.73 / .C15 S6 / 1999 v.2
};

/// The layout's name in scene files and manifests ("standard", "class_with_number", ...).
std::string_view to_string(LabelLayout layout);

/// The lines a label of `layout` prints, from the call number's standard lines
/// (CallNumber::label_lines()); empty lines are left out.
std::vector<std::string> lay_out(const std::vector<std::string>& standard_lines, LabelLayout layout);

/// How one label is printed. The defaults print today's plain label: black text centred on
/// white paper, as large as the label allows.
struct LabelStyle {
  std::string font = "DejaVuSans-Bold.ttf";  ///< a font file of Debian's font packages
  LabelLayout layout = LabelLayout::standard;
  double text_scale = 1.0;                                        ///< text height over the largest that fits (0.5-1)
  std::array<double, 3> paper{0.93, 0.97, 1.0};                   ///< paper colour at brightness 1, BGR (0-1)
  std::array<double, 3> ink{20 / 255.0, 20 / 255.0, 20 / 255.0};  ///< BGR (0-1)
  double ink_strength = 1.0;               ///< faded print: the ink blended toward the paper (0.3-1; 1 full ink)
  bool left_aligned = false;               ///< lines start at the left margin (else centred)
  double border = 0.0;                     ///< a printed frame's width over the label's width (0 none, up to 0.05)
  double rotation = 0.0;                   ///< the print askew on the label, degrees (+-10), counter-clockwise
  std::array<double, 2> offset{0.0, 0.0};  ///< the print off-centre, over the label's width and height (+-0.1)
  int smudges = 0;                         ///< grey smudges over the label (0-3)
  std::uint64_t wear_seed = 0;             ///< where the smudges fall
  /// True when the label prints as the plain default but for its font and layout.
  bool plain() const;
};

/// A set of label styles to draw from: the fonts and layouts, and how often and how much
/// labels are worn. Every style of a set is equally likely to take any of its fonts and
/// layouts; the wear is drawn independently for each label.
struct LabelVariety {
  std::string name;
  std::vector<std::string> fonts;
  std::vector<LabelLayout> layouts;
  double text_scale_min = 0.7;  ///< text height drawn in [min, 1] of the largest that fits
  double faded_probability = 0.15;
  std::array<double, 2> faded_ink_strength{0.45, 0.85};
  double left_aligned_probability = 0.25;
  double border_probability = 0.2;
  double max_rotation = 3.0;  ///< degrees, uniform in +-
  double max_offset = 0.05;   ///< fraction of the label, uniform in +- on each axis
  double smudged_probability = 0.15;
  double coloured_ink_probability = 0.3;   ///< dark blue or dark brown ink instead of black
  double tinted_paper_probability = 0.35;  ///< cream, yellowish or greyish paper instead of white
};

/// The development set: DejaVu and Liberation faces (sans, serif, condensed, mono; regular
/// and bold), layouts standard, class_with_number and cutters_apart.
const LabelVariety& development_label_variety();
/// The held-out set: GNU FreeFont and URW base35 faces (fonts-freefont-ttf,
/// fonts-urw-base35), layouts two_lines and spaced_class. No vision change is tuned on it.
const LabelVariety& held_out_label_variety();
/// The set of that name ("development", "held_out").
/// @throws InputError naming the set and the known ones.
const LabelVariety& label_variety(std::string_view name);

/// One label's style drawn from `variety`.
LabelStyle draw_label_style(const LabelVariety& variety, std::mt19937_64& rng);

}  // namespace librarian::scene

#include "librarian/scene/label_style.h"

#include "librarian/common/error.h"

namespace librarian::scene {

std::string_view to_string(LabelLayout layout) {
  switch (layout) {
    case LabelLayout::standard:
      return "standard";
    case LabelLayout::class_with_number:
      return "class_with_number";
    case LabelLayout::cutters_apart:
      return "cutters_apart";
    case LabelLayout::two_lines:
      return "two_lines";
    case LabelLayout::spaced_class:
      return "spaced_class";
  }
  return "standard";
}

namespace {

std::string joined(const std::string& a, const std::string& separator, const std::string& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return a + separator + b;
}

std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < line.size()) {
    const std::size_t end = std::min(line.find(' ', start), line.size());
    if (end > start) out.push_back(line.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

}  // namespace

std::vector<std::string> lay_out(const std::vector<std::string>& standard_lines, LabelLayout layout) {
  auto part = [&](std::size_t i) { return i < standard_lines.size() ? standard_lines[i] : std::string(); };
  // any lines past the standard four stay as they are, at the end
  std::vector<std::string> extra;
  for (std::size_t i = 4; i < standard_lines.size(); ++i) extra.push_back(standard_lines[i]);
  std::vector<std::string> lines;
  switch (layout) {
    case LabelLayout::standard:
      lines = {part(0), part(1), part(2), part(3)};
      break;
    case LabelLayout::class_with_number:
      lines = {part(0) + part(1), part(2), part(3)};
      break;
    case LabelLayout::cutters_apart: {
      lines = {part(0), part(1)};
      for (const std::string& cutter : words(part(2))) lines.push_back(cutter);
      lines.push_back(part(3));
      break;
    }
    case LabelLayout::two_lines:
      lines = {part(0) + part(1), joined(part(2), " ", part(3))};
      break;
    case LabelLayout::spaced_class:
      lines = {joined(part(0), " ", part(1)), part(2), part(3)};
      break;
  }
  lines.insert(lines.end(), extra.begin(), extra.end());
  std::vector<std::string> out;
  for (std::string& line : lines) {
    if (!line.empty()) out.push_back(std::move(line));
  }
  return out;
}

bool LabelStyle::plain() const {
  const LabelStyle defaults;
  return text_scale == 1.0 && paper == defaults.paper && ink == defaults.ink && ink_strength == 1.0 && !left_aligned &&
         border == 0.0 && rotation == 0.0 && offset == defaults.offset && smudges == 0;
}

const LabelVariety& development_label_variety() {
  static const LabelVariety variety = [] {
    LabelVariety v;
    v.name = "development";
    v.fonts = {"DejaVuSans-Bold.ttf",          "DejaVuSans.ttf",
               "DejaVuSansCondensed-Bold.ttf", "DejaVuSerif-Bold.ttf",
               "DejaVuSansMono-Bold.ttf",      "LiberationSans-Bold.ttf",
               "LiberationSans-Regular.ttf",   "LiberationSansNarrow-Bold.ttf",
               "LiberationSerif-Bold.ttf",     "LiberationMono-Bold.ttf"};
    v.layouts = {LabelLayout::standard, LabelLayout::class_with_number, LabelLayout::cutters_apart};
    return v;
  }();
  return variety;
}

const LabelVariety& held_out_label_variety() {
  static const LabelVariety variety = [] {
    LabelVariety v;
    v.name = "held_out";
    v.fonts = {"FreeSansBold.ttf",     "FreeSans.ttf",          "FreeSerifBold.ttf",
               "FreeMonoBold.ttf",     "NimbusSans-Bold.otf",   "NimbusSansNarrow-Bold.otf",
               "NimbusRoman-Bold.otf", "NimbusMonoPS-Bold.otf", "URWGothic-Demi.otf",
               "C059-Bold.otf",        "P052-Bold.otf"};
    v.layouts = {LabelLayout::two_lines, LabelLayout::spaced_class};
    return v;
  }();
  return variety;
}

const LabelVariety& label_variety(std::string_view name) {
  if (name == "development") return development_label_variety();
  if (name == "held_out") return held_out_label_variety();
  throw InputError("label variety '" + std::string(name) + "' is not one of: none, development, held_out");
}

namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo >= hi ? lo : std::uniform_real_distribution<double>(lo, hi)(rng);
}
bool chance(std::mt19937_64& rng, double p) { return uniform(rng, 0.0, 1.0) < p; }
template <typename T>
const T& pick(std::mt19937_64& rng, const std::vector<T>& from) {
  return from[std::uniform_int_distribution<std::size_t>(0, from.size() - 1)(rng)];
}

}  // namespace

LabelStyle draw_label_style(const LabelVariety& variety, std::mt19937_64& rng) {
  if (variety.fonts.empty() || variety.layouts.empty()) {
    throw InputError("label variety '" + variety.name + "' has no fonts or no layouts");
  }
  // inks and papers as label printers and libraries use them, BGR
  static const std::vector<std::array<double, 3>> inks{{0.35, 0.14, 0.08}, {0.06, 0.12, 0.24}};
  static const std::vector<std::array<double, 3>> papers{{0.80, 0.93, 0.98}, {0.70, 0.94, 0.97}, {0.86, 0.87, 0.88}};
  LabelStyle style;
  style.font = pick(rng, variety.fonts);
  style.layout = pick(rng, variety.layouts);
  style.text_scale = uniform(rng, variety.text_scale_min, 1.0);
  if (chance(rng, variety.coloured_ink_probability)) style.ink = pick(rng, inks);
  if (chance(rng, variety.tinted_paper_probability)) style.paper = pick(rng, papers);
  if (chance(rng, variety.faded_probability)) {
    style.ink_strength = uniform(rng, variety.faded_ink_strength[0], variety.faded_ink_strength[1]);
  }
  style.left_aligned = chance(rng, variety.left_aligned_probability);
  if (chance(rng, variety.border_probability)) style.border = uniform(rng, 0.02, 0.04);
  style.rotation = uniform(rng, -variety.max_rotation, variety.max_rotation);
  style.offset = {uniform(rng, -variety.max_offset, variety.max_offset),
                  uniform(rng, -variety.max_offset, variety.max_offset)};
  if (chance(rng, variety.smudged_probability)) style.smudges = std::uniform_int_distribution<int>(1, 2)(rng);
  style.wear_seed = rng();
  return style;
}

}  // namespace librarian::scene

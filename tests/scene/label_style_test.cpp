#include "librarian/scene/label_style.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "librarian/common/error.h"
#include "librarian/scene/label_art.h"

namespace librarian::scene {
namespace {

using ::testing::ElementsAre;

const std::vector<std::string> kStandard{"QA", "76.73", ".C15 S6", "1999 v.2"};

TEST(LabelStyleTest, LayoutsSplitTheCallNumberAsLibrariesDo) {
  EXPECT_THAT(lay_out(kStandard, LabelLayout::standard), ElementsAre("QA", "76.73", ".C15 S6", "1999 v.2"));
  EXPECT_THAT(lay_out(kStandard, LabelLayout::class_with_number), ElementsAre("QA76.73", ".C15 S6", "1999 v.2"));
  EXPECT_THAT(lay_out(kStandard, LabelLayout::cutters_apart), ElementsAre("QA", "76.73", ".C15", "S6", "1999 v.2"));
  EXPECT_THAT(lay_out(kStandard, LabelLayout::two_lines), ElementsAre("QA76.73", ".C15 S6 1999 v.2"));
  EXPECT_THAT(lay_out(kStandard, LabelLayout::spaced_class), ElementsAre("QA 76.73", ".C15 S6", "1999 v.2"));
  // no date: no empty line
  EXPECT_THAT(lay_out({"B", "12", ".A2", ""}, LabelLayout::two_lines), ElementsAre("B12", ".A2"));
  EXPECT_THAT(lay_out({"B", "12", ".A2 B3 C4", "1950"}, LabelLayout::cutters_apart).size(), 6u);
  EXPECT_EQ(to_string(LabelLayout::spaced_class), "spaced_class");
}

TEST(LabelStyleTest, TheTwoSetsShareNoFontAndNoLayout) {
  const LabelVariety& development = development_label_variety();
  const LabelVariety& held_out = held_out_label_variety();
  for (const std::string& font : held_out.fonts)
    EXPECT_THAT(development.fonts, ::testing::Not(::testing::Contains(font)));
  for (LabelLayout layout : held_out.layouts) {
    EXPECT_THAT(development.layouts, ::testing::Not(::testing::Contains(layout)));
  }
  // every font is installed by the setup script's packages
  for (const LabelVariety* set : {&development, &held_out}) {
    for (const std::string& font : set->fonts) EXPECT_NO_THROW(find_font(font)) << font;
  }
  EXPECT_EQ(&label_variety("held_out"), &held_out);
  EXPECT_THAT([] { label_variety("fancy"); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("'fancy' is not one of")));
}

TEST(LabelStyleTest, DrawsRepeatablyWithinTheDocumentedRanges) {
  const LabelVariety& variety = development_label_variety();
  std::mt19937_64 first(7), second(7);
  std::map<std::string, int> fonts;
  std::set<LabelLayout> layouts;
  int faded = 0, bordered = 0, smudged = 0, left = 0, plain = 0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const LabelStyle a = draw_label_style(variety, first);
    const LabelStyle b = draw_label_style(variety, second);
    ASSERT_EQ(a.font, b.font);
    ASSERT_EQ(a.rotation, b.rotation);
    ASSERT_EQ(a.wear_seed, b.wear_seed);
    ++fonts[a.font];
    layouts.insert(a.layout);
    EXPECT_GE(a.text_scale, variety.text_scale_min);
    EXPECT_LE(a.text_scale, 1.0);
    EXPECT_LE(std::abs(a.rotation), variety.max_rotation);
    EXPECT_LE(std::abs(a.offset[0]), variety.max_offset);
    EXPECT_LE(std::abs(a.offset[1]), variety.max_offset);
    EXPECT_GE(a.ink_strength, variety.faded_ink_strength[0]);
    faded += a.ink_strength < 1.0;
    bordered += a.border > 0.0;
    smudged += a.smudges > 0;
    left += a.left_aligned;
    plain += a.plain();
  }
  EXPECT_EQ(fonts.size(), variety.fonts.size());
  EXPECT_EQ(layouts.size(), variety.layouts.size());
  EXPECT_NEAR(faded / double(n), variety.faded_probability, 0.03);
  EXPECT_NEAR(bordered / double(n), variety.border_probability, 0.03);
  EXPECT_NEAR(smudged / double(n), variety.smudged_probability, 0.03);
  EXPECT_NEAR(left / double(n), variety.left_aligned_probability, 0.03);
  EXPECT_EQ(plain, 0);  // the text scale and the askew print are drawn for every label
}

cv::Mat grey(const cv::Mat& label) {
  cv::Mat out;
  cv::cvtColor(label, out, cv::COLOR_BGR2GRAY);
  return out;
}

TEST(LabelStyleTest, TheDefaultStylePrintsTheFontOverloadByteForByte) {
  LabelPrinter printer;
  LabelStyle style;
  style.font = "LiberationMono-Bold.ttf";
  const cv::Mat by_font = printer.print(kStandard, "LiberationMono-Bold.ttf", 86, 100, 0.9);
  const cv::Mat by_style = printer.print(kStandard, style, 86, 100, 0.9);
  EXPECT_EQ(cv::norm(by_font, by_style, cv::NORM_INF), 0.0);
  EXPECT_EQ(printer.text_size(kStandard, style, 86, 100), printer.text_size(kStandard, style.font, 86, 100));
}

TEST(LabelStyleTest, WearChangesThePrintAsItSays) {
  LabelPrinter printer;
  const LabelStyle plain;
  const cv::Mat reference = grey(printer.print(kStandard, plain, 120, 140, 1.0));
  double darkest = 0;
  cv::minMaxLoc(reference, &darkest);

  LabelStyle faded = plain;
  faded.ink_strength = 0.5;
  double faded_darkest = 0;
  cv::minMaxLoc(grey(printer.print(kStandard, faded, 120, 140, 1.0)), &faded_darkest);
  EXPECT_GT(faded_darkest, darkest + 80);

  LabelStyle smaller = plain;
  smaller.text_scale = 0.6;
  EXPECT_LT(printer.text_size(kStandard, smaller, 120, 140), 0.65 * printer.text_size(kStandard, plain, 120, 140));

  // left-aligned text starts at the margin; centred text does not
  auto first_ink_column = [](const cv::Mat& g) {
    for (int x = 0; x < g.cols; ++x) {
      double lo = 255;
      cv::minMaxLoc(g.col(x), &lo);
      if (lo < 128) return x;
    }
    return g.cols;
  };
  LabelStyle left = plain;
  left.left_aligned = true;
  EXPECT_LT(first_ink_column(grey(printer.print(kStandard, left, 120, 140, 1.0))), first_ink_column(reference));

  // a frame inks the edge; an askew print keeps paper in the corners
  LabelStyle framed = plain;
  framed.border = 0.03;
  framed.rotation = 4.0;
  const cv::Mat framed_grey = grey(printer.print(kStandard, framed, 120, 140, 1.0));
  EXPECT_LT(framed_grey.at<uchar>(0, 60), 80);
  EXPECT_GT(framed_grey.at<uchar>(6, 6), 200);

  LabelStyle smudged = plain;
  smudged.smudges = 2;
  smudged.wear_seed = 3;
  EXPECT_LT(cv::mean(grey(printer.print(kStandard, smudged, 120, 140, 1.0)))[0], cv::mean(reference)[0] - 1.0);
}

}  // namespace
}  // namespace librarian::scene

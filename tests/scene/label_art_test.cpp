#include "librarian/scene/label_art.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "librarian/common/error.h"

namespace librarian::scene {
namespace {

TEST(LabelArtTest, FindsDebianFontsAndNamesMissingOnes) {
  EXPECT_TRUE(std::filesystem::exists(find_font("DejaVuSans-Bold.ttf")));
  EXPECT_TRUE(std::filesystem::exists(find_font("LiberationMono-Bold.ttf")));
  EXPECT_THAT([] { find_font("NoSuchFont.ttf"); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("font 'NoSuchFont.ttf'")));
}

TEST(LabelArtTest, PrintsDarkTextOnLightPaperInFourBands) {
  LabelPrinter printer;
  const cv::Mat label = printer.print({"QA", "76.73", ".C15", "1995"}, "DejaVuSans-Bold.ttf", 86, 100, 1.0);
  ASSERT_EQ(label.size(), cv::Size(86, 100));
  cv::Mat gray;
  cv::cvtColor(label, gray, cv::COLOR_BGR2GRAY);
  EXPECT_GT(gray.at<uchar>(1, 1), 230);  // paper in the corner
  // each quarter of the label holds ink: one line each
  for (int band = 0; band < 4; ++band) {
    double darkest = 255;
    cv::minMaxLoc(gray(cv::Rect(0, band * 25, 86, 25)), &darkest);
    EXPECT_LT(darkest, 80) << "line " << band + 1 << " is missing";
  }
  const cv::Mat aged = printer.print({"QA", "76.73", ".C15", "1995"}, "DejaVuSans-Bold.ttf", 86, 100, 0.6);
  cv::Mat aged_gray;
  cv::cvtColor(aged, aged_gray, cv::COLOR_BGR2GRAY);
  EXPECT_LT(aged_gray.at<uchar>(1, 1), 160);
}

TEST(LabelArtTest, AtlasPacksWithoutOverlapAndOpensPagesWhenFull) {
  Atlas atlas(256, 2);
  std::vector<AtlasPlacement> placed;
  for (int i = 0; i < 20; ++i) placed.push_back(atlas.add(cv::Mat(60, 50, CV_8UC3, cv::Scalar(i, i, i))));
  EXPECT_GT(atlas.pages().size(), 1u);
  for (std::size_t i = 0; i < placed.size(); ++i) {
    const auto& a = placed[i].uv;
    EXPECT_NEAR((a[2] - a[0]) * 256, 50, 1e-9);
    EXPECT_NEAR((a[3] - a[1]) * 256, 60, 1e-9);
    for (std::size_t j = 0; j < i; ++j) {
      if (placed[j].page != placed[i].page) continue;
      const auto& b = placed[j].uv;
      const bool apart = a[0] >= b[2] || b[0] >= a[2] || a[1] >= b[3] || b[1] >= a[3];
      EXPECT_TRUE(apart) << i << " overlaps " << j;
    }
  }
  // the pixels landed where the coordinates say
  const AtlasPlacement& last = placed.back();
  const cv::Mat& page = atlas.pages()[static_cast<std::size_t>(last.page)];
  EXPECT_EQ(page.at<cv::Vec3b>(static_cast<int>(last.uv[1] * 256) + 5, static_cast<int>(last.uv[0] * 256) + 5)[0], 19);
  EXPECT_THROW(atlas.add(cv::Mat(300, 10, CV_8UC3)), InputError);
}

}  // namespace
}  // namespace librarian::scene

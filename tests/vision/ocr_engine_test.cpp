#include "librarian/vision/ocr_engine.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "librarian/common/error.h"
#include "librarian/scene/label_art.h"

namespace librarian::vision {
namespace {

cv::Mat printed_line(const std::string& text) {
  scene::LabelPrinter printer;
  cv::Mat art = printer.print({text}, "DejaVuSans-Bold.ttf", 260, 70, 1.0), grey;
  cv::cvtColor(art, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

TEST(OcrEngineTest, TheRegistryNamesTesseractFirstAndRejectsUnknownNames) {
  const std::vector<std::string> names = ocr_engine_names();
  ASSERT_EQ(names.size(), 2u);
  EXPECT_EQ(names[0], "tesseract");
  EXPECT_EQ(names[1], "gocr");
  try {
    make_ocr_engine("ocrad");
    FAIL() << "no error for an unknown engine";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tesseract, gocr"), std::string::npos) << e.what();
  }
}

TEST(OcrEngineTest, TesseractReadsALineWithinItsCharacterSet) {
  const auto engine = make_ocr_engine("tesseract");
  EXPECT_EQ(engine->name(), "tesseract");
  const LineReading reading = engine->read_line(printed_line("2169.84"), "0123456789.");
  EXPECT_EQ(reading.text, "2169.84");
  EXPECT_GT(reading.confidence, 0.5);
  EXPECT_EQ(reading.character_confidence.size(), reading.text.size());
  // each character's box, left to right, inside the line
  ASSERT_EQ(reading.character_boxes.size(), reading.text.size());
  for (std::size_t i = 0; i < reading.character_boxes.size(); ++i) {
    const cv::Rect& box = reading.character_boxes[i];
    EXPECT_GT(box.area(), 0) << i;
    EXPECT_TRUE(i == 0 || box.x > reading.character_boxes[i - 1].x) << i;
  }
  // letters are not allowed on a class-number line, whatever the image shows
  const LineReading digits_only = engine->read_line(printed_line("QA"), "0123456789.");
  EXPECT_EQ(digits_only.text.find_first_of("QA"), std::string::npos) << digits_only.text;
  EXPECT_TRUE(engine->read_line(cv::Mat(), "0123456789").text.empty());
}

TEST(OcrEngineTest, GocrReadsALargeCleanLine) {
  const auto engine = make_ocr_engine("gocr");
  EXPECT_EQ(engine->name(), "gocr");
  cv::Mat line = printed_line("2169");
  cv::resize(line, line, {}, 2.0, 2.0, cv::INTER_CUBIC);
  const LineReading reading = engine->read_line(line, "0123456789");
  EXPECT_EQ(reading.text, "2169");
  EXPECT_DOUBLE_EQ(reading.confidence, 1.0);
}

}  // namespace
}  // namespace librarian::vision

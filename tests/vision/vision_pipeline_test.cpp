#include "librarian/vision/vision_pipeline.h"

#include <gtest/gtest.h>

#include "librarian/common/error.h"
#include "vision/synthetic_labels.h"

namespace librarian::vision {
namespace {

using testing::PlacedLabel;

TEST(VisionPipelineTest, EachLabelIsTrackedUnderOneIdAndReadOnceWhenTheReadingIsGood) {
  scene::LabelPrinter printer;
  const std::vector<PlacedLabel> labels = {
      {"QA76.73 .C15 1995", {150, 120}}, {"QA76.73 .C16 2001", {300, 120}}, {"QA76.9 .D3 1988", {450, 120}}};
  const auto engine = make_ocr_engine("tesseract");
  VisionPipeline pipeline(*engine);
  int reads = 0;
  for (int frame = 0; frame < 20; ++frame) {
    const auto& seen = pipeline.process(testing::shelf_with_labels(printer, labels, {-2.0F * frame, 0.0F}));
    ASSERT_EQ(seen.size(), labels.size()) << "frame " << frame;
    reads += pipeline.last_timings().labels_read;
  }
  ASSERT_EQ(pipeline.history().size(), labels.size());
  std::size_t i = 0;
  for (const auto& [id, label] : pipeline.history()) {
    ASSERT_TRUE(label.reading) << "track " << id;
    EXPECT_EQ(label.reading->text(), labels[i].call_number);
    EXPECT_EQ(label.track.frames_seen, 20);
    // a confident reading is final: that label was read once
    if (label.reading->confidence >= SelectionParameters{}.accept_confidence) {
      EXPECT_EQ(label.read_attempts, 1);
    }
    ++i;
  }
  // read when new; again only while unsure, and never more than the selection allows
  EXPECT_GE(reads, 3);
  EXPECT_LE(reads, 3 * SelectionParameters{}.max_attempts);
  EXPECT_NEAR(pipeline.tracker().flow().x, -2.0F, 0.5F);
}

TEST(VisionPipelineTest, AgreeingReadingsStrengthenEachOther) {
  LabelReading a, b, c;
  a.call_number = b.call_number = "QA76 .C1 1990";
  c.call_number = "QA76 .C7 1990";
  a.confidence = 0.6;
  b.confidence = 0.5;
  c.confidence = 0.7;
  EXPECT_NEAR(merge_readings(a, b).confidence, 0.8, 1e-12);
  EXPECT_EQ(*merge_readings(a, c).call_number, "QA76 .C7 1990");
}

TEST(VisionPipelineTest, EmptyImagesAreInputErrors) {
  const auto engine = make_ocr_engine("tesseract");
  VisionPipeline pipeline(*engine);
  EXPECT_THROW(pipeline.process(cv::Mat()), InputError);
  EXPECT_THROW(pipeline.process(cv::Mat(10, 10, CV_32F)), InputError);
}

}  // namespace
}  // namespace librarian::vision

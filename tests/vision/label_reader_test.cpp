#include "librarian/vision/label_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "librarian/lcc/catalog_index.h"

#include "vision/synthetic_labels.h"

namespace librarian::vision {
namespace {

using testing::PlacedLabel;

class LabelReaderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { engine_ = make_ocr_engine("tesseract").release(); }
  static void TearDownTestSuite() {
    delete engine_;
    engine_ = nullptr;
  }
  static OcrEngine* engine_;
  scene::LabelPrinter printer_;
};
OcrEngine* LabelReaderTest::engine_ = nullptr;

TEST(LabelGeometryTest, AngleIsEquationThirteen) {
  // B 10 px right of A and 1 px higher on screen: alpha = atan(1/10)
  const LabelQuad q{{cv::Point2f(100, 50), cv::Point2f(110, 49), cv::Point2f(112, 70), cv::Point2f(102, 71)}, 200, 0};
  EXPECT_NEAR(label_angle(q), std::atan(0.1), 1e-9);
}

TEST(LabelGeometryTest, TextLinesComeFromTheRowProfile) {
  cv::Mat binary(100, 60, CV_8U, cv::Scalar(255));
  for (int line = 0; line < 4; ++line) binary.rowRange(10 + 22 * line, 22 + 22 * line).colRange(10, 50).setTo(0);
  binary.row(98).colRange(5, 7).setTo(0);  // dust: one short row
  const auto lines = find_text_lines(binary, 0.35);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], std::make_pair(10, 22));
  EXPECT_EQ(lines[3], std::make_pair(76, 88));
}

TEST(LabelGeometryTest, EachLineAllowsTheCharactersOfItsPlace) {
  EXPECT_EQ(allowed_characters(0, 4).find_first_of("0123456789."), std::string::npos);
  EXPECT_EQ(allowed_characters(1, 4).find_first_of("ABCZ"), std::string::npos);
  EXPECT_NE(allowed_characters(2, 4).find('.'), std::string::npos);
  EXPECT_NE(allowed_characters(3, 4).find('v'), std::string::npos);
}

TEST(LabelGeometryTest, TheUprightLabelUndoesTheTilt) {
  scene::LabelPrinter printer;
  const PlacedLabel label{"QA76.73 .C15 1995", {320, 120}, {80, 110}, 8.0};
  cv::Mat grey;
  cv::cvtColor(testing::shelf_with_labels(printer, {label}), grey, cv::COLOR_BGR2GRAY);
  const cv::Mat upright = upright_label(grey, testing::true_quad(label), 220.0);
  ASSERT_EQ(upright.rows, 220);
  EXPECT_NEAR(upright.cols, 160, 2);
  // upright, the paper's border rows are light from edge to edge
  cv::Mat top_row = upright.row(6).colRange(8, upright.cols - 8);
  double darkest = 0.0;
  cv::minMaxLoc(top_row, &darkest);
  EXPECT_GT(darkest, 150.0);
}

TEST_F(LabelReaderTest, ReadsAPrintedLabelAtAKnownPlace) {
  const LabelReader reader(*engine_);
  for (double angle : {0.0, 6.0, -5.0}) {
    const PlacedLabel label{"QA76.73 .C15 1995", {320, 120}, {80, 110}, angle};
    const LabelReading reading = reader.read(testing::shelf_with_labels(printer_, {label}), testing::true_quad(label));
    ASSERT_TRUE(reading.call_number) << "angle " << angle << ": read '" << reading.raw << "'";
    EXPECT_EQ(*reading.call_number, "QA76.73 .C15 1995") << "angle " << angle;
    EXPECT_GT(reading.confidence, 0.5);
    EXPECT_FALSE(reading.catalog_entry);
  }
}

TEST_F(LabelReaderTest, ReadsOtherFontsAndMultiVolumeLabels) {
  const LabelReader reader(*engine_);
  for (const char* font : {"LiberationSerif-Bold.ttf", "DejaVuSansMono-Bold.ttf"}) {
    const PlacedLabel label{"PQ548 .C764 1981 v.2", {300, 120}, {84, 116}, 0.0};
    const LabelReading reading =
        reader.read(testing::shelf_with_labels(printer_, {label}, {0, 0}, font), testing::true_quad(label));
    EXPECT_EQ(reading.text(), "PQ548 .C764 1981 v.2") << font << ": lines read " << reading.raw;
  }
}

// some libraries print the class number beside its letters: more glyphs on the first line
// than a class's three letters say so, and the reading is the same as of the stacked label
TEST_F(LabelReaderTest, ReadsTheClassNumberPrintedBesideItsLetters) {
  const LabelReader reader(*engine_);
  for (const char* text : {"QA76.73 .C15 1995", "PQ548 .C764 1981", "KJV4305 .B6 2001"}) {
    for (scene::LabelLayout layout : {scene::LabelLayout::standard, scene::LabelLayout::class_with_number}) {
      const PlacedLabel label{text, {320, 120}, {110, 116}, 0.0};
      const LabelReading reading =
          reader.read(testing::shelf_with_labels(printer_, {label}, {0, 0}, "DejaVuSans-Bold.ttf", layout),
                      testing::true_quad(label));
      EXPECT_EQ(reading.text(), text) << scene::to_string(layout) << ": lines read " << reading.raw;
    }
  }
}

// maps' dates among the cutters, ordinals beside the class number, music's work numbers
// (docs/call_numbers.md): read as printed on stacked labels, and found in the catalog in
// every font, where a narrow word space the engine did not read is no matter
TEST_F(LabelReaderTest, ReadsTheRarerFormsOfCallNumbers) {
  const std::vector<std::string> texts = {"G4364 .C6 1922 .S3",   "G3804 .N4 E73 1935 .N42", "D570.3 77th .K5",
                                          "D570.33 32d .H4 2001", "HB3717 1929 .E37 1988",   "M452 .B42 op.59 1990",
                                          "M3.1 .M6 K.331",       "M1001 .D8 B.64",          "M23 .S38 D.759 2004",
                                          "M1010 .B3 BWV 1007"};
  std::vector<std::string> entries;
  for (const std::string& text : texts) entries.push_back(lcc::parse_or_throw(text).canonical());
  // near neighbours, so that a match is earned: another date, ordinal or work number
  for (const char* near : {"G4364 .C6 1923 .S3", "D570.3 78th .K5", "M452 .B42 op.58 1990", "M3.1 .M6 K.332"}) {
    entries.push_back(near);
  }
  const lcc::CatalogIndex catalog(entries);
  LabelReader as_read(*engine_);
  LabelReader against_catalog(*engine_);
  against_catalog.set_catalog(&catalog);
  for (const std::string& text : texts) {
    const std::string canonical = lcc::parse_or_throw(text).canonical();
    const PlacedLabel label{text, {320, 120}, {84, 116}, 0.0};
    const cv::Mat stacked = testing::shelf_with_labels(printer_, {label}, {0, 0}, "DejaVuSans-Bold.ttf");
    const LabelReading reading = as_read.read(stacked, testing::true_quad(label));
    EXPECT_EQ(reading.text(), canonical) << "lines read " << reading.raw;
    for (const char* font : {"DejaVuSans-Bold.ttf", "LiberationSans-Bold.ttf", "DejaVuSansMono-Bold.ttf"}) {
      const cv::Mat image = testing::shelf_with_labels(printer_, {label}, {0, 0}, font);
      const LabelReading matched = against_catalog.read(image, testing::true_quad(label));
      EXPECT_EQ(matched.catalog_entry.value_or("none"), canonical) << font << ": lines read " << matched.raw;
    }
  }
}

TEST_F(LabelReaderTest, ALineTheQuadCutsIsTakenFromTheWidenedLabel) {
  // the quad ends short of the label's right side, inside the widest line's last character
  const PlacedLabel label{"PR907 .O958 2008", {320, 120}, {80, 110}, 0.0};
  const cv::Mat image = testing::shelf_with_labels(printer_, {label});
  LabelQuad cut = testing::true_quad(label);
  for (int corner : {1, 2}) cut.corners[static_cast<std::size_t>(corner)].x -= 9.0F;
  const LabelReading reading = LabelReader(*engine_).read(image, cut);
  EXPECT_EQ(reading.as_read(), "PR907 .O958 2008") << "lines read " << reading.raw;
  // not widened, the line is the quad's, and its cut 8 is lost
  ReaderParameters quad_alone;
  quad_alone.widened_line_share = 0.0;
  EXPECT_EQ(LabelReader(*engine_, quad_alone).read(image, cut).as_read(), "PR907 .O95 2008");
}

TEST_F(LabelReaderTest, AReadingFoundInTheCatalogIsMarkedAsItsEntry) {
  LabelReader reader(*engine_);
  const lcc::CatalogIndex catalog({"QA76.73 .C15 1995", "QA76.73 .C16 1995", "TK5105 .A1 2001"});
  reader.set_catalog(&catalog);
  const PlacedLabel label{"QA76.73 .C15 1995", {320, 120}, {80, 110}, 0.0};
  const LabelReading reading = reader.read(testing::shelf_with_labels(printer_, {label}), testing::true_quad(label));
  ASSERT_TRUE(reading.catalog_entry);
  EXPECT_EQ(*reading.catalog_entry, "QA76.73 .C15 1995");
  EXPECT_EQ(reading.text(), *reading.catalog_entry);
}

// an engine that reads the lines it is given, in turn, whatever the image
class ScriptedEngine : public OcrEngine {
 public:
  explicit ScriptedEngine(std::vector<std::string> lines) : lines_(std::move(lines)) {}
  std::string name() const override { return "scripted"; }
  LineReading read_line(const cv::Mat&, std::string_view) override {
    LineReading reading;
    reading.text = next_ < lines_.size() ? lines_[next_++] : "";
    reading.confidence = 0.6;  // unsure, so each label height is tried
    if (next_ == lines_.size()) next_ = 0;
    return reading;
  }

 private:
  std::vector<std::string> lines_;
  std::size_t next_ = 0;
};

// a white label with six lines of eight dark glyphs each (narrow blocks, two pixels apart,
// `glyph_height` high), the text lines of a stacked label
cv::Mat six_line_label(LabelQuad& quad, int glyph_height = 10) {
  cv::Mat image(240, 640, CV_8UC3, cv::Scalar(40, 60, 90));
  cv::rectangle(image, cv::Rect(300, 40, 40, 160), cv::Scalar(240, 240, 240), cv::FILLED);
  for (int line = 0; line < 6; ++line) {
    for (int glyph = 0; glyph < 8; ++glyph) {
      cv::rectangle(image, cv::Rect(306 + 4 * glyph, 52 + 24 * line, 2, glyph_height), cv::Scalar(20, 20, 20),
                    cv::FILLED);
    }
  }
  quad = {{cv::Point2f(300, 40), cv::Point2f(339, 40), cv::Point2f(339, 199), cv::Point2f(300, 199)}, 6400, 0};
  return image;
}

TEST(LabelReaderCatalogTest, TheCatalogTellsAStackedClassDecimalFromAFirstCutter) {
  // ".84" under the class number read as ".B4": the class decimal, or a cutter B4
  ScriptedEngine engine({"Q", "791", ".B4", "P64", "X3", "2013"});
  LabelQuad quad;
  const cv::Mat image = six_line_label(quad);
  LabelReader reader(engine);
  const lcc::CatalogIndex decimal({"QA791.84 .P641 X3 2013", "QA76.73 .C15 1995"});
  reader.set_catalog(&decimal);
  LabelReading reading = reader.read(image, quad);
  ASSERT_TRUE(reading.catalog_entry) << "read " << reading.as_read();
  EXPECT_EQ(*reading.catalog_entry, "QA791.84 .P641 X3 2013");
  // the same lines, where the library holds the cutter instead: the cutter stands
  const lcc::CatalogIndex cutter({"QA791 .B4 P641 X3 2013", "QA76.73 .C15 1995"});
  reader.set_catalog(&cutter);
  reading = reader.read(image, quad);
  ASSERT_TRUE(reading.catalog_entry) << "read " << reading.as_read();
  EXPECT_EQ(*reading.catalog_entry, "QA791 .B4 P641 X3 2013");
}

// each script is what the engine reads, call by call: the lines of a four-line label, and
// the second reading where the reader looks again for a rarer form
TEST(LabelReaderShapeTest, TheRarerFormsAreTakenByTheirShapes) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      // an ordinal beside the class number, its letters read on the second look
      {{"D", "570.3 77", "570.3 77th", ".K5", "2001"}, "D570.3 77th .K5 2001"},
      // a work number's date glued to it, the narrow space not read
      {{"M", "452", ".B42", "op.591990"}, "M452 .B42 op.59 1990"},
      {{"M", "609", ".C7", "K.I271995"}, "M609 .C7 K.127 1995"},
      // a date between a map's cutters
      {{"G", "4364", ".C6 1922", ".S3"}, "G4364 .C6 1922 .S3"},
      // a line read as nothing after a cutter
      {{"QA", "76", ".C15", ""}, "QA76 .C15"},
  };
  for (const auto& [script, expected] : cases) {
    ScriptedEngine engine(script);
    LabelQuad quad;
    cv::Mat image = six_line_label(quad);
    // four lines only: the label's last two rows of glyphs painted over
    cv::rectangle(image, cv::Rect(300, 148, 40, 50), cv::Scalar(240, 240, 240), cv::FILLED);
    const LabelReading reading = LabelReader(engine).read(image, quad);
    EXPECT_EQ(reading.call_number.value_or("none"), expected) << "read " << reading.raw;
  }
}

TEST(LabelReaderCatalogTest, DigitsAloneUnderTheClassNumberAreItsDecimalWhenACutterFollows) {
  LabelQuad quad;
  const cv::Mat image = six_line_label(quad);
  // "64" with the cutter .P64 after it: the class decimal, its period lost (a cutter would
  // have lost its period and had its letter read as a digit as well)
  // (digits alone under the class number are read twice: the second time for an ordinal)
  ScriptedEngine bare_engine({"QA", "791", "64", "64", "P64", "X3", "2013"});
  const LabelReading bare = LabelReader(bare_engine).read(image, quad);
  ASSERT_TRUE(bare.call_number) << "read " << bare.raw;
  EXPECT_EQ(*bare.call_number, "QA791.64 .P64 X3 2013");
  // a catalog that holds the cutter .G4 instead still finds it, a few edits away
  ScriptedEngine catalog_engine({"QA", "791", "64", "64", "P64", "X3", "2013"});
  LabelReader reader(catalog_engine);
  const lcc::CatalogIndex cutter_catalog({"QA791 .G4 P64 X3 2013", "QA76.73 .C15 1995"});
  reader.set_catalog(&cutter_catalog);
  const LabelReading matched = reader.read(image, quad);
  ASSERT_TRUE(matched.catalog_entry) << "read " << matched.as_read();
  EXPECT_EQ(*matched.catalog_entry, "QA791 .G4 P64 X3 2013");
  // ".B4" parses either way: the cutter stands, as the grammar takes it
  ScriptedEngine cutter_engine({"QA", "791", ".B4", "P64", "X3", "2013"});
  const LabelReading cutter = LabelReader(cutter_engine).read(image, quad);
  ASSERT_TRUE(cutter.call_number) << "read " << cutter.raw;
  EXPECT_EQ(*cutter.call_number, "QA791 .B4 P64 X3 2013");
}

TEST(LabelReaderCatalogTest, AQuadThatTakesInTheSpineStillFindsTheLines) {
  // the quad reaches 12 px onto the dark spine left of the paper: every row has ink
  ScriptedEngine engine({"QA", "791", ".B4", "P64", "X3", "2013"});
  LabelQuad quad;
  const cv::Mat image = six_line_label(quad);
  quad = {{cv::Point2f(288, 40), cv::Point2f(339, 40), cv::Point2f(339, 199), cv::Point2f(288, 199)}, 8000, 0};
  const LabelReader reader(engine);
  const LabelReading reading = reader.read(image, quad);
  EXPECT_EQ(reading.lines.size(), 6u) << "read '" << reading.raw << "'";
  EXPECT_FALSE(reading.raw.empty());
}

// an engine that reads one script of lines per reading of the label, in turn
class AttemptEngine : public OcrEngine {
 public:
  explicit AttemptEngine(std::vector<std::vector<std::string>> attempts) : attempts_(std::move(attempts)) {}
  std::string name() const override { return "attempts"; }
  std::size_t attempts_read() const { return attempt_; }
  LineReading read_line(const cv::Mat&, std::string_view) override {
    const std::vector<std::string>& lines = attempts_[std::min(attempt_, attempts_.size() - 1)];
    LineReading reading;
    reading.text = line_ < lines.size() ? lines[line_] : "";
    reading.confidence = 0.9;
    if (++line_ == lines.size()) {
      line_ = 0;
      ++attempt_;
    }
    return reading;
  }

 private:
  std::vector<std::vector<std::string>> attempts_;
  std::size_t attempt_ = 0, line_ = 0;
};

TEST(LabelReaderCatalogTest, AReadingNoEntryAcceptsIsTriedAgainWithAnotherThreshold) {
  // the first threshold, at both heights, loses characters; the next reads the label
  const std::vector<std::string> garbled = {"QA", "7", ".B4", "PP", "3", "2013"};
  AttemptEngine engine({garbled, garbled, {"QA", "791", ".84", ".P641", "X3", "2013"}});
  LabelQuad quad;
  const cv::Mat image = six_line_label(quad);
  LabelReader reader(engine);
  const lcc::CatalogIndex catalog({"QA791.84 .P641 X3 2013", "QA76.73 .C15 1995"});
  reader.set_catalog(&catalog);
  const LabelReading reading = reader.read(image, quad);
  ASSERT_TRUE(reading.catalog_entry) << "read " << reading.as_read();
  EXPECT_EQ(*reading.catalog_entry, "QA791.84 .P641 X3 2013");
  EXPECT_EQ(reading.catalog_cost, 0.0);
}

// the six-line label read against a catalog of `entries`: the first reading loses one
// character ("P64" for "P641"), the next is exact. The reading, and how many it took
std::pair<LabelReading, std::size_t> read_one_character_lost(std::vector<std::string> entries) {
  AttemptEngine engine({{"QA", "791", ".84", ".P64", "X3", "2013"}, {"QA", "791", ".84", ".P641", "X3", "2013"}});
  LabelQuad quad;
  const cv::Mat image = six_line_label(quad);
  LabelReader reader(engine);
  const lcc::CatalogIndex catalog(std::move(entries));
  reader.set_catalog(&catalog);
  LabelReading reading = reader.read(image, quad);
  return {std::move(reading), engine.attempts_read()};
}

TEST(LabelReaderCatalogTest, AnEntryTheCatalogTakesClearlyStopsTheRetries) {
  // the entry is far from any other: the first reading stands
  const auto [reading, attempts] = read_one_character_lost({"QA791.84 .P641 X3 2013", "QA76.73 .C15 1995"});
  ASSERT_TRUE(reading.catalog_entry) << "read " << reading.as_read();
  EXPECT_EQ(*reading.catalog_entry, "QA791.84 .P641 X3 2013");
  EXPECT_EQ(attempts, 1u);
}

TEST(LabelReaderCatalogTest, AnEntryWithANearRivalIsTriedAgain) {
  // the library also holds "QA791.84 .P6 X3 2012": the catalog takes the first, only one
  // edit ahead, so the label is read again, and exactly
  const auto [reading, attempts] = read_one_character_lost({"QA791.84 .P641 X3 2013", "QA791.84 .P6 X3 2012"});
  ASSERT_TRUE(reading.catalog_entry) << "read " << reading.as_read();
  EXPECT_EQ(*reading.catalog_entry, "QA791.84 .P641 X3 2013");
  EXPECT_EQ(reading.catalog_cost, 0.0);
  EXPECT_EQ(attempts, 2u);
}

// an engine that reads one script of lines per reading of the label, in turn, each with its
// own confidence
class ConfidentAttemptEngine : public OcrEngine {
 public:
  using Attempt = std::pair<std::vector<std::string>, double>;
  explicit ConfidentAttemptEngine(std::vector<Attempt> attempts) : attempts_(std::move(attempts)) {}
  std::string name() const override { return "confident attempts"; }
  std::size_t attempts_read() const { return attempt_; }
  LineReading read_line(const cv::Mat&, std::string_view) override {
    const Attempt& attempt = attempts_[attempt_ % attempts_.size()];
    LineReading reading;
    reading.text = line_ < attempt.first.size() ? attempt.first[line_] : "";
    reading.confidence = attempt.second;
    if (++line_ == attempt.first.size()) {
      line_ = 0;
      ++attempt_;
    }
    return reading;
  }

 private:
  std::vector<Attempt> attempts_;
  std::size_t attempt_ = 0, line_ = 0;
};

// the six-line label's lines with its cutter's last digit lost, and read right
const std::vector<std::string> kLostDigit = {"QA", "791", ".84", ".P64", "X3", "2013"};
const std::vector<std::string> kReadRight = {"QA", "791", ".84", ".P641", "X3", "2013"};

// the six-line label read without a catalog
LabelReading read_without_catalog(OcrEngine& engine, const ReaderParameters& parameters = {}, int glyph_height = 10) {
  LabelQuad quad;
  const cv::Mat image = six_line_label(quad, glyph_height);
  return LabelReader(engine, parameters).read(image, quad);
}

TEST(LabelReaderRetryTest, WithoutACatalogTheCallNumberReadMostStands) {
  // no reading is sure, so all nine are made: one at 0.75 reads a cutter .P64, the other
  // eight at 0.6 read .P641. The surest alone would keep .P64; the readings agree on .P641
  std::vector<ConfidentAttemptEngine::Attempt> attempts(9, {kReadRight, 0.6});
  attempts.front() = {kLostDigit, 0.75};
  ConfidentAttemptEngine engine(attempts);
  const LabelReading reading = read_without_catalog(engine);
  EXPECT_EQ(engine.attempts_read(), 9u);
  ASSERT_TRUE(reading.call_number) << "read " << reading.raw;
  EXPECT_EQ(*reading.call_number, "QA791.84 .P641 X3 2013");
  EXPECT_DOUBLE_EQ(reading.confidence, 0.6);
}

TEST(LabelReaderRetryTest, WithoutACatalogASureFirstReadingStands) {
  // the first reading is sure: it is the only one made, whatever the others would say
  ConfidentAttemptEngine engine({{kLostDigit, 0.9}, {kReadRight, 0.6}, {kReadRight, 0.6}});
  const LabelReading reading = read_without_catalog(engine);
  EXPECT_EQ(engine.attempts_read(), 1u);
  ASSERT_TRUE(reading.call_number) << "read " << reading.raw;
  EXPECT_EQ(*reading.call_number, "QA791.84 .P64 X3 2013");
}

TEST(LabelReaderRetryTest, InACloserViewTwoReadingsThatAgreeStopTheRetriesAndNotASureOne) {
  // a sure misread first, then a right reading, another misread, and the right one again:
  // the fourth agrees with the second, and the retries stop there
  const std::vector<std::string> wrong_year = {"QA", "791", ".84", ".P641", "X3", "2018"};
  ConfidentAttemptEngine engine(
      {{kLostDigit, 0.95}, {kReadRight, 0.7}, {wrong_year, 0.6}, {kReadRight, 0.9}, {kLostDigit, 0.99}});
  const LabelReading reading = read_without_catalog(engine, closer_view_reader_parameters());
  EXPECT_EQ(engine.attempts_read(), 4u);
  ASSERT_TRUE(reading.call_number) << "read " << reading.raw;
  EXPECT_EQ(*reading.call_number, "QA791.84 .P641 X3 2013");
  // the same engine with the default parameters stops at the sure misread
  ConfidentAttemptEngine again({{kLostDigit, 0.95}, {kReadRight, 0.7}});
  EXPECT_EQ(read_without_catalog(again).call_number, std::optional<std::string>("QA791.84 .P64 X3 2013"));
  EXPECT_EQ(again.attempts_read(), 1u);
}

TEST(LabelReaderRetryTest, TheTextHeightIsTheLinesHeightInTheImage) {
  // the six bars are 10 px high in the image, whatever height the label is read at
  ConfidentAttemptEngine engine({{kReadRight, 0.9}});
  const LabelReading reading = read_without_catalog(engine);
  ASSERT_TRUE(reading.call_number) << "read " << reading.raw;
  EXPECT_NEAR(reading.text_height, 10.0, 1.0);
}

TEST(LabelReaderRetryTest, WithoutACatalogTextTooSmallForAnyHeightIsNotReadAgain) {
  // no reading is sure: without a catalog, lines 10 px high are read at all nine heights
  // and thresholds, lines 5 px high once
  const std::vector<ConfidentAttemptEngine::Attempt> unsure(9, {kLostDigit, 0.6});
  ConfidentAttemptEngine tall(unsure);
  read_without_catalog(tall, {}, 10);
  EXPECT_EQ(tall.attempts_read(), 9u);
  ConfidentAttemptEngine small(unsure);
  const LabelReading reading = read_without_catalog(small, {}, 5);
  EXPECT_EQ(small.attempts_read(), 1u);
  EXPECT_NEAR(reading.text_height, 5.0, 1.0);
  EXPECT_EQ(reading.call_number, std::optional<std::string>("QA791.84 .P64 X3 2013"));
  // with a catalog whose nearest entry has a near rival, the small text is read again: a
  // retry may land on the entry exactly
  ConfidentAttemptEngine small_with_catalog(unsure);
  LabelQuad quad;
  const cv::Mat image = six_line_label(quad, 5);
  LabelReader reader(small_with_catalog);
  const lcc::CatalogIndex catalog({"QA791.84 .P641 X3 2013", "QA791.84 .P6 X3 2012"});
  reader.set_catalog(&catalog);
  reader.read(image, quad);
  EXPECT_EQ(small_with_catalog.attempts_read(), 9u);
  // 0 retries every label, as a closer view does, which is the last
  ReaderParameters always;
  always.min_retry_text_height = 0.0;
  ConfidentAttemptEngine small_always(unsure);
  read_without_catalog(small_always, always, 5);
  EXPECT_EQ(small_always.attempts_read(), 9u);
  EXPECT_EQ(closer_view_reader_parameters().min_retry_text_height, 0.0);
}

LabelReading read_as(const std::string& call_number, double text_height) {
  LabelReading reading;
  reading.raw = call_number;
  if (!call_number.empty()) reading.call_number = call_number;
  reading.text_height = text_height;
  return reading;
}

// an engine that reads its script of lines in turn, sure, each character with a box: half
// the line image's height wide, one pixel apart, but `gap` pixels before the character at
// `gap_before` of `gap_line`
class BoxedEngine : public OcrEngine {
 public:
  BoxedEngine(std::vector<std::string> lines, std::size_t gap_line, std::size_t gap_before, int gap)
      : lines_(std::move(lines)), gap_line_(gap_line), gap_before_(gap_before), gap_(gap) {}
  std::string name() const override { return "boxed"; }
  LineReading read_line(const cv::Mat& line, std::string_view) override {
    const std::size_t index = next_;
    next_ = (next_ + 1) % lines_.size();
    LineReading reading;
    reading.text = lines_[index];
    reading.confidence = 0.9;
    const int width = line.rows / 2;
    int x = 10;
    for (std::size_t i = 0; i < reading.text.size(); ++i) {
      if (index == gap_line_ && i == gap_before_) x += gap_;
      reading.character_boxes.emplace_back(x, 10, width, line.rows - 20);
      reading.character_confidence.push_back(0.9);
      x += width + 1;
    }
    return reading;
  }

 private:
  std::vector<std::string> lines_;
  std::size_t gap_line_, gap_before_, next_ = 0;
  int gap_;
};

// a white label with four dark bars, the text lines of a call number
cv::Mat four_line_label(LabelQuad& quad) {
  cv::Mat image(240, 640, CV_8UC3, cv::Scalar(40, 60, 90));
  cv::rectangle(image, cv::Rect(300, 60, 60, 110), cv::Scalar(240, 240, 240), cv::FILLED);
  for (int line = 0; line < 4; ++line)
    cv::rectangle(image, cv::Rect(308, 70 + 24 * line, 44, 10), cv::Scalar(20, 20, 20), cv::FILLED);
  quad = {{cv::Point2f(300, 60), cv::Point2f(359, 60), cv::Point2f(359, 169), cv::Point2f(300, 169)}, 6600, 0};
  return image;
}

TEST(LabelReaderWordGapTest, AWordGapTheEngineReadNoSpaceForPartsTwoCutters) {
  // ".A301 I63" read as ".A301163": the second cutter's I read as 1, its space lost. The
  // characters' boxes still show the gap before it, as wide as the line image is high
  LabelQuad quad;
  const cv::Mat image = four_line_label(quad);
  const std::vector<std::string> lines = {"QA", "791", ".A301163", "1959"};
  BoxedEngine gapped(lines, 2, 5, image.rows);
  const LabelReading split = LabelReader(gapped).read(image, quad);
  ASSERT_TRUE(split.call_number) << "read " << split.raw;
  EXPECT_EQ(*split.call_number, "QA791 .A301 I63 1959");
  // one pixel apart, as within a word, the characters stay one cutter
  BoxedEngine glued(lines, 2, 5, 0);
  const LabelReading one = LabelReader(glued).read(image, quad);
  ASSERT_TRUE(one.call_number) << "read " << one.raw;
  EXPECT_EQ(*one.call_number, "QA791 .A301163 1959");
  // and the class number stays one number whatever gap its boxes show (the reader looks for
  // word gaps below it only, and the class number's normalisation drops spaces anyway)
  BoxedEngine class_gap({"QA", "7911", ".A301", "1959"}, 1, 3, image.rows);
  const LabelReading class_number = LabelReader(class_gap).read(image, quad);
  ASSERT_TRUE(class_number.call_number) << "read " << class_number.raw;
  EXPECT_EQ(*class_number.call_number, "QA7911 .A301 1959");
}

// a white label of four lines: bars, but the third line four glyphs, a period and three
// characters (".O88")
cv::Mat label_with_four_glyphs(LabelQuad& quad) {
  cv::Mat image(240, 640, CV_8UC3, cv::Scalar(40, 60, 90));
  cv::rectangle(image, cv::Rect(300, 60, 60, 110), cv::Scalar(240, 240, 240), cv::FILLED);
  for (int line : {0, 1, 3})
    cv::rectangle(image, cv::Rect(308, 70 + 24 * line, 44, 10), cv::Scalar(20, 20, 20), cv::FILLED);
  cv::rectangle(image, cv::Rect(310, 125, 3, 3), cv::Scalar(20, 20, 20), cv::FILLED);
  for (int x : {318, 329, 340}) cv::rectangle(image, cv::Rect(x, 118, 7, 10), cv::Scalar(20, 20, 20), cv::FILLED);
  quad = {{cv::Point2f(300, 60), cv::Point2f(359, 60), cv::Point2f(359, 169), cv::Point2f(300, 169)}, 6600, 0};
  return image;
}

TEST(LabelReaderGlyphCountTest, ALineReadWithMoreCharactersThanItsGlyphsIsReadAgain) {
  // the first reading has five characters for the line's four glyphs, one glyph read twice
  // (".O088"), and is sure; the next reads the four
  LabelQuad quad;
  const cv::Mat image = label_with_four_glyphs(quad);
  ConfidentAttemptEngine engine({{{"PR", "907", ".O088", "1984"}, 0.9}, {{"PR", "907", ".O88", "1984"}, 0.9}});
  const LabelReading reading = LabelReader(engine).read(image, quad);
  EXPECT_EQ(engine.attempts_read(), 2u);
  EXPECT_EQ(reading.as_read(), "PR907 .O88 1984");
  EXPECT_DOUBLE_EQ(reading.confidence, 0.9);
  // were every glyph taken to hold several characters, the first reading would stand
  ConfidentAttemptEngine believing({{{"PR", "907", ".O088", "1984"}, 0.9}, {{"PR", "907", ".O88", "1984"}, 0.9}});
  ReaderParameters wide_glyphs;
  wide_glyphs.character_width = 0.1;
  EXPECT_EQ(LabelReader(believing, wide_glyphs).read(image, quad).as_read(), "PR907 .O088 1984");
  EXPECT_EQ(believing.attempts_read(), 1u);
}

TEST(LabelReaderGlyphCountTest, BadLineParametersAreInputErrors) {
  ScriptedEngine engine({"QA"});
  for (double ReaderParameters::*field : {&ReaderParameters::character_width, &ReaderParameters::min_word_gap}) {
    for (double bad : {0.0, -1.0, std::nan("")}) {
      ReaderParameters parameters;
      parameters.*field = bad;
      EXPECT_THROW(LabelReader(engine, parameters), InputError) << bad;
    }
  }
  ReaderParameters negative_share;
  negative_share.widened_line_share = -0.1;
  EXPECT_THROW(LabelReader(engine, negative_share), InputError);
  ReaderParameters no_widening;
  no_widening.widened_line_share = 0.0;
  EXPECT_NO_THROW(LabelReader(engine, no_widening));
  for (double bad : {-1.0, std::nan("")}) {
    ReaderParameters retry_height;
    retry_height.min_retry_text_height = bad;
    EXPECT_THROW(LabelReader(engine, retry_height), InputError) << bad;
  }
}

TEST(CloserLookTest, SmallTextIsReadAgainFromAsCloseAsItNeeds) {
  const CloserLookParameters p;  // under 9.5 px, brought to 11 px, no closer than 0.16 m
  // tall enough: no closer look
  EXPECT_FALSE(closer_look_distance(read_as("QA76 .C15 1995", 9.5), 0.30, p));
  // 8 px at 0.30 m reach 11 px at 0.30 * 8 / 11 m
  const std::optional<double> near = closer_look_distance(read_as("QA76 .C15 1995", 8.0), 0.30, p);
  ASSERT_TRUE(near);
  EXPECT_NEAR(*near, 0.30 * 8.0 / 11.0, 1e-9);
  // 4 px would need 0.109 m: the least distance instead
  EXPECT_EQ(closer_look_distance(read_as("QA76 .C15 1995", 4.0), 0.30, p), std::optional<double>(0.16));
  // nothing read, or no line found: from the least distance, whatever the lines' height
  EXPECT_EQ(closer_look_distance(read_as("", 12.0), 0.30, p), std::optional<double>(0.16));
  EXPECT_EQ(closer_look_distance(read_as("QA76 .C15 1995", 0.0), 0.30, p), std::optional<double>(0.16));
  // already as close as it may come: no look
  EXPECT_FALSE(closer_look_distance(read_as("QA76 .C15 1995", 4.0), 0.16, p));
  EXPECT_FALSE(closer_look_distance(read_as("", 0.0), 0.15, p));
  // read in a still twice as fine as the video frame: 16 px there are 8 in the frame
  const std::optional<double> from_still = closer_look_distance(read_as("QA76 .C15 1995", 16.0), 0.30, p, 2);
  ASSERT_TRUE(from_still);
  EXPECT_NEAR(*from_still, 0.30 * 8.0 / 11.0, 1e-9);
  EXPECT_FALSE(closer_look_distance(read_as("QA76 .C15 1995", 19.0), 0.30, p, 2));
  EXPECT_THROW(closer_look_distance(read_as("QA76 .C15 1995", 8.0), 0.30, p, 0), InputError);
}

TEST(MedianReadingTest, TheReadingNearestTheOthersStandsAndTiesGoToThePreferred) {
  // two that agree outvote the third, whichever is preferred
  EXPECT_EQ(median_reading({read_as("PQ548 .C589", 10), read_as("PQ48 .C589", 10), read_as("PQ548 .C589", 10)}, 1), 0u);
  // three that all disagree: the one between the others (one edit from each)
  EXPECT_EQ(median_reading({read_as("PQ5438 .C589", 10), read_as("PQ48 .C589", 10), read_as("PQ548 .C589", 10)}, 1),
            2u);
  // each one edit from the others: the preferred
  EXPECT_EQ(median_reading({read_as("QA2169 1984", 10), read_as("QA2169 1934", 10), read_as("QA2169 1994", 10)}, 1),
            1u);
  // two readings that differ: the preferred; one: itself
  EXPECT_EQ(median_reading({read_as("QA76", 10), read_as("QA77", 10)}, 0), 0u);
  EXPECT_EQ(median_reading({read_as("QA76", 10)}, 0), 0u);
  // an unparsed reading is compared by its raw text, and weighs nothing
  LabelReading unparsed;
  unparsed.raw = "0A76";
  EXPECT_EQ(median_reading({read_as("QA76", 10), unparsed, read_as("QA76", 10)}, 1), 0u);
  EXPECT_EQ(median_reading({unparsed, read_as("0A76", 10), read_as("QA77", 10)}, 0, {5.0, 1.0, 1.2}), 2u);
  // weighed by the scale of each view (one over its distance): the nearer view's reading
  // stands against the farther one's, where alike they tie and go to the preferred
  EXPECT_EQ(median_reading({read_as("PC6500 .G4 Z01", 10), read_as("PC6500 .G4 2018", 10)}, 0), 0u);
  EXPECT_EQ(median_reading({read_as("PC6500 .G4 Z01", 10), read_as("PC6500 .G4 2018", 10)}, 0, {1 / 0.20, 1 / 0.18}),
            1u);
  // of three that all disagree, alike the one between the others (4 and 6 edits from them)
  // stands; weighed, the two closer views outweigh the aligned one
  const std::vector<LabelReading> three = {read_as("PC2500 .G4 O1", 8), read_as("PC50 .Z01", 8),
                                           read_as("PC6500 .G4 2018", 8)};
  EXPECT_EQ(median_reading(three, 1), 0u);
  EXPECT_EQ(median_reading(three, 1, {1 / 0.30, 1 / 0.20, 1 / 0.18}), 2u);
  EXPECT_THROW(median_reading(three, 1, {1.0, 1.0}), InputError);
  EXPECT_THROW(median_reading(three, 1, {1.0, -1.0, 1.0}), InputError);
  EXPECT_THROW(median_reading({}, 0), InputError);
  EXPECT_THROW(median_reading({read_as("QA76", 10)}, 1), InputError);
}

TEST(CloserLookTest, BadParametersAreInputErrors) {
  const LabelReading reading = read_as("QA76 .C15 1995", 8.0);
  EXPECT_THROW(closer_look_distance(reading, 0.0), InputError);
  for (double CloserLookParameters::*field :
       {&CloserLookParameters::min_text_height, &CloserLookParameters::wanted_text_height,
        &CloserLookParameters::min_distance, &CloserLookParameters::back_off, &CloserLookParameters::tie_step}) {
    CloserLookParameters p;
    p.*field = 0.0;
    EXPECT_THROW(closer_look_distance(reading, 0.30, p), InputError);
  }
}

TEST_F(LabelReaderTest, ABlankLabelReadsNothingWithNoConfidence) {
  const LabelReader reader(*engine_);
  cv::Mat image(240, 640, CV_8UC3, cv::Scalar(40, 60, 90));
  cv::rectangle(image, cv::Rect(280, 60, 80, 110), cv::Scalar(240, 240, 240), cv::FILLED);
  const LabelQuad quad{
      {cv::Point2f(280, 60), cv::Point2f(359, 60), cv::Point2f(359, 169), cv::Point2f(280, 169)}, 8800, 0};
  const LabelReading reading = reader.read(image, quad);
  EXPECT_FALSE(reading.call_number);
  EXPECT_EQ(reading.confidence, 0.0);
  EXPECT_THROW(reader.read(cv::Mat(), quad), InputError);
}

}  // namespace
}  // namespace librarian::vision

#include "librarian/vision/label_reader.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "librarian/common/error.h"
#include "librarian/lcc/call_number.h"
#include "librarian/lcc/ocr_repair.h"

namespace librarian::vision {
namespace {

constexpr const char* kLetters = "ABCDEFGHIJKLMNOPQRSTUVWXYZ";
constexpr const char* kClassNumber = "0123456789.";
constexpr const char* kCutters = ".ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
constexpr const char* kYearAndExtras = "0123456789.abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ";

cv::Mat to_grey(const cv::Mat& image) {
  if (image.empty()) throw InputError("label reading: empty image");
  if (image.type() == CV_8UC1) return image;
  if (image.type() == CV_8UC3) {
    cv::Mat grey;
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    return grey;
  }
  throw InputError("label reading: the image must be 8-bit grey or BGR");
}

// a line's dark extent across, with padding, as the engine wants it
cv::Mat line_image(const cv::Mat& binary, std::pair<int, int> rows, int padding) {
  const int pad_rows = std::max(1, (rows.second - rows.first) / 6);
  const int top = std::max(0, rows.first - pad_rows), bottom = std::min(binary.rows, rows.second + pad_rows);
  cv::Mat band = binary.rowRange(top, bottom);
  int left = band.cols, right = -1;
  for (int c = 0; c < band.cols; ++c) {
    if (band.rows - cv::countNonZero(band.col(c)) > 0) {
      left = std::min(left, c);
      right = c;
    }
  }
  if (right < left) return {};
  cv::Mat line;
  cv::copyMakeBorder(band.colRange(left, right + 1), line, padding, padding, padding, padding, cv::BORDER_CONSTANT, 255);
  return line;
}

// what the lines' places say about their form: class letters run together, a cutter line
// starts with its period
std::string normalise_line(std::string text, int index, int count) {
  std::erase_if(text, [&](char c) { return c == ' ' && index < 2; });
  while (!text.empty() && text.front() == ' ') text.erase(text.begin());
  while (!text.empty() && text.back() == ' ') text.pop_back();
  const bool cutter_line = index >= 2 && (index < count - 1 || count == 3);
  if (cutter_line && !text.empty() && text.front() >= 'A' && text.front() <= 'Z') text.insert(text.begin(), '.');
  // a second cutter glued to the first ("R326W28"): engines drop narrow spaces
  if (cutter_line) {
    for (std::size_t i = 2; i < text.size(); ++i) {
      if (text[i] >= 'A' && text[i] <= 'Z' && text[i - 1] >= '0' && text[i - 1] <= '9') text.insert(text.begin() + static_cast<std::ptrdiff_t>(i), ' ');
    }
  }
  return text;
}

}  // namespace

double label_angle(const LabelQuad& label) {
  const cv::Point2f& a = label.corners[0];
  const cv::Point2f& b = label.corners[1];
  return std::atan2(a.y - b.y, b.x - a.x);
}

cv::Mat upright_label(const cv::Mat& grey, const LabelQuad& label, double height) {
  const auto& c = label.corners;
  const double width_px = 0.5 * (cv::norm(c[1] - c[0]) + cv::norm(c[2] - c[3]));
  const double height_px = 0.5 * (cv::norm(c[3] - c[0]) + cv::norm(c[2] - c[1]));
  if (width_px < 2.0 || height_px < 2.0) return {};
  const double scale = height / height_px;
  const cv::Point2f centre = 0.25f * (c[0] + c[1] + c[2] + c[3]);
  // rotate by -alpha about the centre (OpenCV's positive angle turns counter-clockwise on screen)
  const double alpha_degrees = label_angle(label) * 180.0 / CV_PI;
  cv::Mat transform = cv::getRotationMatrix2D(centre, -alpha_degrees, scale);
  const cv::Size size(static_cast<int>(std::lround(width_px * scale)), static_cast<int>(std::lround(height)));
  transform.at<double>(0, 2) += size.width / 2.0 - centre.x;
  transform.at<double>(1, 2) += size.height / 2.0 - centre.y;
  cv::Mat upright;
  cv::warpAffine(grey, upright, transform, size, cv::INTER_CUBIC, cv::BORDER_REPLICATE);
  return upright;
}

std::vector<std::pair<int, int>> find_text_lines(const cv::Mat& binary, double min_line_fraction) {
  std::vector<std::pair<int, int>> bands;
  int start = -1;
  for (int r = 0; r <= binary.rows; ++r) {
    const bool text = r < binary.rows && binary.cols - cv::countNonZero(binary.row(r)) > 0;
    if (text && start < 0) start = r;
    if (!text && start >= 0) {
      bands.emplace_back(start, r);
      start = -1;
    }
  }
  int tallest = 0;
  for (const auto& band : bands) tallest = std::max(tallest, band.second - band.first);
  std::erase_if(bands, [&](const auto& band) { return band.second - band.first < min_line_fraction * tallest; });
  return bands;
}

std::string allowed_characters(int index, int count) {
  if (index == 0) return kLetters;
  if (index == 1) return kClassNumber;
  if (count >= 4 && index == count - 1) return kYearAndExtras;
  return kCutters;
}

LabelReader::LabelReader(OcrEngine& engine, ReaderParameters parameters) : engine_(engine), parameters_(parameters) {}

LabelReading LabelReader::read(const cv::Mat& image, const LabelQuad& label) const {
  const cv::Mat grey = to_grey(image);
  LabelReading best;
  for (double height : parameters_.label_heights) {
    LabelReading reading = read_at(grey, label, height);
    if (best.lines.empty() || reading.confidence > best.confidence) best = std::move(reading);
    if (best.confidence >= parameters_.accept_confidence) break;
  }
  return best;
}

LabelReading LabelReader::read_at(const cv::Mat& grey, const LabelQuad& label, double height) const {
  LabelReading reading;
  const cv::Mat upright = upright_label(grey, label, height);
  if (upright.empty()) return reading;
  const int mx = static_cast<int>(upright.cols * parameters_.margin), my = static_cast<int>(upright.rows * parameters_.margin);
  if (upright.cols - 2 * mx < 4 || upright.rows - 2 * my < 4) return reading;
  const cv::Mat inner = upright(cv::Rect(mx, my, upright.cols - 2 * mx, upright.rows - 2 * my));
  // the local binarisation: Otsu's threshold on this label alone
  cv::Mat binary;
  cv::threshold(inner, binary, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);

  const std::vector<std::pair<int, int>> bands = find_text_lines(binary, parameters_.min_line_fraction);
  const int count = static_cast<int>(bands.size());
  if (count < 2) return reading;
  double worst = 1.0;
  for (int i = 0; i < count; ++i) {
    const cv::Mat line = line_image(binary, bands[i], parameters_.line_padding);
    const LineReading read = line.empty() ? LineReading{} : engine_.read_line(line, allowed_characters(i, count));
    reading.lines.push_back(normalise_line(read.text, i, count));
    worst = std::min(worst, read.text.empty() ? 0.0 : read.confidence);
  }
  for (const std::string& line : reading.lines) {
    if (line.empty()) continue;
    reading.raw += (reading.raw.empty() ? "" : " ") + line;
  }
  if (reading.raw.empty()) return reading;
  const std::vector<lcc::RepairCandidate> candidates = lcc::repair_ocr(reading.raw);
  if (candidates.empty()) {
    reading.confidence = 0.0;
    return reading;
  }
  reading.call_number = candidates.front().number.canonical();
  reading.repairs = candidates.front().changes;
  // a repair is a guess: each unit of its cost halves the confidence, and a tie with a
  // second candidate leaves no reason to prefer the first
  const bool tie = candidates.size() > 1 && candidates[1].cost - candidates[0].cost < 1e-9;
  reading.confidence = tie ? 0.0 : worst * std::exp2(-candidates.front().cost);
  return reading;
}

}  // namespace librarian::vision

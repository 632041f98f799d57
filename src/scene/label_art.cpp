#include "librarian/scene/label_art.h"

#include <random>
#include <utility>

#include <opencv2/freetype.hpp>
#include <opencv2/imgproc.hpp>

#include "librarian/common/error.h"

namespace librarian::scene {

std::filesystem::path find_font(const std::string& name) {
  const std::filesystem::path direct(name);
  if (direct.is_absolute() && std::filesystem::exists(direct)) return direct;
  std::error_code error;
  for (const char* root : {"/usr/share/fonts/truetype", "/usr/share/fonts"}) {
    if (!std::filesystem::is_directory(root, error)) continue;
    for (auto it = std::filesystem::recursive_directory_iterator(root, error);
         it != std::filesystem::recursive_directory_iterator(); it.increment(error)) {
      if (error) break;
      if (it->path().filename() == name) return it->path();
    }
  }
  throw InputError("font '" + name +
                   "' is not in /usr/share/fonts (the defaults come from Debian's fonts-dejavu-core "
                   "and fonts-liberation)");
}

struct LabelPrinter::Fonts {
  std::map<std::string, cv::Ptr<cv::freetype::FreeType2>> loaded;
  cv::freetype::FreeType2& get(const std::string& name) {
    auto found = loaded.find(name);
    if (found == loaded.end()) {
      cv::Ptr<cv::freetype::FreeType2> face = cv::freetype::createFreeType2();
      face->loadFontData(find_font(name).string(), 0);
      found = loaded.emplace(name, face).first;
    }
    return *found->second;
  }
};

LabelPrinter::LabelPrinter() : fonts_(std::make_unique<Fonts>()) {}
LabelPrinter::~LabelPrinter() = default;

namespace {

// the label's lines stacked further, as label printers do on narrow spines: each cutter and
// extra on a line of its own, then the class decimal under the class number
std::vector<std::string> split_at_spaces(const std::vector<std::string>& lines) {
  std::vector<std::string> out;
  for (const std::string& line : lines) {
    std::size_t start = 0;
    while (start <= line.size()) {
      const std::size_t end = std::min(line.find(' ', start), line.size());
      if (end > start) out.push_back(line.substr(start, end - start));
      start = end + 1;
    }
  }
  return out;
}

std::vector<std::string> split_class_decimal(std::vector<std::string> lines) {
  if (lines.size() < 2) return lines;
  const std::size_t dot = lines[1].find('.');
  if (dot == std::string::npos || dot == 0) return lines;
  const std::string decimal = lines[1].substr(dot);
  lines[1].resize(dot);
  lines.insert(lines.begin() + 2, decimal);
  return lines;
}

int fitted_text_height(const std::vector<std::string>& lines, cv::freetype::FreeType2& face, int width, int height) {
  const int count = std::max<int>(1, static_cast<int>(lines.size()));
  const int margin = std::max(1, width / 14);
  const double line_pitch = static_cast<double>(height - 2 * margin) / count;
  // one text height for all lines: the largest that lets the widest line fit
  int text = static_cast<int>(line_pitch * 0.8);
  for (const std::string& line : lines) {
    if (line.empty()) continue;
    int baseline = 0;
    const cv::Size size = face.getTextSize(line, text, -1, &baseline);
    if (size.width > width - 2 * margin) {
      text = std::max(4, static_cast<int>(text * static_cast<double>(width - 2 * margin) / size.width));
    }
  }
  return text;
}

// the layout with the largest text: the four lines, or stacked further on narrow labels;
// its lines and font size
std::pair<std::vector<std::string>, int> layout(const std::vector<std::string>& given_lines,
                                                cv::freetype::FreeType2& face, int width, int height) {
  std::vector<std::string> lines = given_lines;
  int text = fitted_text_height(lines, face, width, height);
  for (const std::vector<std::string>& stacked :
       {split_at_spaces(given_lines), split_class_decimal(split_at_spaces(given_lines))}) {
    const int candidate = fitted_text_height(stacked, face, width, height);
    if (candidate > text * 1.15) {
      lines = stacked;
      text = candidate;
    }
  }
  return {lines, text};
}

}  // namespace

int LabelPrinter::text_size(const std::vector<std::string>& lines, const std::string& font, int width, int height) {
  return layout(lines, fonts_->get(font), width, height).second;
}

int LabelPrinter::text_size(const std::vector<std::string>& lines, const LabelStyle& style, int width, int height) {
  const int fitted = text_size(lines, style.font, width, height);
  return std::max(4, static_cast<int>(fitted * std::clamp(style.text_scale, 0.5, 1.0)));
}

cv::Mat LabelPrinter::print(const std::vector<std::string>& given_lines, const std::string& font, int width, int height,
                            double brightness) {
  LabelStyle style;
  style.font = font;
  return print(given_lines, style, width, height, brightness);
}

namespace {

cv::Scalar bgr(const std::array<double, 3>& colour, double scale) {
  return cv::Scalar(colour[0] * scale, colour[1] * scale, colour[2] * scale);
}

// the print turned about the label's centre; the paper beyond it is the paper at its edge
void rotate_print(cv::Mat& label, double degrees) {
  const cv::Mat turn = cv::getRotationMatrix2D(cv::Point2f(label.cols / 2.0F, label.rows / 2.0F), degrees, 1.0);
  cv::Mat turned;
  cv::warpAffine(label, turned, turn, label.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  label = turned;
}

// grey-brown smudges, soft-edged, where the style's wear seed puts them
void smudge(cv::Mat& label, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  cv::Mat ink(label.size(), CV_32F, cv::Scalar(0));
  for (int i = 0; i < count; ++i) {
    const cv::Point centre(static_cast<int>(uniform(0, label.cols)), static_cast<int>(uniform(0, label.rows)));
    const cv::Size axes(std::max(1, static_cast<int>(uniform(0.1, 0.3) * label.cols)),
                        std::max(1, static_cast<int>(uniform(0.05, 0.2) * label.rows)));
    cv::ellipse(ink, centre, axes, uniform(0, 180), 0, 360, cv::Scalar(uniform(0.15, 0.35)), -1);
  }
  const double soften = std::max(1.0, 0.05 * std::min(label.cols, label.rows));
  cv::GaussianBlur(ink, ink, cv::Size(), soften);
  const cv::Vec3f stain(70, 80, 90);
  for (int y = 0; y < label.rows; ++y) {
    for (int x = 0; x < label.cols; ++x) {
      const float a = ink.at<float>(y, x);
      cv::Vec3b& pixel = label.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) pixel[c] = cv::saturate_cast<uchar>(pixel[c] * (1 - a) + stain[c] * a);
    }
  }
}

}  // namespace

cv::Mat LabelPrinter::print(const std::vector<std::string>& given_lines, const LabelStyle& style, int width, int height,
                            double brightness) {
  // paper: white, a little warm when aged, or the style's tint
  const double paper_level = 255.0 * std::clamp(brightness, 0.0, 1.0);
  cv::Mat label(height, width, CV_8UC3, bgr(style.paper, paper_level));
  cv::freetype::FreeType2& face = fonts_->get(style.font);
  auto [lines, text] = layout(given_lines, face, width, height);
  text = std::max(4, static_cast<int>(text * std::clamp(style.text_scale, 0.5, 1.0)));
  const int count = std::max<int>(1, static_cast<int>(lines.size()));
  const int margin = std::max(1, width / 14);
  const double line_pitch = static_cast<double>(height - 2 * margin) / count;
  // faded ink is the ink blended toward the paper
  const double strength = std::clamp(style.ink_strength, 0.0, 1.0);
  std::array<double, 3> ink_colour{};
  for (int c = 0; c < 3; ++c) {
    const double paper = style.paper[c] * paper_level, ink = style.ink[c] * 255.0;
    ink_colour[c] = paper + (ink - paper) * strength;
  }
  const cv::Scalar ink = bgr(ink_colour, 1.0);
  const int shift_x = static_cast<int>(std::lround(style.offset[0] * width));
  const int shift_y = static_cast<int>(std::lround(style.offset[1] * height));
  for (int i = 0; i < count && i < static_cast<int>(lines.size()); ++i) {
    const std::string& line = lines[static_cast<std::size_t>(i)];
    if (line.empty()) continue;
    int baseline = 0;
    const cv::Size size = face.getTextSize(line, text, -1, &baseline);
    const int x = (style.left_aligned ? margin : (width - size.width) / 2) + shift_x;
    const int y = static_cast<int>(margin + line_pitch * (i + 0.5) + size.height / 2.0) + shift_y;
    face.putText(label, line, cv::Point(x, y), text, ink, -1, cv::LINE_AA, true);
  }
  if (style.rotation != 0.0) rotate_print(label, style.rotation);
  if (style.border > 0.0) {
    const int thickness = std::max(1, static_cast<int>(std::lround(style.border * width)));
    cv::rectangle(label, cv::Rect(0, 0, width, height), ink, thickness);
  }
  if (style.smudges > 0) smudge(label, style.smudges, style.wear_seed);
  return label;
}

Atlas::Atlas(int page_size, int padding) : page_size_(page_size), padding_(padding) {}

AtlasPlacement Atlas::add(const cv::Mat& image) {
  const int w = image.cols + padding_, h = image.rows + padding_;
  if (w > page_size_ || h > page_size_) {
    throw InputError("label art of " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                     " px does not fit an atlas page of " + std::to_string(page_size_) + " px");
  }
  if (pages_.empty() || x_ + w > page_size_) {
    x_ = 0;
    y_ += row_height_;
    row_height_ = 0;
  }
  if (pages_.empty() || y_ + h > page_size_) {
    pages_.emplace_back(page_size_, page_size_, CV_8UC3, cv::Scalar(128, 128, 128));
    x_ = y_ = row_height_ = 0;
  }
  image.copyTo(pages_.back()(cv::Rect(x_, y_, image.cols, image.rows)));
  AtlasPlacement placement;
  placement.page = static_cast<int>(pages_.size()) - 1;
  const double size = page_size_;
  placement.uv = {x_ / size, y_ / size, (x_ + image.cols) / size, (y_ + image.rows) / size};
  x_ += w;
  row_height_ = std::max(row_height_, h);
  return placement;
}

}  // namespace librarian::scene

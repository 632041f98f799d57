#pragma once
/// @file
/// Optical character recognition of one text line, behind one interface: the engines are
/// private backends in a registry chosen at run time by name (Tesseract, the default, and
/// GOCR, the papers' engine, kept as the baseline).

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

namespace librarian::vision {

/// What an engine read on one line.
struct LineReading {
  std::string text;         ///< characters read; '_' marks one the engine could not read
  double confidence = 0.0;  ///< 0-1, the engine's own
  /// Per character of `text`, the engine's confidence in it (0-1; 1 for the spaces).
  std::vector<double> character_confidence;
  /// Per character of `text`, where the engine saw it in the line image (empty for the
  /// spaces), when the engine tells; otherwise empty.
  std::vector<cv::Rect> character_boxes;
};

/// An OCR engine. Not thread-safe: one per thread.
class OcrEngine {
 public:
  virtual ~OcrEngine() = default;
  OcrEngine() = default;
  OcrEngine(const OcrEngine&) = delete;
  OcrEngine& operator=(const OcrEngine&) = delete;

  virtual std::string name() const = 0;
  /// Reads one line of dark text on a light background (8-bit grey), allowing only the
  /// characters in `allowed` (and spaces between words).
  virtual LineReading read_line(const cv::Mat& line, std::string_view allowed) = 0;
};

/// The registered engines' names, the default first.
std::vector<std::string> ocr_engine_names();

/// Creates the engine registered under `name`.
/// @throws InputError for an unknown name; RuntimeError when the engine cannot start
///         (its language data or program missing), naming what is missing.
std::unique_ptr<OcrEngine> make_ocr_engine(std::string_view name);

}  // namespace librarian::vision

// the Tesseract backend: the LSTM engine, one text line per call

#include <omp.h>
#include <tesseract/baseapi.h>
#include <tesseract/resultiterator.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "librarian/common/error.h"
#include "ocr_backends.h"

namespace librarian::vision::detail {
namespace {

class TesseractEngine final : public OcrEngine {
 public:
  TesseractEngine() {
    // OpenMP's parallel regions off: tesseract's LSTM asks for 10 threads whatever the machine
    // has, and their spinning costs more than they bring (docs/vision.md). This is the only
    // OpenMP user in the process.
    omp_set_max_active_levels(0);
    const char* prefix = std::getenv("TESSDATA_PREFIX");
    if (api_.Init(prefix, "eng", tesseract::OEM_LSTM_ONLY) != 0) {
      throw RuntimeError(
          std::string("Tesseract cannot load its English data (eng.traineddata") +
          (prefix ? std::string(" under TESSDATA_PREFIX=") + prefix : std::string(" in its default folder")) +
          "); install the Debian package tesseract-ocr-eng");
    }
    api_.SetPageSegMode(tesseract::PSM_SINGLE_LINE);
    api_.SetVariable("user_defined_dpi", "300");
    api_.SetVariable("debug_file", "/dev/null");
    // the reader hands over binarised lines, dark text on white: the engine's second look at
    // an unsure line, inverted (light text on dark), cannot find a label's text
    api_.SetVariable("tessedit_do_invert", "0");
  }
  ~TesseractEngine() override { api_.End(); }

  std::string name() const override { return "tesseract"; }

  LineReading read_line(const cv::Mat& line, std::string_view allowed) override {
    LineReading reading;
    if (line.empty() || line.type() != CV_8UC1) return reading;
    api_.SetVariable("tessedit_char_whitelist", std::string(allowed).c_str());
    api_.SetImage(line.data, line.cols, line.rows, 1, static_cast<int>(line.step));
    if (api_.Recognize(nullptr) != 0) return reading;
    std::unique_ptr<tesseract::ResultIterator> it(api_.GetIterator());
    if (!it) return reading;
    double confidence_sum = 0.0;
    int symbols = 0;
    do {
      if (it->Empty(tesseract::RIL_SYMBOL)) continue;
      if (!reading.text.empty() && it->IsAtBeginningOf(tesseract::RIL_WORD)) {
        reading.text += ' ';
        reading.character_confidence.push_back(1.0);
        reading.character_boxes.emplace_back();
      }
      std::unique_ptr<char[]> symbol(it->GetUTF8Text(tesseract::RIL_SYMBOL));
      if (!symbol || symbol[0] == '\0') continue;
      const double confidence = it->Confidence(tesseract::RIL_SYMBOL) / 100.0;
      int left = 0, top = 0, right = 0, bottom = 0;
      const cv::Rect box = it->BoundingBox(tesseract::RIL_SYMBOL, &left, &top, &right, &bottom)
                               ? cv::Rect(left, top, right - left, bottom - top)
                               : cv::Rect();
      for (const char* c = symbol.get(); *c != '\0'; ++c) {
        reading.text += *c;
        reading.character_confidence.push_back(confidence);
        reading.character_boxes.push_back(box);
      }
      confidence_sum += confidence;
      ++symbols;
    } while (it->Next(tesseract::RIL_SYMBOL));
    reading.confidence = symbols > 0 ? confidence_sum / symbols : 0.0;
    return reading;
  }

 private:
  tesseract::TessBaseAPI api_;
};

}  // namespace

std::unique_ptr<OcrEngine> make_tesseract_engine() { return std::make_unique<TesseractEngine>(); }

}  // namespace librarian::vision::detail

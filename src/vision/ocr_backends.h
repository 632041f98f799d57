#pragma once
// the private OCR backends behind make_ocr_engine()

#include <memory>

#include "librarian/vision/ocr_engine.h"

namespace librarian::vision::detail {

std::unique_ptr<OcrEngine> make_tesseract_engine();
std::unique_ptr<OcrEngine> make_gocr_engine();

}  // namespace librarian::vision::detail

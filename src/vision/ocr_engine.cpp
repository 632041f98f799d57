#include "librarian/vision/ocr_engine.h"

#include <array>

#include "librarian/common/error.h"
#include "ocr_backends.h"

namespace librarian::vision {
namespace {

struct EngineEntry {
  std::string_view name;
  std::unique_ptr<OcrEngine> (*make)();
};

// the registry: a constant table, the default first
constexpr std::array<EngineEntry, 2> kEngines{{
    {"tesseract", &detail::make_tesseract_engine},
    {"gocr", &detail::make_gocr_engine},
}};

}  // namespace

std::vector<std::string> ocr_engine_names() {
  std::vector<std::string> names;
  for (const EngineEntry& entry : kEngines) names.emplace_back(entry.name);
  return names;
}

std::unique_ptr<OcrEngine> make_ocr_engine(std::string_view name) {
  for (const EngineEntry& entry : kEngines) {
    if (entry.name == name) return entry.make();
  }
  std::string known;
  for (const EngineEntry& entry : kEngines) known += (known.empty() ? "" : ", ") + std::string(entry.name);
  throw InputError("unknown OCR engine '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace librarian::vision

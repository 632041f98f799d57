// Speed of the vision stages on 640x240 frames of the default scene, single thread.

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include <opencv2/imgproc.hpp>

#include "librarian/app/common_options.h"
#include "librarian/app/render_command.h"
#include "librarian/evaluation/vision_evaluation.h"
#include "librarian/hal/calibration_io.h"
#include "librarian/lcc/catalog_index.h"
#include "librarian/scene/scene_description.h"
#include "librarian/vision/label_reader.h"
#include "librarian/vision/label_segmentation.h"
#include "librarian/vision/label_tracker.h"
#include "librarian/vision/plane_estimation.h"

namespace librarian {
namespace {

// the left image of `librarian render` on the default scene, rendered once
const cv::Mat& default_frame() {
  static const cv::Mat frame = [] {
    app::RenderOptions options;
    options.out = std::filesystem::temp_directory_path() / "librarian_vision_benchmark";
    return cv::imread(app::render_stereo_view(options).left.string());
  }();
  return frame;
}

void BM_SegmentLabels(benchmark::State& state) {
  cv::setNumThreads(1);
  const cv::Mat& frame = default_frame();
  std::size_t labels = 0;
  for (auto _ : state) labels = vision::segment_labels(frame).size();
  state.counters["labels"] = static_cast<double>(labels);
}
BENCHMARK(BM_SegmentLabels)->Unit(benchmark::kMillisecond);

// where the reading view's images go: eval-vision's saved views of seed 1
std::filesystem::path reading_view_folder() {
  return std::filesystem::temp_directory_path() / "librarian_vision_benchmark_views";
}

// the reading view of eval-vision (camera aligned with the books at 0.30 m), seed 1
const cv::Mat& reading_frame() {
  static const cv::Mat frame = [] {
    evaluation::VisionEvaluationOptions options;
    options.sweep_seconds = 0.0;
    options.save_views = reading_view_folder();
    evaluation::evaluate_vision(app::robot_maker(app::DriverOptions{}, ""), options);
    return cv::imread((reading_view_folder() / "seed1_aligned_left.png").string());
  }();
  return frame;
}

// the still of the same view, at the camera's full read-out, where eval-vision reads the
// labels it finds in the frame
const cv::Mat& reading_still() {
  static const cv::Mat still = [] {
    reading_frame();
    return cv::imread((reading_view_folder() / "seed1_aligned_still_left.png").string());
  }();
  return still;
}

// segmentation and tracking of a sweep: the reading view moved 1 px a frame
void BM_SegmentAndTrack(benchmark::State& state) {
  cv::setNumThreads(1);
  std::vector<cv::Mat> frames;
  for (int shift = 0; shift < 32; ++shift) {
    cv::Mat moved;
    const cv::Mat transform = (cv::Mat_<double>(2, 3) << 1, 0, -shift, 0, 1, 0);
    cv::warpAffine(reading_frame(), moved, transform, reading_frame().size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    frames.push_back(moved);
  }
  vision::LabelTracker tracker;
  std::size_t frame = 0, tracks = 0;
  for (auto _ : state) {
    const cv::Mat& image = frames[frame++ % frames.size()];
    if (frame % frames.size() == 0) tracker.reset();
    tracks = tracker.update(vision::segment_labels(image), image.size()).size();
  }
  state.counters["tracks"] = static_cast<double>(tracks);
}
BENCHMARK(BM_SegmentAndTrack)->Unit(benchmark::kMillisecond);

// the catalog the robot reads against: the call numbers of the default scene's bookcase
lcc::CatalogIndex default_catalog(std::uint64_t seed) {
  const scene::SceneDescription scene = scene::load_scene_string(scene::default_scene_yaml(), "built-in default scene");
  std::vector<std::string> numbers;
  for (const scene::GeneratedBook& book :
       scene::generate_books(*scene.library, scene.books, scene.labels, seed).books) {
    numbers.push_back(book.call_number);
  }
  return lcc::CatalogIndex(std::move(numbers));
}

// the reading view's catalog (seed 1)
const lcc::CatalogIndex& reading_catalog() {
  static const lcc::CatalogIndex catalog = default_catalog(1);
  return catalog;
}

// OCR of one label of the reading view (each iteration the next label); with the catalog, as
// the robot reads, a reading that matches an entry exactly needs no retry
void read_labels(benchmark::State& state, const char* engine_name, bool with_catalog = false, bool from_still = false) {
  cv::setNumThreads(1);
  std::vector<vision::LabelQuad> labels = vision::segment_labels(reading_frame());
  if (labels.empty() || (from_still && reading_still().empty())) {
    state.SkipWithError("no labels in the reading view, or no still of it");
    return;
  }
  const cv::Mat& image = from_still ? reading_still() : reading_frame();
  for (vision::LabelQuad& label : labels)
    label = vision::finer_quad(label, std::max(1, image.cols / reading_frame().cols));
  const auto engine = vision::make_ocr_engine(engine_name);
  vision::LabelReader reader(*engine);
  if (with_catalog) reader.set_catalog(&reading_catalog());
  std::size_t next = 0, parsed = 0, reads = 0;
  for (auto _ : state) {
    parsed += reader.read(image, labels[next++ % labels.size()]).call_number ? 1 : 0;
    ++reads;
  }
  state.counters["labels"] = static_cast<double>(labels.size());
  state.counters["parsed"] = static_cast<double>(parsed) / static_cast<double>(reads);
}

// the five reading views of eval-vision on the default scene (seeds 1..5), each with its
// bookcase's catalog: 37 labels, of which two six-line labels of thin books (one in seed 1's
// view of 7) and a few more that are read again at other heights and thresholds
struct ReadingView {
  cv::Mat frame;
  std::vector<vision::LabelQuad> labels;
  lcc::CatalogIndex catalog;
  cv::Mat still;                                ///< the same view at the full read-out
  std::vector<vision::LabelQuad> still_labels;  ///< the labels found in the frame, in the still's pixels
};
const std::vector<ReadingView>& reading_views() {
  static const std::vector<ReadingView> views = [] {
    evaluation::VisionEvaluationOptions options;
    options.first_seed = 1;
    options.last_seed = 5;
    options.sweep_seconds = 0.0;
    options.save_views = std::filesystem::temp_directory_path() / "librarian_vision_benchmark_five_views";
    evaluation::evaluate_vision(app::robot_maker(app::DriverOptions{}, ""), options);
    std::vector<ReadingView> result;
    for (std::uint64_t seed = options.first_seed; seed <= options.last_seed; ++seed) {
      cv::Mat frame =
          cv::imread((*options.save_views / ("seed" + std::to_string(seed) + "_aligned_left.png")).string());
      std::vector<vision::LabelQuad> labels = vision::segment_labels(frame);
      cv::Mat still =
          cv::imread((*options.save_views / ("seed" + std::to_string(seed) + "_aligned_still_left.png")).string());
      std::vector<vision::LabelQuad> still_labels;
      if (!frame.empty() && !still.empty()) {
        for (const vision::LabelQuad& label : labels)
          still_labels.push_back(vision::finer_quad(label, still.cols / frame.cols));
      } else {
        still = cv::Mat();  // read_five_views skips the stills' benchmarks then
      }
      result.push_back(
          {std::move(frame), std::move(labels), default_catalog(seed), std::move(still), std::move(still_labels)});
    }
    return result;
  }();
  return views;
}

// OCR of every label of the five views, each iteration all 37 (three rounds); the time
// reported is the mean per label over them (manual time: the iteration's over its labels),
// where BM_ReadLabelTesseract reads the labels of seed 1's view alone
void read_five_views(benchmark::State& state, bool with_catalog, bool from_stills = false) {
  cv::setNumThreads(1);
  const auto engine = vision::make_ocr_engine("tesseract");
  std::vector<std::pair<const ReadingView*, const vision::LabelQuad*>> labels;
  std::vector<vision::LabelReader> readers;
  for (const ReadingView& view : reading_views()) {
    readers.emplace_back(*engine);
    if (with_catalog) readers.back().set_catalog(&view.catalog);
  }
  std::vector<std::size_t> reader_of;
  for (std::size_t v = 0; v < reading_views().size(); ++v) {
    const ReadingView& view = reading_views()[v];
    if (from_stills && view.still.empty()) {
      state.SkipWithError("a reading view has no still");
      return;
    }
    for (const vision::LabelQuad& label : from_stills ? view.still_labels : view.labels) {
      labels.emplace_back(&view, &label);
      reader_of.push_back(v);
    }
  }
  if (labels.empty()) {
    state.SkipWithError("no labels in the reading views");
    return;
  }
  std::size_t parsed = 0, reads = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < labels.size(); ++i) {
      const cv::Mat& image = from_stills ? labels[i].first->still : labels[i].first->frame;
      parsed += readers[reader_of[i]].read(image, *labels[i].second).call_number ? 1 : 0;
      ++reads;
    }
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
    state.SetIterationTime(elapsed.count() / static_cast<double>(labels.size()));
  }
  state.counters["labels"] = static_cast<double>(labels.size());
  state.counters["parsed"] = static_cast<double>(parsed) / static_cast<double>(reads);
}

void BM_ReadLabelTesseract(benchmark::State& state) { read_labels(state, "tesseract"); }
void BM_ReadLabelTesseractWithCatalog(benchmark::State& state) { read_labels(state, "tesseract", true); }
void BM_ReadLabelGocr(benchmark::State& state) { read_labels(state, "gocr"); }
BENCHMARK(BM_ReadLabelTesseract)->Unit(benchmark::kMillisecond);
// the same labels read in the view's still, as eval-vision reads them
void BM_ReadLabelTesseractStill(benchmark::State& state) { read_labels(state, "tesseract", false, true); }
BENCHMARK(BM_ReadLabelTesseractStill)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadLabelTesseractWithCatalog)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadLabelGocr)->Unit(benchmark::kMillisecond)->Iterations(20);
void BM_ReadLabelTesseractFiveViews(benchmark::State& state) { read_five_views(state, false); }
void BM_ReadLabelTesseractFiveViewsWithCatalog(benchmark::State& state) { read_five_views(state, true); }
BENCHMARK(BM_ReadLabelTesseractFiveViews)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(3);
BENCHMARK(BM_ReadLabelTesseractFiveViewsWithCatalog)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(3);
// the same labels read in the views' stills, as eval-vision reads them
void BM_ReadLabelTesseractFiveStills(benchmark::State& state) { read_five_views(state, false, true); }
void BM_ReadLabelTesseractFiveStillsWithCatalog(benchmark::State& state) { read_five_views(state, true, true); }
BENCHMARK(BM_ReadLabelTesseractFiveStills)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(3);
BENCHMARK(BM_ReadLabelTesseractFiveStillsWithCatalog)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(3);

// the plane from the default render's stereo pair
void BM_EstimatePlane(benchmark::State& state) {
  cv::setNumThreads(1);
  app::RenderOptions options;
  options.out = std::filesystem::temp_directory_path() / "librarian_vision_benchmark_pair";
  const app::RenderReport report = app::render_stereo_view(options);
  const cv::Mat left = cv::imread(report.left.string()), right = cv::imread(report.right.string());
  std::ifstream in(report.calibration);
  const hal::StereoCalibration calibration =
      hal::calibration_from_json(nlohmann::json::parse(in), report.calibration.string());
  int inliers = 0;
  for (auto _ : state) inliers = vision::estimate_plane(left, right, calibration).inliers;
  state.counters["inliers"] = inliers;
}
BENCHMARK(BM_EstimatePlane)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace librarian

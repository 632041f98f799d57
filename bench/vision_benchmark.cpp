// Speed of the vision stages on 640x240 frames of the default scene, single thread.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "librarian/app/render_command.h"
#include "librarian/vision/label_segmentation.h"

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

}  // namespace
}  // namespace librarian

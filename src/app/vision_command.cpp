#include "librarian/app/vision_command.h"

#include <filesystem>
#include <iostream>
#include <memory>
#include <tuple>

#include <fmt/format.h>

#include "librarian/app/cli.h"
#include "librarian/app/common_options.h"
#include "librarian/app/plot.h"
#include "librarian/evaluation/vision_evaluation.h"
#include "librarian/vision/ocr_engine.h"

namespace librarian::app {
namespace {

// the reliability diagram: the share right of each confidence bin, against the diagonal a
// calibrated confidence lies on
void write_reliability_plot(const std::filesystem::path& png, const evaluation::VisionEvaluation& e) {
  std::vector<PlotSeries> series;
  for (const auto& [name, readings, colour] :
       {std::tuple{"as read", &e.as_read_confidence, cv::Scalar(180, 119, 31)},
        std::tuple{"with the catalog", &e.with_catalog_confidence, cv::Scalar(14, 127, 255)}}) {
    PlotSeries points{fmt::format("{} ({} readings)", name, readings->size()), {}, {}, colour, PlotStyle::points};
    for (const evaluation::ReliabilityBin& bin : evaluation::reliability_table(*readings)) {
      if (bin.readings == 0) continue;
      points.x.push_back(0.5 * (bin.low + bin.high));
      points.y.push_back(static_cast<double>(bin.right) / bin.readings);
    }
    series.push_back(points);
  }
  series.push_back(PlotSeries{"calibrated", {0.0, 1.0}, {0.0, 1.0}, cv::Scalar(120, 120, 120)});
  PlotOptions options;
  options.title = "Reliability of the readings' confidence";
  options.x_label = "confidence (bins of 0.1)";
  options.y_label = "share read fully right";
  options.y_min = 0.0;
  options.y_max = 1.0;
  write_plot(png, series, options);
}

}  // namespace

std::function<int()> add_eval_vision_command(CLI::App& app) {
  auto options = std::make_shared<evaluation::VisionEvaluationOptions>();
  auto scene = std::make_shared<SceneOptions>();
  auto driver = std::make_shared<DriverOptions>();
  auto seeds = std::make_shared<std::string>("1..1");
  auto json = std::make_shared<bool>(false);
  CLI::App* command = app.add_subcommand("eval-vision",
                                         "Render views of generated bookcases, run the vision pipeline and score it "
                                         "against the ground truth: segmentation, "
                                         "OCR, the plane estimate and alignment, and the papers' tracking sweep. "
                                         "Prints a table beside the papers' figures.");
  add_scene_options(*command, *scene, true, false, true);
  add_driver_options(*command, *driver);
  command->add_option("--seeds", *seeds, "Seeds A..B of the generated bookcases (default 1..1)");
  command->add_option("--engine", options->engine, "OCR engine")->check(CLI::IsMember(vision::ocr_engine_names()));
  command->add_option("--distance", options->working_distance,
                      "Working distance from camera to books, m (default 0.30)");
  command
      ->add_option("--misalignment", options->misalignment, "Largest arrival angle off parallel, degrees (default 6)")
      ->check(CLI::Range(0.0, 30.0));
  command
      ->add_option("--sweep-seconds", options->sweep_seconds,
                   "Length of the tracking sweep, s (default 80; 0 skips it)")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--sweep-speed", options->sweep_speed, "Speed of the sweep, m/s (default 0.01)")
      ->check(CLI::PositiveNumber);
  command->add_option("--fps", options->frame_rate, "Frames per second seen in the sweep (default 24)");
  auto single_view = std::make_shared<bool>(false);
  command->add_flag(
      "--no-closer-looks", *single_view,
      "Read every label from the aligned view only (by default, labels whose text lines are under 9.5 px high "
      "in the video frame are read again from a view as close as 0.16 m)");
  auto readout = std::make_shared<std::string>("full");
  command
      ->add_option(
          "--readout", *readout,
          "The camera read-out labels are read from: full, a still of the full read-out (the scene's "
          "camera.full_readout_factor times the video frame's pixels each way, 2 by default) taken where the video "
          "frame was, the camera held still; decimated, the video frame itself, as the papers read (default full). "
          "Labels are found in the video frame either way")
      ->check(CLI::IsMember({"full", "decimated"}));
  command->add_flag("--json", *json, "Print the figures as JSON instead of a table");
  auto plot = std::make_shared<std::string>();
  command->add_option("--plot", *plot,
                      "Write reliability.png into this folder: how often readings of each confidence were right");
  auto save = std::make_shared<std::string>();
  command->add_option("--save-views", *save,
                      "Write each seed's arrival, aligned, closer and sweep left images to this folder");
  return [options, scene, driver, seeds, json, save, single_view, readout, plot] {
    options->scene = scene->scene_file();
    options->reading_readout = *readout == "full" ? hal::Readout::full : hal::Readout::decimated;
    options->closer_looks = !*single_view;
    if (!save->empty()) options->save_views = *save;
    const SeedRange range = parse_seed_range(*seeds, "--seeds");
    options->first_seed = range.first;
    options->last_seed = range.last;
    const evaluation::VisionEvaluation evaluation =
        evaluation::evaluate_vision(robot_maker(*driver, scene->gl), *options);
    if (*json) {
      std::cout << evaluation::to_json(evaluation).dump(2) << std::endl;
    } else {
      std::cout << evaluation::format_table(evaluation, options->engine);
    }
    if (!plot->empty()) write_reliability_plot(std::filesystem::path(*plot) / "reliability.png", evaluation);
    return static_cast<int>(kSuccess);
  };
}

}  // namespace librarian::app

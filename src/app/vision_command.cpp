#include "librarian/app/vision_command.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <tuple>

#include <fmt/format.h>

#include "librarian/app/cli.h"
#include "librarian/app/common_options.h"
#include "librarian/app/plot.h"
#include "librarian/common/atomic_file.h"
#include "librarian/common/error.h"
#include "librarian/evaluation/vision_evaluation.h"
#include "librarian/vision/ocr_engine.h"
#include "librarian/vision/reading_confidence.h"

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
  auto readings = std::make_shared<std::string>();
  command->add_option("--readings", *readings,
                      "Write every scored reading to this file, a JSON object a line: its seed, mode (as_read or "
                      "with_catalog), truth, text, whether it is right, its confidence and the evidence it was "
                      "weighed from (the data the confidence is calibrated on)");
  return [options, scene, driver, seeds, json, save, single_view, readout, plot, readings] {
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
    if (!readings->empty()) {
      std::string lines;
      for (const evaluation::ScoredReading& r : evaluation.scored_readings) lines += r.to_json().dump() + "\n";
      write_file_atomically(*readings, lines);
    }
    return static_cast<int>(kSuccess);
  };
}

namespace {

// the readings of `mode` in an `eval-vision --readings` file, with their evidence
std::vector<vision::ScoredEvidence> read_scored_readings(const std::string& path, const std::string& mode) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot be read");
  std::vector<vision::ScoredEvidence> samples;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    if (text.empty()) continue;
    const std::string where = path + ":" + std::to_string(line);
    try {
      const nlohmann::json j = nlohmann::json::parse(text);
      if (j.at("mode").get<std::string>() != mode) continue;
      const evaluation::ScoredReading r = evaluation::ScoredReading::from_json(j);
      samples.push_back({r.evidence, r.right});
    } catch (const nlohmann::json::exception& e) {
      throw InputError(where + ": not a scored reading of eval-vision --readings (" + e.what() + ")");
    }
  }
  return samples;
}

std::string reliability_text(const vision::ConfidenceModel& model, const std::vector<vision::ScoredEvidence>& samples) {
  std::vector<std::pair<double, bool>> scored;
  for (const vision::ScoredEvidence& s : samples) scored.emplace_back(model.probability(s.evidence), s.right);
  std::string out = "probability  readings  right  share right\n";
  for (const evaluation::ReliabilityBin& b : evaluation::reliability_table(scored)) {
    out += fmt::format("{:.1f}-{:.1f}      {:8}  {:5}  {}\n", b.low, b.high, b.readings, b.right,
                       b.readings ? fmt::format("{:.3f}", static_cast<double>(b.right) / b.readings) : "-");
  }
  const evaluation::ConfidentReadings confident = evaluation::confident_readings(scored);
  out += fmt::format("probability >= 0.8: {} of {} right ({:.3f})\n", confident.right, confident.readings,
                     confident.readings ? static_cast<double>(confident.right) / confident.readings : 0.0);
  return out;
}

}  // namespace

std::function<int()> add_calibrate_confidence_command(CLI::App& app) {
  auto files = std::make_shared<std::vector<std::string>>();
  auto mode = std::make_shared<std::string>("as_read");
  auto ridge = std::make_shared<double>(1.0);
  auto check = std::make_shared<bool>(false);
  CLI::App* command = app.add_subcommand(
      "calibrate-confidence",
      "Fit the model of a label reading's probability of being right (the engine's confidences, the repair, the "
      "readings' agreement, the text height, the catalog's match) on the scored readings that eval-vision --readings "
      "wrote, and print its weights and its reliability table; with --check, print the built-in model's table on "
      "them instead (for held-out readings)");
  command->add_option("files", *files, "Files written by eval-vision --readings")->required()->check(CLI::ExistingFile);
  command->add_option("--mode", *mode, "The readings to weigh: as_read (no catalog) or with_catalog (default as_read)")
      ->check(CLI::IsMember({"as_read", "with_catalog"}));
  command->add_option("--ridge", *ridge, "L2 penalty on the weights but the bias (default 1)")
      ->check(CLI::NonNegativeNumber);
  command->add_flag("--check", *check, "Print the built-in model's reliability on the readings; fit nothing");
  return [files, mode, ridge, check] {
    std::vector<vision::ScoredEvidence> samples;
    for (const std::string& file : *files) {
      const std::vector<vision::ScoredEvidence> more = read_scored_readings(file, *mode);
      samples.insert(samples.end(), more.begin(), more.end());
    }
    if (samples.empty()) throw InputError("no readings of mode " + *mode + " in the files given");
    const vision::ConfidenceModel model =
        *check ? (*mode == "as_read" ? vision::as_read_confidence_model() : vision::with_catalog_confidence_model())
               : vision::fit_confidence_model(samples, *ridge);
    std::cout << fmt::format("{} readings ({}), {} model\n", samples.size(), *mode, *check ? "built-in" : "fitted");
    std::cout << "weights: {" << fmt::format("{:.6g}", fmt::join(model.weights, ", ")) << "}\n";
    std::cout << reliability_text(model, samples);
    return static_cast<int>(kSuccess);
  };
}

}  // namespace librarian::app

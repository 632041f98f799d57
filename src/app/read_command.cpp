#include "librarian/app/read_command.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <string>
#include <vector>

#include "librarian/app/cli.h"
#include "librarian/common/error.h"
#include "librarian/common/units.h"
#include "librarian/hal/calibration_io.h"
#include "librarian/lcc/call_number.h"
#include "librarian/lcc/catalog_index.h"
#include "librarian/tasks/catalog.h"
#include "librarian/vision/label_reader.h"
#include "librarian/vision/label_segmentation.h"
#include "librarian/vision/plane_estimation.h"
#include "librarian/vision/vision_pipeline.h"

namespace librarian::app {
namespace {

struct ReadOptions {
  std::string left;
  std::string right;
  std::string calibration;
  std::string still;
  std::string sequence;
  std::string engine = "tesseract";
  std::string catalog;
  double working_distance = 0.30;
  bool json = false;
};

cv::Mat load_image(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) throw InputError(path.string() + ": no such image file");
  const cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
  if (image.empty())
    throw InputError(path.string() + ": not a readable image (corrupt, or a format OpenCV cannot decode)");
  return image;
}

// the catalog of --catalog, if given
std::optional<tasks::Catalog> load_catalog(const std::string& path) {
  if (path.empty()) return std::nullopt;
  return tasks::Catalog::load_file(path);
}

nlohmann::json corners_json(const vision::LabelQuad& label) {
  nlohmann::json corners = nlohmann::json::array();
  for (const cv::Point2f& c : label.corners) corners.push_back({c.x, c.y});
  return corners;
}

nlohmann::json plane_json(const vision::PlaneEstimate& plane, const hal::StereoCalibration& calibration,
                          double distance) {
  nlohmann::json out = {{"valid", plane.valid}, {"correspondences", plane.correspondences}, {"inliers", plane.inliers}};
  if (!plane.valid) return out;
  out["frame"] = "left camera optical (x right, y down, z forward)";
  out["normal"] = {plane.normal.x(), plane.normal.y(), plane.normal.z()};
  out["distance_m"] = plane.distance;
  out["tilt_deg"] = units::degrees(plane.tilt());
  out["rms_residual_m"] = plane.rms_residual;
  Eigen::Isometry3d motion;
  try {
    motion = vision::alignment_motion(plane, calibration, distance);
  } catch (const InputError& e) {
    out["alignment"] = nullptr;
    out["note"] = e.what();  // a plane seen edge-on: found, but no motion faces it
    return out;
  }
  nlohmann::json matrix = nlohmann::json::array();
  for (int r = 0; r < 4; ++r)
    matrix.push_back({motion.matrix()(r, 0), motion.matrix()(r, 1), motion.matrix()(r, 2), motion.matrix()(r, 3)});
  out["alignment"] = {
      {"frame", calibration.end_effector_frame}, {"working_distance_m", distance}, {"ee_T_ee_aligned", matrix}};
  return out;
}

// how many times finer than `left` a still of the same view is, each way; a still that is no
// whole multiple of it, the same both ways, is an error naming its file
int still_fineness(const cv::Mat& left, const cv::Mat& still, const std::string& path) {
  const bool whole =
      still.cols % left.cols == 0 && still.rows % left.rows == 0 && still.cols / left.cols == still.rows / left.rows;
  if (!whole) {
    throw InputError(path + ": a still is " + std::to_string(still.cols) + "x" + std::to_string(still.rows) +
                     ", not a whole multiple of LEFT's " + std::to_string(left.cols) + "x" + std::to_string(left.rows) +
                     " the same both ways (a full read-out of the same view)");
  }
  return still.cols / left.cols;
}

int read_single(const ReadOptions& options) {
  if (options.right.empty() != options.calibration.empty()) {
    throw InputError("--right and --calibration go together: the plane needs both images and the calibration");
  }
  const cv::Mat left = load_image(options.left);
  std::optional<vision::PlaneEstimate> plane;
  hal::StereoCalibration calibration;
  if (!options.right.empty()) {
    const cv::Mat right = load_image(options.right);
    std::ifstream in(options.calibration);
    if (!in) throw InputError(options.calibration + ": cannot open the calibration file");
    nlohmann::json json;
    try {
      json = nlohmann::json::parse(in);
    } catch (const nlohmann::json::parse_error& e) {
      throw InputError(options.calibration + ": not JSON: " + e.what());
    }
    calibration = hal::calibration_from_json(json, options.calibration);
    plane = vision::estimate_label_plane(left, right, calibration);
  }
  const std::optional<tasks::Catalog> catalog = load_catalog(options.catalog);
  const std::unique_ptr<vision::OcrEngine> engine = vision::make_ocr_engine(options.engine);
  vision::LabelReader reader(*engine);
  if (catalog) reader.set_catalog(&catalog->index());
  // the labels are found in LEFT, and read in the still when there is one
  const cv::Mat still = options.still.empty() ? left : load_image(options.still);
  const int fineness = options.still.empty() ? 1 : still_fineness(left, still, options.still);
  const std::vector<vision::LabelQuad> labels = vision::segment_labels(left);
  nlohmann::json out = {{"image", options.left},
                        {"width", left.cols},
                        {"height", left.rows},
                        {"engine", options.engine},
                        {"labels", nlohmann::json::array()}};
  out["still"] = options.still.empty() ? nlohmann::json(nullptr) : nlohmann::json(options.still);
  int id = 1;
  for (const vision::LabelQuad& label : labels) {
    const vision::LabelReading reading = reader.read(still, vision::finer_quad(label, fineness));
    out["labels"].push_back(
        {{"id", id++},
         {"corners", corners_json(label)},
         {"text", reading.text()},
         {"as_read", reading.as_read()},
         {"catalog_entry", reading.catalog_entry ? nlohmann::json(*reading.catalog_entry) : nlohmann::json(nullptr)},
         {"parsed", reading.call_number.has_value()},
         {"confidence", reading.confidence},
         {"lines", reading.lines}});
  }
  out["plane"] = plane ? plane_json(*plane, calibration, options.working_distance) : nlohmann::json(nullptr);
  if (options.json) {
    std::cout << out.dump(2) << std::endl;
    return kSuccess;
  }
  std::cout << labels.size() << " labels in " << options.left << "\n";
  for (const auto& label : out["labels"]) {
    std::printf("  %2d  at (%5.1f, %5.1f)  %-32s  confidence %.2f\n", label["id"].get<int>(),
                label["corners"][0][0].get<double>(), label["corners"][0][1].get<double>(),
                label["text"].get<std::string>().c_str(), label["confidence"].get<double>());
  }
  if (plane) {
    if (plane->valid) {
      std::printf("plane: normal (%.3f, %.3f, %.3f), %.3f m away, %.2f deg off parallel, %d of %d matches on it\n",
                  plane->normal.x(), plane->normal.y(), plane->normal.z(), plane->distance,
                  units::degrees(plane->tilt()), plane->inliers, plane->correspondences);
    } else {
      std::printf("plane: not found (%d matches, %d on a plane)\n", plane->correspondences, plane->inliers);
    }
  }
  std::cout.flush();
  return kSuccess;
}

int read_sequence(const ReadOptions& options) {
  const std::filesystem::path folder(options.sequence);
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error))
    throw InputError(options.sequence + ": --sequence must name a folder of images");
  std::vector<std::filesystem::path> frames;
  std::filesystem::directory_iterator entries(folder, error);
  if (error) throw InputError(options.sequence + ": cannot list the folder (" + error.message() + ")");
  for (const auto& entry : entries) {
    std::string extension = entry.path().extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (entry.is_regular_file(error) && (extension == ".png" || extension == ".jpg" || extension == ".jpeg" ||
                                         extension == ".bmp" || extension == ".pgm" || extension == ".ppm")) {
      frames.push_back(entry.path());
    }
  }
  if (frames.empty()) throw InputError(options.sequence + ": no images (.png, .jpg, .bmp, .pgm, .ppm) in the folder");
  std::sort(frames.begin(), frames.end());
  const std::optional<tasks::Catalog> catalog = load_catalog(options.catalog);
  const std::unique_ptr<vision::OcrEngine> engine = vision::make_ocr_engine(options.engine);
  vision::VisionPipeline pipeline(*engine);
  if (catalog) pipeline.set_catalog(&catalog->index());
  cv::Size size;
  for (const std::filesystem::path& frame : frames) {
    const cv::Mat image = load_image(frame);
    if (!size.empty() && image.size() != size)
      throw InputError(frame.string() + ": its size differs from the first frame's");
    size = image.size();
    pipeline.process(image);
  }
  nlohmann::json tracks = nlohmann::json::array();
  for (const auto& [id, label] : pipeline.history()) {
    nlohmann::json track = {{"id", id},
                            {"frames_seen", label.track.frames_seen},
                            {"corners", corners_json(label.track.label)},
                            {"read_attempts", label.read_attempts},
                            {"graspable", label.graspable}};
    track["text"] = label.reading ? nlohmann::json(label.reading->text()) : nlohmann::json(nullptr);
    track["as_read"] = label.reading ? nlohmann::json(label.reading->as_read()) : nlohmann::json(nullptr);
    track["catalog_entry"] = label.reading && label.reading->catalog_entry
                                 ? nlohmann::json(*label.reading->catalog_entry)
                                 : nlohmann::json(nullptr);
    track["confidence"] = label.reading ? label.reading->confidence : 0.0;
    tracks.push_back(track);
  }
  const nlohmann::json out = {
      {"sequence", options.sequence}, {"frames", frames.size()}, {"engine", options.engine}, {"tracks", tracks}};
  if (options.json) {
    std::cout << out.dump(2) << std::endl;
    return kSuccess;
  }
  std::cout << frames.size() << " frames, " << tracks.size() << " tracks\n";
  for (const auto& track : tracks) {
    std::printf("  track %3d  seen in %4d frames  %-32s  confidence %.2f\n", track["id"].get<int>(),
                track["frames_seen"].get<int>(),
                track["text"].is_null() ? "(not read)" : track["text"].get<std::string>().c_str(),
                track["confidence"].get<double>());
  }
  std::cout.flush();
  return kSuccess;
}

}  // namespace

std::function<int()> add_read_command(CLI::App& app) {
  auto options = std::make_shared<ReadOptions>();
  CLI::App* command = app.add_subcommand(
      "read",
      "Find and read the book labels of an image (and, given the right image and the calibration, estimate the book "
      "plane "
      "and the motion that aligns the camera with it), or track labels over an image sequence (--sequence).");
  command->add_option("LEFT", options->left, "Image to read (the left camera's, for a pair)");
  command->add_option("--right", options->right, "The right camera's image, for the plane estimate");
  command->add_option("--calibration", options->calibration,
                      "calibration.json of the pair (as `librarian render` writes it)");
  command->add_option("--still", options->still,
                      "A full read-out of LEFT's view (a whole multiple of its size, as `render --still` writes): "
                      "labels are found in LEFT and read in the still. Corners stay in LEFT's pixels");
  command->add_option("--sequence", options->sequence, "Folder of frames, read in name order, to track labels over");
  command->add_option("--engine", options->engine, "OCR engine (default tesseract)")
      ->check(CLI::IsMember(vision::ocr_engine_names()));
  command->add_option(
      "--catalog", options->catalog,
      "Text file of the library's call numbers, one a line ('#' comments): each label is read against "
      "it, as the robot reads, and its text is the entry it clearly matches (JSON: as_read, catalog_entry)");
  command
      ->add_option("--distance", options->working_distance,
                   "Working distance for the alignment motion, m (default 0.30)")
      ->check(CLI::PositiveNumber);
  command->add_flag(
      "--json", options->json,
      "Print JSON: labels with id, corners (A, B, C, D; pixels, x right, y down), text, as_read, catalog_entry, "
      "confidence; and the plane");
  return [options] {
    if (options->sequence.empty() == options->left.empty()) {
      throw InputError("read: give one image (LEFT) or --sequence DIR, not both or neither");
    }
    if (!options->sequence.empty() && (!options->right.empty() || !options->calibration.empty())) {
      throw InputError("read: --right and --calibration are for one stereo pair, not for --sequence");
    }
    if (!options->sequence.empty() && !options->still.empty())
      throw InputError("read: --still is for one image, not for --sequence");
    return options->sequence.empty() ? read_single(*options) : read_sequence(*options);
  };
}

}  // namespace librarian::app

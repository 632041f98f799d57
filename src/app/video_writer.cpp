#include "librarian/app/video_writer.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "librarian/common/error.h"

namespace librarian::app {
namespace {

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

std::string describe(cv::Size size) { return std::to_string(size.width) + "x" + std::to_string(size.height); }

// opens `writer` on `file` with the first codec of `codecs` (fourcc, name) that ffmpeg has; the
// name of the one taken, or empty when none opens (`reason`: OpenCV's message, if any)
std::string open_first(cv::VideoWriter& writer, const std::filesystem::path& file,
                       const std::vector<std::pair<int, std::string>>& codecs, double fps, cv::Size size,
                       std::string& reason) {
  for (const auto& [fourcc, name] : codecs) {
    try {
      if (writer.open(file.string(), cv::CAP_FFMPEG, fourcc, fps, size, true) && writer.isOpened()) return name;
    } catch (const cv::Exception& failure) {
      reason = std::string(": ") + failure.what();
    }
  }
  return "";
}

}  // namespace

bool is_video_file(const std::filesystem::path& path) {
  const std::string extension = lower(path.extension().string());
  return extension == ".mp4" || extension == ".avi";
}

VideoFile::VideoFile(std::filesystem::path path, double fps, cv::Size size) : path_(std::move(path)), size_(size) {
  const std::string extension = lower(path_.extension().string());
  std::vector<std::pair<int, std::string>> codecs;
  if (extension == ".mp4") {
    // H.264 plays everywhere; MPEG-4 part 2 is in every ffmpeg, for one built without an H.264 encoder
    codecs = {{cv::VideoWriter::fourcc('a', 'v', 'c', '1'), "h264"},
              {cv::VideoWriter::fourcc('m', 'p', '4', 'v'), "mpeg4"}};
  } else if (extension == ".avi") {
    codecs = {{cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), "mjpeg"}};
  } else {
    throw InputError(path_.string() + ": a video must end in .mp4 or .avi");
  }
  if (!(fps > 0.0) || !std::isfinite(fps))
    throw InputError(path_.string() + ": fps " + std::to_string(fps) + " must be > 0");
  if (size.width <= 0 || size.height <= 0)
    throw InputError(path_.string() + ": frame size " + describe(size) + " is empty");
  if (path_.filename().empty()) throw InputError(path_.string() + ": names a folder, not a video file");

  const std::filesystem::path folder = path_.has_parent_path() ? path_.parent_path() : std::filesystem::path(".");
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) throw InputError(folder.string() + ": cannot create the video's folder: " + error.message());
  // ffmpeg picks the container from the extension, so the temporary name keeps it
  // (appended piecewise: GCC 12's -Wrestrict misfires on "." + string + ...)
  std::string partial_name = ".";
  partial_name += path_.filename().string();
  partial_name += ".partial";
  partial_name += path_.extension().string();
  partial_ = folder / partial_name;
  {
    // ffmpeg says only "could not open": find out first, with a plain file, whether the folder takes one
    std::ofstream probe(partial_, std::ios::binary | std::ios::trunc);
    if (!probe) throw InputError(partial_.string() + ": cannot write a video here");
  }
  writer_ = std::make_unique<cv::VideoWriter>();
  std::string reason;
  codec_ = open_first(*writer_, partial_, codecs, fps, size_, reason);
  if (codec_.empty()) {
    abandon();
    throw InputError(path_.string() + ": OpenCV's ffmpeg backend cannot open the video (" + extension.substr(1) + ")" +
                     reason);
  }
}

VideoFile::VideoFile(VideoFile&& other) noexcept = default;

VideoFile::~VideoFile() { abandon(); }

void VideoFile::abandon() noexcept {
  if (!writer_) return;
  try {
    writer_->release();
  } catch (...) {
    // the file goes anyway
  }
  writer_.reset();
  std::error_code ignored;
  std::filesystem::remove(partial_, ignored);
}

void VideoFile::add(const cv::Mat& frame) {
  if (!writer_) throw RuntimeError(path_.string() + ": frame added after the video was finished");
  if (frame.size() != size_) {
    throw InputError(path_.string() + ": frame " + std::to_string(frames_) + " is " + describe(frame.size()) +
                     ", the video is " + describe(size_));
  }
  if (frame.type() == CV_8UC3) {
    writer_->write(frame);
  } else if (frame.type() == CV_8UC1) {
    cv::Mat colour;
    cv::cvtColor(frame, colour, cv::COLOR_GRAY2BGR);
    writer_->write(colour);
  } else {
    throw InputError(path_.string() + ": frame " + std::to_string(frames_) + " has " +
                     std::to_string(frame.channels()) + " channels of depth " + std::to_string(frame.depth()) +
                     "; a video takes 8-bit BGR or grey");
  }
  ++frames_;
}

void VideoFile::finish() {
  if (!writer_) throw RuntimeError(path_.string() + ": the video was already finished");
  if (frames_ == 0) {
    abandon();
    throw RuntimeError(path_.string() + ": no frames were added; nothing written");
  }
  writer_->release();
  writer_.reset();
  std::error_code error;
  const auto bytes = std::filesystem::file_size(partial_, error);
  if (error || bytes == 0) {
    std::filesystem::remove(partial_, error);
    throw RuntimeError(path_.string() + ": ffmpeg wrote no video");
  }
  std::filesystem::rename(partial_, path_, error);
  if (error) {
    const std::string reason = error.message();
    std::filesystem::remove(partial_, error);
    throw RuntimeError(path_.string() + ": cannot move the finished video into place: " + reason);
  }
}

}  // namespace librarian::app

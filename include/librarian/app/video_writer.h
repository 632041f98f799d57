#pragma once
/// @file
/// Video of an episode: BGR frames to an MP4 or AVI file that appears only when complete.

#include <filesystem>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace cv {
class VideoWriter;
}

namespace librarian::app {

/// Writes BGR frames of one size to an MP4 (or AVI) file through OpenCV's ffmpeg backend; the
/// file appears, complete, only at finish(). Frames go to a temporary file beside it
/// (`.NAME.partial.EXT`, keeping the extension from which ffmpeg picks the container), so an
/// existing file is never corrupted by a failed run. MP4 is H.264 where the system's ffmpeg
/// has an encoder for it (Debian's has libx264), MPEG-4 part 2 otherwise; AVI is Motion JPEG.
/// Whether `path` names a file VideoFile writes: one ending in .mp4 or .avi, any case.
bool is_video_file(const std::filesystem::path& path);

class VideoFile {
 public:
  /// Opens the temporary file; creates missing parent folders.
  /// @throws InputError for an extension other than .mp4 or .avi (any case), fps <= 0, an empty
  /// size, or a folder where the file cannot be written.
  VideoFile(std::filesystem::path path, double fps, cv::Size size);
  /// Removes an unfinished file: a video is never left half-written.
  ~VideoFile();
  VideoFile(const VideoFile&) = delete;
  VideoFile& operator=(const VideoFile&) = delete;
  VideoFile(VideoFile&& other) noexcept;
  VideoFile& operator=(VideoFile&&) = delete;

  /// Appends one frame: 8-bit BGR, or 8-bit grey (converted), of the size given at construction.
  /// @throws InputError on a wrong size or type, RuntimeError after finish().
  void add(const cv::Mat& frame);
  /// Closes the video and moves it into place, replacing any file there.
  /// @throws RuntimeError naming the file when no frame was added or it cannot be moved; the
  /// temporary file is removed then.
  void finish();

  /// Frames added so far.
  int frames() const { return frames_; }
  /// The codec the file is written with: "h264", "mpeg4" or "mjpeg".
  const std::string& codec() const { return codec_; }
  /// Where the video goes.
  const std::filesystem::path& path() const { return path_; }
  /// The temporary file frames go to until finish().
  const std::filesystem::path& partial_path() const { return partial_; }

 private:
  void abandon() noexcept;

  std::filesystem::path path_;
  std::filesystem::path partial_;
  cv::Size size_;
  std::unique_ptr<cv::VideoWriter> writer_;  ///< null once finished, abandoned or moved from
  int frames_ = 0;
  std::string codec_;
};

}  // namespace librarian::app

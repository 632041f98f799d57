#pragma once
/// @file
/// Label art: call-number labels printed with FreeType fonts from Debian's font packages,
/// packed into atlas pages (MuJoCo 2.2.2 renders at most 100 textures, a bookcase holds
/// hundreds of labels).

#include <array>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "librarian/scene/label_style.h"

namespace librarian::scene {

/// Finds a font file by name in the system's font folders (/usr/share/fonts).
/// @throws InputError naming the font and the packages that provide the defaults.
std::filesystem::path find_font(const std::string& name);

/// Prints labels: white (or aged) paper, black text in centred lines, as large as the
/// label allows. Keeps each font it loads.
class LabelPrinter {
 public:
  LabelPrinter();
  ~LabelPrinter();
  LabelPrinter(const LabelPrinter&) = delete;
  LabelPrinter& operator=(const LabelPrinter&) = delete;

  /// A BGR image of `width` x `height` pixels. `brightness` scales the paper (1 is white).
  /// A label too narrow for its lines stacks them further, as label printers do on thin
  /// spines: each cutter and extra on a line of its own, then the class decimal under the
  /// class number, whichever layout prints the largest text.
  cv::Mat print(const std::vector<std::string>& lines, const std::string& font, int width, int height,
                double brightness);
  /// The same in `style`: its font, text size, alignment, paper and ink, then the wear (the
  /// print askew and off-centre, a frame, faded ink, smudges). `lines` are printed as given:
  /// lay_out() splits a call number by the style's layout. The default style prints what the
  /// overload above does, byte for byte.
  cv::Mat print(const std::vector<std::string>& lines, const LabelStyle& style, int width, int height,
                double brightness);
  /// The font size, in pixels, that print() gives the text of `lines` on a `width` x
  /// `height` label (the layout it chooses).
  int text_size(const std::vector<std::string>& lines, const std::string& font, int width, int height);
  int text_size(const std::vector<std::string>& lines, const LabelStyle& style, int width, int height);

 private:
  struct Fonts;
  std::unique_ptr<Fonts> fonts_;
};

/// Where one image went in an atlas: its page and texture coordinates (u right, v down,
/// 0-1 over the page, OpenGL's convention of v = 0 at the image's first row).
struct AtlasPlacement {
  int page = 0;
  std::array<double, 4> uv{};  ///< u0, v0 (top-left), u1, v1 (bottom-right)
};

/// Packs images into square pages, row by row.
class Atlas {
 public:
  explicit Atlas(int page_size = 2048, int padding = 2);
  /// @throws InputError when the image is larger than a page.
  AtlasPlacement add(const cv::Mat& image);
  const std::vector<cv::Mat>& pages() const { return pages_; }
  int page_size() const { return page_size_; }
  int padding() const { return padding_; }  ///< pixels kept free right of and below each image

 private:
  int page_size_;
  int padding_;
  std::vector<cv::Mat> pages_;
  int x_ = 0, y_ = 0, row_height_ = 0;
};

}  // namespace librarian::scene

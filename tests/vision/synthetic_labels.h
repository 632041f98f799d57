#pragma once
// synthetic shelf images for the vision tests: printed labels on dark spines, at known places

#include <array>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "librarian/lcc/call_number.h"
#include "librarian/scene/label_art.h"
#include "librarian/vision/label_segmentation.h"

namespace librarian::vision::testing {

struct PlacedLabel {
  std::string call_number;
  cv::Point2f centre;
  cv::Size size{80, 110};
  double angle_degrees = 0.0;  ///< counter-clockwise on screen
};

/// The label's true corners, A, B, C, D.
inline LabelQuad true_quad(const PlacedLabel& label) {
  const cv::RotatedRect r(label.centre,
                          cv::Size2f(static_cast<float>(label.size.width), static_cast<float>(label.size.height)),
                          static_cast<float>(-label.angle_degrees));
  cv::Point2f p[4];
  r.points(p);
  return LabelQuad{order_corners({p[0], p[1], p[2], p[3]}), r.size.area(), 0};
}

/// A 640x240 BGR shelf of coloured spines with the labels printed on it (moved by `shift`).
inline cv::Mat shelf_with_labels(scene::LabelPrinter& printer, const std::vector<PlacedLabel>& labels,
                                 cv::Point2f shift = {0.0F, 0.0F}, const std::string& font = "DejaVuSans-Bold.ttf",
                                 scene::LabelLayout layout = scene::LabelLayout::standard) {
  cv::Mat image(240, 640, CV_8UC3);
  for (int x = 0; x < image.cols; ++x) {
    const int shade = static_cast<int>(std::lround((x + shift.x) / 70.0));
    image.col(x).setTo(cv::Scalar(40 + 30 * (shade % 3), 60 + 25 * ((shade + 1) % 3), 90 - 20 * (shade % 2)));
  }
  for (const PlacedLabel& label : labels) {
    const cv::Mat art = printer.print(scene::lay_out(lcc::parse_or_throw(label.call_number).label_lines(), layout),
                                      font, label.size.width, label.size.height, 1.0);
    const cv::Point2f centre = label.centre + shift;
    cv::Mat transform =
        cv::getRotationMatrix2D(cv::Point2f(art.cols / 2.0F, art.rows / 2.0F), label.angle_degrees, 1.0);
    transform.at<double>(0, 2) += centre.x - art.cols / 2.0;
    transform.at<double>(1, 2) += centre.y - art.rows / 2.0;
    cv::Mat warped, mask;
    cv::warpAffine(art, warped, transform, image.size(), cv::INTER_LINEAR);
    cv::warpAffine(cv::Mat(art.size(), CV_8U, cv::Scalar(255)), mask, transform, image.size(), cv::INTER_NEAREST);
    warped.copyTo(image, mask);
  }
  return image;
}

}  // namespace librarian::vision::testing

// SPDX-License-Identifier: Apache-2.0
#include <sstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "mpar/projection_planar/content.hpp"

namespace mpar::projection_planar {

void PatternSpec::validate(const std::string& source) const {
  std::vector<std::string> errors;
  if (type != "checkerboard" && type != "grid" && type != "label") {
    errors.push_back("type: '" + type + "' is not checkerboard, grid or label");
  }
  if (width_px < 2 || width_px > 8192) errors.push_back("width_px: must be in [2, 8192]");
  if (height_px < 2 || height_px > 8192) errors.push_back("height_px: must be in [2, 8192]");
  if ((type == "checkerboard" || type == "grid") && (cell_px < 2 || cell_px > std::max(width_px, height_px))) {
    errors.push_back("cell_px: must be in [2, max(width_px, height_px)]");
  }
  if (line_px < 1 || line_px > 100) errors.push_back("line_px: must be in [1, 100]");
  if (type == "label" && text.empty()) errors.push_back("text: required for a label");
  for (int i = 0; i < 3; ++i) {
    if (color_bgr[i] < 0 || color_bgr[i] > 255) errors.push_back("color_bgr: components must be in [0, 255]");
    if (background_bgr[i] < 0 || background_bgr[i] > 255) {
      errors.push_back("background_bgr: components must be in [0, 255]");
    }
  }
  if (errors.empty()) return;
  std::ostringstream out;
  out << source << ": ";
  for (std::size_t i = 0; i < errors.size(); ++i) out << (i ? "; " : "") << errors[i];
  throw std::invalid_argument(out.str());
}

cv::Mat render_pattern(const PatternSpec& spec) {
  spec.validate();
  cv::Mat image(spec.height_px, spec.width_px, CV_8UC3, spec.background_bgr);
  if (spec.type == "checkerboard") {
    for (int y = 0; y < spec.height_px; y += spec.cell_px) {
      for (int x = 0; x < spec.width_px; x += spec.cell_px) {
        if (((x / spec.cell_px) + (y / spec.cell_px)) % 2 == 0) {
          cv::rectangle(image, cv::Rect(x, y, spec.cell_px, spec.cell_px), spec.color_bgr, cv::FILLED);
        }
      }
    }
  } else if (spec.type == "grid") {
    for (int x = 0; x <= spec.width_px; x += spec.cell_px) {
      cv::rectangle(image, cv::Rect(std::min(x, spec.width_px - spec.line_px), 0, spec.line_px, spec.height_px),
                    spec.color_bgr, cv::FILLED);
    }
    for (int y = 0; y <= spec.height_px; y += spec.cell_px) {
      cv::rectangle(image, cv::Rect(0, std::min(y, spec.height_px - spec.line_px), spec.width_px, spec.line_px),
                    spec.color_bgr, cv::FILLED);
    }
  } else {
    cv::rectangle(image, cv::Rect(0, 0, spec.width_px, spec.height_px), spec.color_bgr, 2 * spec.line_px);
    int baseline = 0;
    const double scale = 1.0;
    const int thickness = std::max(1, spec.line_px);
    const cv::Size size = cv::getTextSize(spec.text, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline);
    // Fit the text into 80 % of the image.
    const double fit = std::min(0.8 * spec.width_px / size.width, 0.6 * spec.height_px / (size.height + baseline));
    const cv::Size fitted = cv::getTextSize(spec.text, cv::FONT_HERSHEY_SIMPLEX, fit, thickness, &baseline);
    cv::putText(image, spec.text, cv::Point((spec.width_px - fitted.width) / 2, (spec.height_px + fitted.height) / 2),
                cv::FONT_HERSHEY_SIMPLEX, fit, spec.color_bgr, thickness, cv::LINE_AA);
  }
  return image;
}

}  // namespace mpar::projection_planar

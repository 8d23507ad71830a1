// SPDX-License-Identifier: Apache-2.0
#include "mpar/apriltag_detector/detector.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "family.hpp"
#include "mpar/apriltag_detector/adaptive_decimation.hpp"

namespace mpar::apriltag {

struct Detector::Impl {
  detail::FamilyPtr family;
  apriltag_detector_t* detector = nullptr;
  cv::Mat gray;                                // reused conversion buffer
  std::unique_ptr<DecimationChooser> chooser;  // only with adaptive_decimation
  int frames_since_full = 0;                   // windowed frames since the whole frame was searched

  // The detector references the family: it goes first (the body runs before members die).
  ~Impl() {
    if (detector != nullptr) apriltag_detector_destroy(detector);
  }
};

Detector::Detector(DetectorSettings settings) : settings_(std::move(settings)), impl_(new Impl) {
  settings_.validate();
  impl_->family = detail::create_family(settings_.family);
  if (!impl_->family) throw std::invalid_argument("family: cannot create '" + settings_.family + "'");
  impl_->detector = apriltag_detector_create();
  if (impl_->detector == nullptr) throw std::runtime_error("apriltag_detector_create failed");
  apriltag_detector_add_family_bits(impl_->detector, impl_->family.get(), settings_.max_hamming);
  impl_->detector->quad_decimate = static_cast<float>(settings_.quad_decimate);
  impl_->detector->nthreads = settings_.nthreads;
  impl_->detector->debug = false;
  apply_live_settings();
  if (settings_.adaptive_decimation) {
    AdaptiveDecimationSettings a;
    a.min_decimate = settings_.quad_decimate;
    a.max_decimate = settings_.quad_decimate_max;
    a.min_tag_edge_px = settings_.adaptive_min_tag_edge_px;
    a.window_frames = settings_.adaptive_window_frames;
    a.full_search_every_frames = settings_.adaptive_full_search_every;
    impl_->chooser = std::make_unique<DecimationChooser>(a);
  }
}

Detector::~Detector() = default;

void Detector::apply_live_settings() {
  // libapriltag reads these on every detect call.
  impl_->detector->quad_sigma = static_cast<float>(settings_.quad_sigma_px);
  impl_->detector->refine_edges = settings_.refine_edges;
  impl_->detector->decode_sharpening = settings_.decode_sharpening;
  impl_->detector->qtp.min_white_black_diff = settings_.min_white_black_diff;
}

void Detector::update_live_settings(const DetectorSettings& settings) {
  settings.validate("apriltag detector settings");
  std::string fixed;
  for (const auto& f : detector_parameters()) {
    if (f.change == params::Change::live) continue;
    if (f.get(settings) != f.get(settings_)) fixed += (fixed.empty() ? "" : ", ") + f.name;
  }
  if (!fixed.empty()) throw std::invalid_argument("apriltag detector: " + fixed + " can only be set at construction");
  settings_ = settings;
  apply_live_settings();
}

namespace {

std::string check_input(const cv::Mat& image, const std::string& encoding) {
  if (image.empty()) return "empty image";
  if (image.depth() != CV_8U) return "image depth is not 8-bit";
  if (encoding == "mono8") {
    if (image.channels() != 1) return "encoding mono8 but image has " + std::to_string(image.channels()) + " channels";
    return {};
  }
  if (encoding == "bgr8" || encoding == "rgb8") {
    if (image.channels() != 3)
      return "encoding " + encoding + " but image has " + std::to_string(image.channels()) + " channels";
    return {};
  }
  return "unsupported encoding '" + encoding + "' (expected mono8, bgr8 or rgb8)";
}

}  // namespace

const char* to_string(DetectMode mode) {
  switch (mode) {
    case DetectMode::full: return "full";
    case DetectMode::windowed: return "windowed";
    case DetectMode::fallback: return "fallback";
  }
  return "?";
}

const char* to_string(WindowFallback reason) {
  switch (reason) {
    case WindowFallback::none: return "none";
    case WindowFallback::tag_missing: return "tag_missing";
    case WindowFallback::window_area: return "window_area";
  }
  return "?";
}

namespace {

// libapriltag thresholds the (decimated) image in 4 px tiles, each pixel against the min/max of
// the 3x3 tiles around its own: a crop whose origin is a multiple of the tile in full-image
// pixels sees the same decimated pixels and tiles as the full frame, and 3 tiles of padding keep
// the crop's edge out of every threshold near the tag. 1.5 decimates 3x3 blocks to 2x2: 6 px.
int tile_px(double quad_decimate) { return std::max(4, static_cast<int>(std::lround(4.0 * quad_decimate))); }

int floor_to(double v, int step) { return static_cast<int>(std::floor(v / step)) * step; }
int ceil_to(double v, int step) { return static_cast<int>(std::ceil(v / step)) * step; }

bool inside_image(const std::array<cv::Point2d, 4>& quad, cv::Size size) {
  for (const auto& p : quad) {
    if (!(p.x >= 0.0 && p.y >= 0.0 && p.x <= size.width - 1.0 && p.y <= size.height - 1.0)) return false;
  }
  return true;
}

}  // namespace

std::vector<cv::Rect> plan_windows(const std::vector<PredictedTag>& predicted, cv::Size image_size,
                                   const WindowSettings& settings, double quad_decimate) {
  const int tile = tile_px(quad_decimate);
  const cv::Rect image(0, 0, image_size.width, image_size.height);
  std::vector<cv::Rect> rects;
  for (const auto& p : predicted) {
    double x0 = p.corners_px[0].x, x1 = x0, y0 = p.corners_px[0].y, y1 = y0, edge = 0.0;
    bool finite = std::isfinite(p.extra_margin_px);
    for (int k = 0; k < 4; ++k) {
      const cv::Point2d& c = p.corners_px[k];
      finite = finite && std::isfinite(c.x) && std::isfinite(c.y);
      x0 = std::min(x0, c.x), x1 = std::max(x1, c.x), y0 = std::min(y0, c.y), y1 = std::max(y1, c.y);
      edge = std::max(edge, cv::norm(p.corners_px[(k + 1) % 4] - c));
    }
    // A predicted quad far outside any int range would overflow the rounding below.
    const double limit = 4.0 * std::max(image_size.width, image_size.height);
    if (!finite || x1 < -limit || y1 < -limit || x0 > limit || y0 > limit || edge > limit) continue;
    const double pad = std::max(settings.margin_px + settings.margin_fraction * edge + p.extra_margin_px, 3.0 * tile);
    const int l = floor_to(x0 - pad, tile), t = floor_to(y0 - pad, tile);
    const int r = ceil_to(x1 + pad + 1.0, tile), b = ceil_to(y1 + pad + 1.0, tile);
    const cv::Rect w = cv::Rect(cv::Point(l, t), cv::Point(r, b)) & image;
    if (w.area() > 0) rects.push_back(w);
  }
  // Overlapping windows become their bounding box (still on the tile grid, or the image's edge),
  // until none overlap: a tag is searched in one crop only.
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i < rects.size() && !merged; ++i) {
      for (std::size_t j = i + 1; j < rects.size(); ++j) {
        if ((rects[i] & rects[j]).area() > 0) {
          rects[i] |= rects[j];
          rects.erase(rects.begin() + static_cast<std::ptrdiff_t>(j));
          merged = true;
          break;
        }
      }
    }
  }
  return rects;
}

bool Detector::run(const cv::Mat& gray, cv::Point origin_px, std::vector<Detection>& out) {
  image_u8_t view{gray.cols, gray.rows, static_cast<int32_t>(gray.step[0]), const_cast<uint8_t*>(gray.ptr<uint8_t>(0))};
  zarray_t* found = apriltag_detector_detect(impl_->detector, &view);
  if (found == nullptr) return false;
  // libapriltag's crop pixel (u, v) is the image's (u + x, v + y): a translation, applied with
  // the pixel-convention offset to the corners and left-multiplied onto the homography.
  const double off_x = kApriltagToOpenCvOffsetPx + origin_px.x, off_y = kApriltagToOpenCvOffsetPx + origin_px.y;
  const cv::Matx33d shift(1, 0, off_x, 0, 1, off_y, 0, 0, 1);
  for (int i = 0; i < zarray_size(found); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(found, i, &det);
    if (det->hamming > settings_.max_hamming || det->decision_margin < settings_.min_decision_margin) {
      continue;
    }
    Detection d;
    d.family = det->family->name;
    d.id = det->id;
    d.hamming = det->hamming;
    d.decision_margin = det->decision_margin;
    d.centre_px = {det->c[0] + off_x, det->c[1] + off_y};
    for (int k = 0; k < 4; ++k) d.corners_px[k] = {det->p[k][0] + off_x, det->p[k][1] + off_y};
    cv::Matx33d h;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) h(r, c) = MATD_EL(det->H, r, c);
    d.homography = shift * h;
    out.push_back(std::move(d));
  }
  apriltag_detections_destroy(found);
  return true;
}

DetectResult Detector::detect(const cv::Mat& image, const std::string& encoding,
                              const std::vector<PredictedTag>& predicted) {
  DetectResult result;
  if (std::string bad = check_input(image, encoding); !bad.empty()) {
    result.outcome = Outcome::failure(Code::invalid_input, std::move(bad));
    return result;
  }
  result.quad_decimate = impl_->chooser ? impl_->chooser->next() : settings_.quad_decimate;
  // libapriltag reads quad_decimate on every call, so it may change between frames.
  impl_->detector->quad_decimate = static_cast<float>(result.quad_decimate);
  // libapriltag 3.3 blurs the quad-search image in place; without decimation that image is the
  // caller's (a received message, maybe shared with other subscribers): blur a copy instead.
  // Its kernel is int(4 sigma) rounded up to odd, so sigma < 0.5 does not blur.
  const bool blurs_input = result.quad_decimate <= 1.0 && settings_.quad_sigma_px >= 0.5;
  // The grey image (or crop of it) libapriltag may read or blur.
  const auto grey = [&](const cv::Rect& r) -> cv::Mat {
    const cv::Mat part = image(r);
    if (encoding == "bgr8") {
      cv::cvtColor(part, impl_->gray, cv::COLOR_BGR2GRAY);
    } else if (encoding == "rgb8") {
      cv::cvtColor(part, impl_->gray, cv::COLOR_RGB2GRAY);
    } else if (blurs_input) {
      part.copyTo(impl_->gray);
    } else {
      return part;
    }
    return impl_->gray;
  };
  const cv::Rect whole(0, 0, image.cols, image.rows);
  const WindowSettings& ws = settings_.window;
  const bool scheduled_full = ws.full_frame_every_n > 0 && impl_->frames_since_full + 1 >= ws.full_frame_every_n;
  bool search_whole = !ws.enabled || predicted.empty() || scheduled_full;
  if (!search_whole) {
    result.windows = plan_windows(predicted, image.size(), ws, result.quad_decimate);
    double area = 0.0;
    for (const auto& w : result.windows) area += static_cast<double>(w.area());
    if (area > ws.max_window_fraction * static_cast<double>(whole.area())) {
      result.mode = DetectMode::fallback;
      result.fallback = WindowFallback::window_area;
      search_whole = true;
    } else {
      result.mode = DetectMode::windowed;
      for (const auto& w : result.windows) {
        if (!run(grey(w), w.tl(), result.detections)) {
          result.outcome = Outcome::failure(Code::internal_error, "apriltag_detector_detect failed");
          result.detections.clear();
          return result;
        }
      }
      for (const auto& p : predicted) {
        if (!inside_image(p.corners_px, image.size())) continue;  // may have left the view
        const bool found = std::any_of(result.detections.begin(), result.detections.end(),
                                       [&](const Detection& d) { return d.id == p.id; });
        if (!found) {
          result.mode = DetectMode::fallback;
          result.fallback = WindowFallback::tag_missing;
          result.detections.clear();
          search_whole = true;
          break;
        }
      }
    }
  }
  if (search_whole) {
    if (!run(grey(whole), {0, 0}, result.detections)) {
      result.outcome = Outcome::failure(Code::internal_error, "apriltag_detector_detect failed");
      return result;
    }
    impl_->frames_since_full = 0;
  } else {
    ++impl_->frames_since_full;
  }
  if (impl_->chooser) {
    std::vector<double> edges;
    for (const auto& d : result.detections) {
      double e = cv::norm(d.corners_px[1] - d.corners_px[0]);
      for (int k = 1; k < 4; ++k) e = std::min(e, cv::norm(d.corners_px[(k + 1) % 4] - d.corners_px[k]));
      edges.push_back(e);
    }
    impl_->chooser->observe(edges);
  }
  return result;
}

}  // namespace mpar::apriltag

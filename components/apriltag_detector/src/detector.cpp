// SPDX-License-Identifier: Apache-2.0
#include "mpar/apriltag_detector/detector.hpp"

#include <algorithm>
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

DetectResult Detector::detect(const cv::Mat& image, const std::string& encoding) {
  DetectResult result;
  if (std::string bad = check_input(image, encoding); !bad.empty()) {
    result.outcome = Outcome::failure(Code::invalid_input, std::move(bad));
    return result;
  }

  const cv::Mat* gray = &image;
  if (encoding == "bgr8") {
    cv::cvtColor(image, impl_->gray, cv::COLOR_BGR2GRAY);
    gray = &impl_->gray;
  } else if (encoding == "rgb8") {
    cv::cvtColor(image, impl_->gray, cv::COLOR_RGB2GRAY);
    gray = &impl_->gray;
  }
  result.quad_decimate = impl_->chooser ? impl_->chooser->next() : settings_.quad_decimate;
  // libapriltag 3.3 blurs the quad-search image in place; without decimation that image is the
  // caller's (a received message, maybe shared with other subscribers): blur a copy instead.
  // Its kernel is int(4 sigma) rounded up to odd, so sigma < 0.5 does not blur.
  if (gray == &image && result.quad_decimate <= 1.0 && settings_.quad_sigma_px >= 0.5) {
    image.copyTo(impl_->gray);
    gray = &impl_->gray;
  }
  image_u8_t view{gray->cols, gray->rows, static_cast<int32_t>(gray->step[0]),
                  const_cast<uint8_t*>(gray->ptr<uint8_t>(0))};
  // libapriltag reads quad_decimate on every call, so it may change between frames.
  impl_->detector->quad_decimate = static_cast<float>(result.quad_decimate);
  zarray_t* found = apriltag_detector_detect(impl_->detector, &view);
  if (found == nullptr) {
    result.outcome = Outcome::failure(Code::internal_error, "apriltag_detector_detect failed");
    return result;
  }
  const double off = kApriltagToOpenCvOffsetPx;
  for (int i = 0; i < zarray_size(found); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(found, i, &det);
    if (det->hamming > settings_.max_hamming || det->decision_margin < settings_.min_decision_margin) {
      continue;
    }
    Detection out;
    out.family = det->family->name;
    out.id = det->id;
    out.hamming = det->hamming;
    out.decision_margin = det->decision_margin;
    out.centre_px = {det->c[0] + off, det->c[1] + off};
    for (int k = 0; k < 4; ++k) out.corners_px[k] = {det->p[k][0] + off, det->p[k][1] + off};
    // Shifting pixel coordinates is a left-multiplication by a translation.
    const cv::Matx33d shift(1, 0, off, 0, 1, off, 0, 0, 1);
    cv::Matx33d h;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) h(r, c) = MATD_EL(det->H, r, c);
    out.homography = shift * h;
    result.detections.push_back(std::move(out));
  }
  apriltag_detections_destroy(found);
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

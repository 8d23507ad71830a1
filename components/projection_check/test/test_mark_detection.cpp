// SPDX-License-Identifier: Apache-2.0
// Sub-pixel location of the projected dots against rendered truth, and the refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/imgproc.hpp>

#include "check_scene.hpp"
#include "mpar/projection_check/mark_detection.hpp"
#include "mpar/projection_check/marks.hpp"

namespace mpar::projection_check {
namespace {

struct Scenario {
  test::Rig rig = test::make_rig(1.0, 20.0);
  MarkLayout layout{MarkSettings{}};
  MarkImage image;
  std::vector<Eigen::Vector2d> truth_px;
  std::vector<Eigen::Vector2d> predicted_px;

  Scenario() {
    image = render_marks(layout, rig.H_projector_surface(), rig.projector_size);
    for (std::size_t i = 0; i < layout.marks().size(); ++i) {
      truth_px.push_back(test::truth_camera_px(rig, rig.H_projector_surface(), image.marks[i].projector_px));
      // A tracked pose is a few px off: the search must not depend on the prediction.
      predicted_px.push_back(truth_px.back() + Eigen::Vector2d(4.3 * std::cos(1.7 * i), 4.3 * std::sin(1.7 * i)));
    }
  }
};

struct Errors {
  double max_px = 0.0;
  double rms_px = 0.0;
  int ok = 0;
};

Errors errors_of(const Scenario& s, const std::vector<DetectedMark>& found) {
  Errors e;
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < found.size(); ++i) {
    if (!found[i].outcome.ok()) continue;
    const double d = (found[i].camera_px - s.truth_px[i]).norm();
    e.max_px = std::max(e.max_px, d);
    sum_sq += d * d;
    ++e.ok;
  }
  if (e.ok > 0) e.rms_px = std::sqrt(sum_sq / e.ok);
  return e;
}

struct Case {
  std::string name;
  test::FrameOptions options;
  bool use_reference;
  double max_tolerance_px;
  double rms_tolerance_px;
};

TEST(MarkDetection, SubPixelAgainstRenderedTruth) {
  const Scenario s;
  std::vector<Case> cases;
  test::FrameOptions o;
  // Tolerances ~3x the measured max / RMS (in the comment).
  cases.push_back({"clean", o, true, 0.17, 0.11});  // 0.057 / 0.035
  o.blur_sigma_px = 1.2;
  cases.push_back({"blur 1.2 px", o, true, 0.08, 0.04});  // 0.026 / 0.012
  o.noise_sigma = 2.0;
  cases.push_back({"blur + noise 2", o, true, 0.11, 0.07});  // 0.037 / 0.023
  o.gamma = 2.2;
  cases.push_back({"blur + noise + gamma 2.2", o, true, 0.16, 0.08});  // 0.052 / 0.027
  o.ambient = 0.5;
  cases.push_back({"... + ambient 0.5", o, true, 0.16, 0.11});                      // 0.053 / 0.035
  cases.push_back({"... without reference (uniform wall)", o, false, 0.14, 0.09});  // 0.045 / 0.028
  o.poster = true;
  o.content_level = 0.2;
  cases.push_back({"... + poster + content 0.2, difference", o, true, 0.27, 0.16});  // 0.090 / 0.052

  for (const Case& c : cases) {
    const test::Frames frames = test::render_frames(s.rig, s.rig.H_projector_surface(), s.image.image, c.options);
    const auto found = detect_marks(frames.marks, c.use_reference ? frames.reference : cv::Mat(), s.predicted_px);
    const Errors e = errors_of(s, found);
    double min_cnr = 1e300;
    for (const auto& m : found) min_cnr = std::min(min_cnr, m.contrast_to_noise);
    std::printf("[ figures  ] %-42s %2d/%zu ok, max %.4f px, RMS %.4f px, min contrast/noise %.1f\n", c.name.c_str(),
                e.ok, found.size(), e.max_px, e.rms_px, min_cnr);
    EXPECT_EQ(e.ok, static_cast<int>(found.size())) << c.name;
    EXPECT_LT(e.max_px, c.max_tolerance_px) << c.name;
    EXPECT_LT(e.rms_px, c.rms_tolerance_px) << c.name;
  }
}

TEST(MarkDetection, PosterWithoutReferenceIsWorseThanTheDifference) {
  // Why the reference frame matters: the poster's blocks under a dot pull its centroid.
  const Scenario s;
  test::FrameOptions o;
  o.blur_sigma_px = 1.2;
  o.noise_sigma = 2.0;
  o.gamma = 2.2;
  o.poster = true;
  const test::Frames frames = test::render_frames(s.rig, s.rig.H_projector_surface(), s.image.image, o);
  const Errors with = errors_of(s, detect_marks(frames.marks, frames.reference, s.predicted_px));
  const Errors without = errors_of(s, detect_marks(frames.marks, cv::Mat(), s.predicted_px));
  std::printf("[ figures  ] poster: difference RMS %.4f px (%d ok), single frame RMS %.4f px (%d ok)\n", with.rms_px,
              with.ok, without.rms_px, without.ok);
  EXPECT_LT(with.rms_px, without.rms_px);  // measured 0.045 against 0.120 px
}

TEST(MarkDetection, TexturedContentAndColourFrames) {
  const Scenario s;
  test::FrameOptions o;
  o.blur_sigma_px = 1.2;
  o.noise_sigma = 2.0;
  o.gamma = 2.2;
  o.poster = true;
  o.content_level = 0.2;
  const test::Frames uniform = test::render_frames(s.rig, s.rig.H_projector_surface(), s.image.image, o);
  // bgr8 frames give the grey frames' result.
  cv::Mat marks_bgr, reference_bgr;
  cv::cvtColor(uniform.marks, marks_bgr, cv::COLOR_GRAY2BGR);
  cv::cvtColor(uniform.reference, reference_bgr, cv::COLOR_GRAY2BGR);
  const auto grey = detect_marks(uniform.marks, uniform.reference, s.predicted_px);
  const auto colour = detect_marks(marks_bgr, reference_bgr, s.predicted_px);
  for (std::size_t i = 0; i < grey.size(); ++i) {
    ASSERT_TRUE(colour[i].outcome.ok()) << colour[i].outcome.to_string();
    EXPECT_LT((colour[i].camera_px - grey[i].camera_px).norm(), 1e-9);
  }
  // Content that varies under a dot (0..0.4 of white) modulates the difference inside it.
  o.textured_content = true;
  const test::Frames textured = test::render_frames(s.rig, s.rig.H_projector_surface(), s.image.image, o);
  const Errors e = errors_of(s, detect_marks(textured.marks, textured.reference, s.predicted_px));
  DetectionSettings plain;
  plain.weight_cap = 1.0;
  const Errors p = errors_of(s, detect_marks(textured.marks, textured.reference, s.predicted_px, plain));
  std::printf(
      "[ figures  ] textured content under the dots: %d ok, max %.4f px, RMS %.4f px (uncapped weights: "
      "max %.4f, RMS %.4f px)\n",
      e.ok, e.max_px, e.rms_px, p.max_px, p.rms_px);
  EXPECT_EQ(e.ok, 20);
  EXPECT_LT(e.max_px, 0.9);       // measured 0.289
  EXPECT_LT(e.rms_px, 0.4);       // measured 0.122
  EXPECT_LT(e.rms_px, p.rms_px);  // the cap is why the default is 0.8
}

TEST(MarkDetection, OccludedDotsAreRefusedWithTheReason) {
  const Scenario s;
  test::FrameOptions o;
  o.blur_sigma_px = 1.0;
  o.noise_sigma = 2.0;
  o.gamma = 2.2;
  // An object in front of the wall hides the left half of dot 6 and all of dot 13.
  const Eigen::Vector2d half = s.truth_px[6], whole = s.truth_px[13];
  o.occluder = cv::Rect(static_cast<int>(half.x()) - 30, static_cast<int>(half.y()) - 30, 30, 60);
  test::Frames frames = test::render_frames(s.rig, s.rig.H_projector_surface(), s.image.image, o);
  frames.marks(cv::Rect(static_cast<int>(whole.x()) - 20, static_cast<int>(whole.y()) - 20, 40, 40)).setTo(90);
  frames.reference(cv::Rect(static_cast<int>(whole.x()) - 20, static_cast<int>(whole.y()) - 20, 40, 40)).setTo(90);
  const auto found = detect_marks(frames.marks, frames.reference, s.predicted_px);
  EXPECT_EQ(found[6].outcome.code, Code::quality_gate) << found[6].outcome.to_string();
  EXPECT_NE(found[6].outcome.detail.find("occluded"), std::string::npos) << found[6].outcome.to_string();
  EXPECT_EQ(found[13].outcome.code, Code::insufficient_data) << found[13].outcome.to_string();
  int ok = 0;
  for (const auto& m : found) ok += m.outcome.ok() ? 1 : 0;
  EXPECT_EQ(ok, static_cast<int>(found.size()) - 2);
}

TEST(MarkDetection, WashedOutAndAbsentMarksAreRefused) {
  const Scenario s;
  test::FrameOptions o;
  o.noise_sigma = 2.0;
  o.ambient = 2.0;  // the wall is clipped white with or without the projector
  test::Frames frames = test::render_frames(s.rig, s.rig.H_projector_surface(), s.image.image, o);
  for (const auto& m : detect_marks(frames.marks, frames.reference, s.predicted_px)) {
    EXPECT_EQ(m.outcome.code, Code::quality_gate) << m.outcome.to_string();
    EXPECT_NE(m.outcome.detail.find("washed out"), std::string::npos) << m.outcome.to_string();
  }
  o.ambient = 0.1;
  o.exposure = 3.0;  // the dots themselves clip
  frames = test::render_frames(s.rig, s.rig.H_projector_surface(), s.image.image, o);
  for (const auto& m : detect_marks(frames.marks, frames.reference, s.predicted_px)) {
    EXPECT_EQ(m.outcome.code, Code::quality_gate) << m.outcome.to_string();
  }
  // The projector showed nothing.
  o.exposure = 0.9;
  frames = test::render_frames(s.rig, s.rig.H_projector_surface(), cv::Mat::zeros(s.image.image.size(), CV_8UC1), o);
  for (const auto& m : detect_marks(frames.marks, frames.reference, s.predicted_px)) {
    EXPECT_EQ(m.outcome.code, Code::insufficient_data) << m.outcome.to_string();
  }
  // Predictions outside the frame, not finite; frames of the wrong type or size.
  const auto outside =
      detect_marks(frames.marks, frames.reference, {Eigen::Vector2d(-100, 50), Eigen::Vector2d(std::nan(""), 1)});
  EXPECT_EQ(outside[0].outcome.code, Code::insufficient_data);
  EXPECT_EQ(outside[1].outcome.code, Code::invalid_input);
  cv::Mat wrong;
  frames.marks.convertTo(wrong, CV_32F);
  EXPECT_EQ(detect_marks(wrong, cv::Mat(), s.predicted_px)[0].outcome.code, Code::invalid_input);
  EXPECT_EQ(detect_marks(frames.marks, frames.reference(cv::Rect(0, 0, 10, 10)), s.predicted_px)[0].outcome.code,
            Code::invalid_input);
}

}  // namespace
}  // namespace mpar::projection_check

// SPDX-License-Identifier: Apache-2.0
// The detector on real photographs (test/data/, NASA KSC Swarmathon, CC BY-SA 2.0) against the
// reference corners shipped with them and against an independent edge fit.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <mpar/testing/synthetic_tag.hpp>

#include "mpar/apriltag_detector/detector.hpp"
#include "photo_reference.hpp"

namespace mpar::apriltag {
namespace {

using testing::ReferencePhoto;

std::vector<ReferencePhoto> photos() {
  std::vector<ReferencePhoto> out;
  for (const auto& name : testing::reference_photo_names())
    out.push_back(testing::load_reference_photo(MPAR_APRILTAG_DATA_DIR, name));
  return out;
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v.empty() ? -1.0 : v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5)];
}

}  // namespace

TEST(ReferencePhotos, LoadWithTheirTagCounts) {
  const auto all = photos();
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].tags.size(), 12u);
  EXPECT_EQ(all[1].tags.size(), 25u);
  EXPECT_EQ(all[2].tags.size(), 10u);
  for (const auto& p : all) {
    EXPECT_EQ(p.grey.size(), cv::Size(799, 533)) << p.name;
    EXPECT_EQ(p.grey.type(), CV_8UC1);
  }
}

TEST(ReferencePhotos, MalformedReferenceNamesFileAndLine) {
  const auto dir = std::filesystem::temp_directory_path() / ("mpar_apriltag_ref_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(std::string(MPAR_APRILTAG_DATA_DIR) + "/34139872896_defdb2f8d9_c.jpg", dir / "bad.jpg");
  std::ofstream(dir / "bad.txt") << "0, (1 2), (3 4), (5 6), (7 8)\n0, (1 2), (3 4)\n";
  try {
    testing::load_reference_photo(dir.string(), "bad");
    ADD_FAILURE() << "expected runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.txt:2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(testing::load_reference_photo(dir.string(), "missing"), std::runtime_error);
  std::filesystem::remove_all(dir);
}

// The edge fit is the independent reference used below; check it on a rendered tag first.
TEST(ReferencePhotos, EdgeFitRecoversRenderedCornersFromOffsetGuess) {
  testing::SyntheticTag tag;
  tag.id = 5;
  const std::array<cv::Point2d, 4> quad{cv::Point2d(101.3, 180.2), cv::Point2d(178.6, 176.1), cv::Point2d(175.2, 99.4),
                                        cv::Point2d(98.7, 103.8)};
  tag.H_px_cells = testing::homography_for_corners(tag.family, quad);
  const cv::Mat image = testing::render_tags({300, 300}, {tag});
  std::array<cv::Point2d, 4> guess = quad;
  const cv::Point2d push[4] = {{0.8, -0.6}, {-0.7, -0.5}, {0.6, 0.9}, {-0.9, 0.7}};
  for (int k = 0; k < 4; ++k) guess[k] += push[k];
  std::array<cv::Point2d, 4> fitted;
  ASSERT_TRUE(testing::edge_fit_corners(image, guess, fitted));
  for (int k = 0; k < 4; ++k)
    EXPECT_LT(cv::norm(fitted[k] - quad[k]), 0.1) << k << " fitted " << fitted[k] << " truth " << quad[k];
}

}  // namespace mpar::apriltag

namespace mpar::apriltag {
namespace {

struct PhotoFigures {
  int found = 0, reference = 0, extra = 0;
  std::vector<double> err_ref_px, err_fit_px;
};

// Every photo through one detector per photo (so adaptive decimation starts afresh).
PhotoFigures measure(const DetectorSettings& settings, const std::vector<ReferencePhoto>& all) {
  PhotoFigures f;
  for (const auto& p : all) {
    Detector detector(settings);
    const DetectResult r = detector.detect(p.grey, "mono8");
    EXPECT_TRUE(r.outcome.ok()) << r.outcome.detail;
    const auto m = testing::match_to_reference(r.detections, p.tags);
    f.found += m.matched;
    f.reference += m.reference_tags;
    f.extra += m.unmatched_detections;
    f.err_ref_px.insert(f.err_ref_px.end(), m.corner_err_px.begin(), m.corner_err_px.end());
    std::vector<testing::ReferenceTag> fitted;
    for (const auto& t : p.tags) {
      testing::ReferenceTag ft = t;
      if (testing::edge_fit_corners(p.grey, t.corners_px, ft.corners_px)) fitted.push_back(ft);
    }
    const auto mf = testing::match_to_reference(r.detections, fitted);
    f.err_fit_px.insert(f.err_fit_px.end(), mf.corner_err_px.begin(), mf.corner_err_px.end());
  }
  return f;
}

DetectorSettings previous_defaults() {
  DetectorSettings s;  // before issue 11: chosen on the simulator's views only
  s.quad_decimate = 2.0;
  s.quad_sigma_px = 0.8;
  s.min_white_black_diff = 5;
  s.adaptive_decimation = false;
  return s;
}

}  // namespace

TEST(RealPhotos, DefaultsFindTheReferenceTagsWithAccurateCorners) {
  const auto all = photos();
  const PhotoFigures f = measure(DetectorSettings{}, all);
  std::printf(
      "defaults: %d/%d reference tags, %d extra; corner error vs reference median %.3f max %.3f px; vs edge fit "
      "(%zu corners) median %.3f p95 %.3f max %.3f px\n",
      f.found, f.reference, f.extra, percentile(f.err_ref_px, 0.5), percentile(f.err_ref_px, 1.0), f.err_fit_px.size(),
      percentile(f.err_fit_px, 0.5), percentile(f.err_fit_px, 0.95), percentile(f.err_fit_px, 1.0));
  // Measured 46 of 47 (the one missed is an 11.6 px tag that decodes only without refine_edges).
  EXPECT_GE(f.found, 46);
  EXPECT_EQ(f.extra, 0);
  // Against the independent edge fit (27 tags): measured median 0.167, p95 0.48, max 0.84 px.
  EXPECT_GE(f.err_fit_px.size(), 100u);
  EXPECT_LT(percentile(f.err_fit_px, 0.5), 0.5);
  EXPECT_LT(percentile(f.err_fit_px, 0.95), 1.5);
  // Against the shipped reference (libapriltag without refine_edges, so not error-free):
  // measured median 0.33 px.
  EXPECT_LT(percentile(f.err_ref_px, 0.5), 1.0);
}

TEST(RealPhotos, PreviousDefaultsMissTheSmallTags) {
  const auto all = photos();
  const PhotoFigures now = measure(DetectorSettings{}, all);
  const PhotoFigures before = measure(previous_defaults(), all);
  std::printf("previous defaults: %d/%d; on the small-tag photo: %d/%zu\n", before.found, before.reference,
              measure(previous_defaults(), {all[1]}).found, all[1].tags.size());
  // Measured 16 of 47 (3 of the 25 tags of 10-20 px in 34085369442).
  EXPECT_LE(before.found, 20);
  EXPECT_LE(measure(previous_defaults(), {all[1]}).found, 6);
  EXPECT_GT(now.found, before.found + 20);
}

TEST(RealPhotos, WrongFamilyFindsNone) {
  DetectorSettings s;
  s.family = "tag25h9";
  const PhotoFigures f = measure(s, photos());
  std::printf("tag25h9 on tag36h11 photos: %d matched, %d extra\n", f.found, f.extra);
  EXPECT_EQ(f.found, 0);
  EXPECT_LE(f.extra, 0);
}

TEST(RealPhotos, DetectDoesNotModifyTheInput) {
  // libapriltag blurs its quad-search image in place; undecimated, that image is the input.
  const auto all = photos();
  DetectorSettings s;
  s.quad_sigma_px = 0.8;
  s.adaptive_decimation = false;
  Detector detector(s);
  const cv::Mat before = all[0].grey.clone();
  ASSERT_TRUE(detector.detect(all[0].grey, "mono8").outcome.ok());
  EXPECT_EQ(cv::norm(before, all[0].grey, cv::NORM_INF), 0.0);
}

// A real sequence: large tags (two enlarged to ~88 px) let adaptive
// decimation rise to its bound; when the small-tag photo follows, the frame that loses tags
// sends the next frame back to full resolution, which finds them.
TEST(RealPhotos, AdaptiveDecimationRisesOnLargeTagsAndFallsBackOnSmallOnes) {
  const auto all = photos();
  // The two near-frontal 44 px tags of 34139872896 (reference tags 0 and 1), enlarged 2x.
  cv::Mat large;
  cv::resize(all[2].grey(cv::Rect(280, 385, 165, 90)), large, {}, 2.0, 2.0, cv::INTER_CUBIC);
  DetectorSettings s;  // defaults: adaptive, 1..2, 24 px
  ASSERT_TRUE(s.adaptive_decimation);
  Detector detector(s);
  std::vector<double> used;
  for (int i = 0; i < 4; ++i) {
    const DetectResult r = detector.detect(large, "mono8");
    ASSERT_TRUE(r.outcome.ok());
    used.push_back(r.quad_decimate);
    EXPECT_EQ(r.detections.size(), 2u) << "frame " << i << " at decimate " << r.quad_decimate;
  }
  EXPECT_EQ(used.front(), 1.0);  // first frame: full search
  EXPECT_EQ(used.back(), 2.0);
  const DetectResult coarse = detector.detect(all[1].grey, "mono8");
  EXPECT_EQ(coarse.quad_decimate, 2.0);
  const DetectResult fine = detector.detect(all[1].grey, "mono8");
  EXPECT_EQ(fine.quad_decimate, 1.0);
  const auto m = testing::match_to_reference(fine.detections, all[1].tags);
  std::printf("small-tag photo after large tags: %zu tags at decimate 2, then %d/%zu at decimate 1\n",
              coarse.detections.size(), m.matched, all[1].tags.size());
  EXPECT_LT(coarse.detections.size(), all[1].tags.size() - 5);
  EXPECT_GE(m.matched, 24);  // measured 24 of 25, as without adaptive decimation
}

}  // namespace mpar::apriltag

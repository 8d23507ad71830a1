// SPDX-License-Identifier: Apache-2.0
#include "photo_reference.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace mpar::apriltag::testing {

std::vector<std::string> reference_photo_names() {
  return {"33369213973_9d9bb4cc96_c", "34085369442_304b6bafd9_c", "34139872896_defdb2f8d9_c"};
}

ReferencePhoto load_reference_photo(const std::string& dir, const std::string& name) {
  ReferencePhoto photo;
  photo.name = name;
  const std::string jpg = dir + "/" + name + ".jpg";
  photo.grey = cv::imread(jpg, cv::IMREAD_GRAYSCALE);
  if (photo.grey.empty()) throw std::runtime_error(jpg + ": cannot read the image");
  const std::string txt = dir + "/" + name + ".txt";
  std::ifstream in(txt);
  if (!in) throw std::runtime_error(txt + ": cannot open");
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    ReferenceTag tag;
    double v[8];
    const int n = std::sscanf(line.c_str(), "%d, (%lf %lf), (%lf %lf), (%lf %lf), (%lf %lf)", &tag.id, &v[0], &v[1],
                              &v[2], &v[3], &v[4], &v[5], &v[6], &v[7]);
    if (n != 9) {
      throw std::runtime_error(txt + ":" + std::to_string(line_no) +
                               ": expected 'id, (x y), (x y), (x y), (x y)', got '" + line + "'");
    }
    // libapriltag's pixel centres sit at +0.5 from OpenCV's (README, Conventions).
    for (int k = 0; k < 4; ++k) {
      tag.corners_px[k] = {v[2 * k] + kApriltagToOpenCvOffsetPx, v[2 * k + 1] + kApriltagToOpenCvOffsetPx};
    }
    photo.tags.push_back(tag);
  }
  if (photo.tags.empty()) throw std::runtime_error(txt + ": no reference tags");
  return photo;
}

namespace {

// Bilinear grey value at an OpenCV pixel position; false outside the image.
bool sample(const cv::Mat& grey, cv::Point2d p, double& value) {
  const int x0 = static_cast<int>(std::floor(p.x)), y0 = static_cast<int>(std::floor(p.y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= grey.cols || y0 + 1 >= grey.rows) return false;
  const double fx = p.x - x0, fy = p.y - y0;
  const double a = grey.at<uint8_t>(y0, x0), b = grey.at<uint8_t>(y0, x0 + 1);
  const double c = grey.at<uint8_t>(y0 + 1, x0), d = grey.at<uint8_t>(y0 + 1, x0 + 1);
  value = (a * (1 - fx) + b * fx) * (1 - fy) + (c * (1 - fx) + d * fx) * fy;
  return true;
}

struct Line {
  cv::Point2d point, dir;
};

// Edge points along a->b where the grey level rises most steeply going out of the quad.
std::vector<cv::Point2f> edge_points(const cv::Mat& grey, cv::Point2d a, cv::Point2d b, cv::Point2d centre) {
  const double len = cv::norm(b - a);
  std::vector<cv::Point2f> points;
  if (len < 4.0) return points;
  const cv::Point2d dir = (b - a) / len;
  cv::Point2d normal(-dir.y, dir.x);
  if (normal.dot((a + b) * 0.5 - centre) < 0) normal = -normal;
  // Search 3/4 of a cell (tag36h11: 8 cells across the black border) either side, at least
  // 1.5 px for JPEG-blurred small tags: only the dark-to-bright lobe counts, so the data bits'
  // edges inside, which rise the other way, do not compete.
  const double reach = std::clamp(0.75 * len / 8.0, 1.5, 3.0), step = 0.25;
  const int n = static_cast<int>(std::round(2 * reach / step)) + 1;
  std::vector<double> profile(static_cast<std::size_t>(n));
  for (double t = 0.2 * len; t <= 0.8 * len; t += 0.5) {
    const cv::Point2d base = a + dir * t;
    bool inside = true;
    for (int i = 0; i < n && inside; ++i) inside = sample(grey, base + normal * (-reach + i * step), profile[i]);
    if (!inside) continue;
    // Gradient across the edge (central differences), strongest dark-to-bright rise.
    std::vector<double> g(static_cast<std::size_t>(n), 0.0);
    int best = -1;
    for (int i = 1; i + 1 < n; ++i) {
      g[i] = profile[i + 1] - profile[i - 1];
      if (g[i] > 3.0 * 2 * step && (best < 0 || g[i] > g[best])) best = i;  // at least 3 grey levels per px
    }
    if (best < 0) continue;
    // Edge = centroid of the gradient peak: for a symmetric blur that is the step itself, and
    // unlike the arg-max it is not pulled to one side when the peak is flat.
    int lo = best, hi = best;
    while (lo > 1 && g[lo - 1] > 0.25 * g[best]) --lo;
    while (hi + 2 < n && g[hi + 1] > 0.25 * g[best]) ++hi;
    if (lo == 1 || hi + 2 == n) continue;  // peak not inside the window
    double sum = 0.0, moment = 0.0;
    for (int i = lo; i <= hi; ++i) {
      sum += g[i];
      moment += g[i] * i;
    }
    const cv::Point2d p = base + normal * (-reach + (moment / sum) * step);
    points.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
  }
  return points;
}

bool intersect(const Line& l1, const Line& l2, cv::Point2d& out) {
  const double det = l1.dir.x * l2.dir.y - l1.dir.y * l2.dir.x;
  if (std::abs(det) < 1e-6) return false;
  const cv::Point2d d = l2.point - l1.point;
  const double t = (d.x * l2.dir.y - d.y * l2.dir.x) / det;
  out = l1.point + l1.dir * t;
  return true;
}

}  // namespace

bool edge_fit_corners(const cv::Mat& grey, const std::array<cv::Point2d, 4>& approx,
                      std::array<cv::Point2d, 4>& fitted) {
  std::array<cv::Point2d, 4> corners = approx;
  fitted = approx;
  for (int iteration = 0; iteration < 3; ++iteration) {
    const cv::Point2d centre = (corners[0] + corners[1] + corners[2] + corners[3]) * 0.25;
    std::array<Line, 4> lines;
    for (int e = 0; e < 4; ++e) {
      const auto points = edge_points(grey, corners[e], corners[(e + 1) % 4], centre);
      if (points.size() < 4) return false;
      cv::Vec4f fit;
      cv::fitLine(points, fit, cv::DIST_HUBER, 0, 0.01, 0.01);
      lines[e] = {{fit[2], fit[3]}, {fit[0], fit[1]}};
    }
    for (int k = 0; k < 4; ++k) {
      if (!intersect(lines[(k + 3) % 4], lines[k], corners[k])) return false;
      if (cv::norm(corners[k] - approx[k]) > 3.0) return false;  // lost the edge
    }
  }
  fitted = corners;
  return true;
}

double shortest_edge_px(const std::array<cv::Point2d, 4>& c) {
  double shortest = cv::norm(c[1] - c[0]);
  for (int k = 1; k < 4; ++k) shortest = std::min(shortest, cv::norm(c[(k + 1) % 4] - c[k]));
  return shortest;
}

MatchResult match_to_reference(const std::vector<Detection>& detections, const std::vector<ReferenceTag>& reference) {
  MatchResult out;
  out.reference_tags = static_cast<int>(reference.size());
  out.reference_found.assign(reference.size(), false);
  std::vector<bool> used(detections.size(), false);
  for (std::size_t r = 0; r < reference.size(); ++r) {
    const auto& ref = reference[r];
    const cv::Point2d ref_centre =
        (ref.corners_px[0] + ref.corners_px[1] + ref.corners_px[2] + ref.corners_px[3]) * 0.25;
    const double gate = 0.5 * shortest_edge_px(ref.corners_px);
    int best = -1;
    double best_d = gate;
    for (std::size_t i = 0; i < detections.size(); ++i) {
      if (used[i] || detections[i].id != ref.id) continue;
      const auto& c = detections[i].corners_px;
      const double d = cv::norm((c[0] + c[1] + c[2] + c[3]) * 0.25 - ref_centre);
      if (d < best_d) {
        best_d = d;
        best = static_cast<int>(i);
      }
    }
    if (best < 0) continue;
    used[static_cast<std::size_t>(best)] = true;
    out.reference_found[r] = true;
    ++out.matched;
    for (int k = 0; k < 4; ++k) {
      out.corner_err_px.push_back(
          cv::norm(detections[static_cast<std::size_t>(best)].corners_px[k] - ref.corners_px[k]));
    }
  }
  out.unmatched_detections = static_cast<int>(std::count(used.begin(), used.end(), false));
  return out;
}

}  // namespace mpar::apriltag::testing

// SPDX-License-Identifier: Apache-2.0
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <opencv2/imgproc.hpp>

#include "mpar/projection_planar/content.hpp"
#include "plane_frame.hpp"

namespace mpar::projection_planar {
namespace {

// Corners of the image's outer pixel edges in OpenCV pixel-centre coordinates.
std::array<Eigen::Vector2d, 4> image_corners(const cv::Mat& image) {
  const double w = image.cols, h = image.rows;
  return {Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(w - 0.5, -0.5), Eigen::Vector2d(w - 0.5, h - 0.5),
          Eigen::Vector2d(-0.5, h - 0.5)};
}

// Exact 4-point homography src -> dst (8x8 linear system with h33 = 1).
Eigen::Matrix3d four_point_homography(const std::array<Eigen::Vector2d, 4>& src,
                                      const std::array<Eigen::Vector2d, 4>& dst) {
  Eigen::Matrix<double, 8, 8> a;
  Eigen::Matrix<double, 8, 1> b;
  for (int i = 0; i < 4; ++i) {
    const double x = src[i].x(), y = src[i].y(), u = dst[i].x(), v = dst[i].y();
    a.row(2 * i) << x, y, 1, 0, 0, 0, -u * x, -u * y;
    a.row(2 * i + 1) << 0, 0, 0, x, y, 1, -v * x, -v * y;
    b(2 * i) = u;
    b(2 * i + 1) = v;
  }
  const Eigen::Matrix<double, 8, 1> h = a.fullPivLu().solve(b);
  Eigen::Matrix3d out;
  out << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1.0;
  return out;
}

}  // namespace

ContentItem make_content_item(std::string name, const cv::Mat& image, const std::array<Eigen::Vector3d, 4>& corners,
                              const std::string& source, double planarity_tolerance_m) {
  std::vector<std::string> errors;
  const std::string key = "item '" + name + "'";
  if (name.empty()) errors.push_back("item name: must not be empty");
  if (image.empty()) {
    errors.push_back(key + ".image: empty image");
  } else if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3 && image.channels() != 4)) {
    errors.push_back(key + ".image: must be 8-bit mono, BGR or BGRA");
  }
  bool finite = true;
  for (const auto& c : corners) finite = finite && c.allFinite();
  ContentItem item;
  item.name = name;
  item.corners_world_m = corners;
  if (!finite) {
    errors.push_back(key + ".corners_world_m: must be finite");
  } else {
    const auto plane = detail::fit_plane(std::vector<Eigen::Vector3d>(corners.begin(), corners.end()));
    if (!plane) {
      errors.push_back(key + ".corners_world_m: degenerate (collinear or coincident corners)");
    } else if (plane->max_distance_m > planarity_tolerance_m) {
      std::ostringstream msg;
      msg << key << ".corners_world_m: non-planar, a corner is " << plane->max_distance_m
          << " m off the plane of the others (tolerance " << planarity_tolerance_m << " m)";
      errors.push_back(msg.str());
    } else {
      // Orient the plane so that the image reads unmirrored from its front side (TL->TR->BR is
      // clockwise seen from the front, i.e. the image's "x cross y" points away from the viewer).
      const Eigen::Vector3d front = -(corners[1] - corners[0]).cross(corners[3] - corners[0]);
      item.T_world_plane =
          detail::plane_frame(front.dot(plane->normal) >= 0 ? plane->normal : -plane->normal, plane->centroid);
      const Eigen::Isometry3d T_plane_world = item.T_world_plane.inverse();
      std::array<Eigen::Vector2d, 4> q;
      for (int k = 0; k < 4; ++k) q[k] = (T_plane_world * corners[k]).head<2>();
      // Convex and simple: every turn has the same sign and a non-negligible size.
      const double scale = std::max((q[2] - q[0]).norm(), (q[3] - q[1]).norm());
      int positive = 0, negative = 0;
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector2d e1 = q[(k + 1) % 4] - q[k], e2 = q[(k + 2) % 4] - q[(k + 1) % 4];
        const double turn = e1.x() * e2.y() - e1.y() * e2.x();
        if (turn > 1e-6 * scale * scale)
          ++positive;
        else if (turn < -1e-6 * scale * scale)
          ++negative;
      }
      if (positive != 4 && negative != 4) {
        errors.push_back(key +
                         ".corners_world_m: self-intersecting (bow-tie), non-convex or degenerate quad; "
                         "order must be image top-left, top-right, bottom-right, bottom-left");
      } else if (!image.empty()) {
        item.H_plane_image = four_point_homography(image_corners(image), q);
      }
    }
  }
  if (!errors.empty()) {
    std::ostringstream out;
    out << source << ": ";
    for (std::size_t i = 0; i < errors.size(); ++i) out << (i ? "; " : "") << errors[i];
    throw std::invalid_argument(out.str());
  }
  if (image.channels() == 1) {
    cv::cvtColor(image, item.image_bgr, cv::COLOR_GRAY2BGR);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, item.image_bgr, cv::COLOR_BGRA2BGR);
  } else {
    item.image_bgr = image.clone();
  }
  return item;
}

}  // namespace mpar::projection_planar

// SPDX-License-Identifier: Apache-2.0
#include "check_scene.hpp"

#include <cmath>

#include <Eigen/LU>
#include <opencv2/imgproc.hpp>

#include <mpar/apriltag_detector/tag_image.hpp>

namespace mpar::projection_check::test {

namespace {
constexpr int kSuper = 2;
// Camera px (OpenCV centres) -> supersampled px: the centre of camera pixel x is at 2x + 0.5.
Eigen::Matrix3d super_from_camera() {
  Eigen::Matrix3d S;
  S << kSuper, 0, (kSuper - 1) / 2.0, 0, kSuper, (kSuper - 1) / 2.0, 0, 0, 1;
  return S;
}
cv::Matx33d to_cv(const Eigen::Matrix3d& H) {
  cv::Matx33d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = H(r, c);
  return m;
}
}  // namespace

Eigen::Matrix3d plane_homography(const Eigen::Matrix3d& K, const Eigen::Isometry3d& T_device_surface) {
  Eigen::Matrix3d M;
  M.col(0) = T_device_surface.linear().col(0);
  M.col(1) = T_device_surface.linear().col(1);
  M.col(2) = T_device_surface.translation();
  return K * M;
}

Eigen::Matrix3d Rig::H_camera_surface() const { return plane_homography(camera.K, T_camera_surface); }
Eigen::Matrix3d Rig::H_projector_surface() const {
  return plane_homography(K_projector, T_camera_projector.inverse() * T_camera_surface);
}

Rig make_rig(double distance_m, double yaw_deg) {
  Rig rig;
  rig.camera.camera_name = "camera";
  rig.camera.width_px = 1280;
  rig.camera.height_px = 720;
  rig.camera.K << 605, 0, 639.5, 0, 605, 359.5, 0, 0, 1;
  rig.camera.D = {0, 0, 0, 0, 0};
  rig.camera.P.leftCols<3>() = rig.camera.K;
  rig.K_projector << 1536, 0, 959.5, 0, 1536, 880, 0, 0, 1;
  // Surface z out of the wall towards the camera, y up: seen from the front, optical y is -y.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                            Eigen::Vector3d(1, -1, -1).asDiagonal();
  rig.T_camera_surface.linear() = R;
  rig.T_camera_surface.translation() = Eigen::Vector3d(0, 0, distance_m) - R * Eigen::Vector3d(0.3, 0.2, 0);
  rig.T_camera_projector = Eigen::Isometry3d::Identity();
  rig.T_camera_projector.translation() = Eigen::Vector3d(0.015, 0.10, 0.01);
  return rig;
}

Frames render_frames(const Rig& rig, const Eigen::Matrix3d& H_projector_surface_actual, const cv::Mat& marks,
                     const FrameOptions& o) {
  const cv::Size camera_size(rig.camera.width_px, rig.camera.height_px);
  const cv::Size super_size(camera_size.width * kSuper, camera_size.height * kSuper);
  const Eigen::Matrix3d H_super_surface = super_from_camera() * rig.H_camera_surface();
  cv::RNG rng(o.seed);

  // Albedo of the wall, from a texture on the surface at 2 mm per texel over x in [-0.5, 1.1], y in [-0.5, 0.9].
  cv::Mat albedo;
  if (o.poster) {
    cv::Mat texture(700, 800, CV_32F);
    rng.fill(texture, cv::RNG::UNIFORM, 0.0, 1.0);
    cv::GaussianBlur(texture, texture, cv::Size(0, 0), 2.5);
    cv::normalize(texture, texture, 0.25, 0.85, cv::NORM_MINMAX);
    for (int k = 0; k < 150; ++k) {
      const int x = rng.uniform(0, 780), y = rng.uniform(0, 690);
      cv::rectangle(texture, cv::Rect(x, y, rng.uniform(2, 20), rng.uniform(2, 8)),
                    cv::Scalar(rng.uniform(0, 2) ? 0.9 : 0.1), cv::FILLED);
    }
    Eigen::Matrix3d H_surface_texture;
    H_surface_texture << 0.002, 0, -0.5, 0, 0.002, -0.5, 0, 0, 1;
    cv::warpPerspective(texture, albedo, to_cv(H_super_surface * H_surface_texture), super_size, cv::INTER_LINEAR,
                        cv::BORDER_REPLICATE);
  } else {
    albedo = cv::Mat(super_size, CV_32F, cv::Scalar(0.7));
  }
  // Tags: the cells image, pixel centre u at cell-edge coordinate u + 0.5, printed rows downwards
  // while the tag's y is up; nearest-neighbour into the supersampled image, so the pixel
  // integration antialiases the edges.
  for (const auto& tag : o.tags) {
    const apriltag::TagLayout layout = apriltag::tag_layout(o.tag_family);
    cv::Mat cells;
    apriltag::tag_cells(o.tag_family, tag.id).convertTo(cells, CV_32F, (0.9 - 0.05) / 255.0, 0.05);
    const Eigen::Vector3d centre =
        0.25 * (tag.corners_world_m[0] + tag.corners_world_m[1] + tag.corners_world_m[2] + tag.corners_world_m[3]);
    const double cell_m = tag.size_m / layout.width_at_border_cells;
    const double offset = 0.5 - layout.border_start_cells - 0.5 * layout.width_at_border_cells;
    Eigen::Matrix3d H_surface_cells;
    H_surface_cells << cell_m, 0, centre.x() + offset * cell_m, 0, -cell_m, centre.y() - offset * cell_m, 0, 0, 1;
    cv::warpPerspective(cells, albedo, to_cv(H_super_surface * H_surface_cells), super_size, cv::INTER_NEAREST,
                        cv::BORDER_TRANSPARENT);
  }
  cv::Mat marks_f;
  marks.convertTo(marks_f, CV_32F, 1.0 / 255.0);
  const Eigen::Matrix3d H_super_projector = H_super_surface * H_projector_surface_actual.inverse();
  cv::Mat light;
  cv::warpPerspective(marks_f, light, to_cv(H_super_projector), super_size, cv::INTER_LINEAR, cv::BORDER_CONSTANT);

  auto expose = [&](const cv::Mat& projected, unsigned noise_seed) {
    const cv::Mat radiance = albedo.mul(projected + o.ambient) * o.exposure;
    cv::Mat integrated;
    cv::resize(radiance, integrated, camera_size, 0, 0, cv::INTER_AREA);
    // The optics blur after the pixel integration: both are linear and shift-invariant, so they
    // commute, and at camera resolution it costs a quarter.
    if (o.blur_sigma_px > 0) {
      cv::GaussianBlur(integrated, integrated, cv::Size(0, 0), o.blur_sigma_px, o.blur_sigma_px);
    }
    cv::min(integrated, 1.0, integrated);
    cv::max(integrated, 0.0, integrated);
    cv::pow(integrated, 1.0 / o.gamma, integrated);
    integrated *= 255.0;
    if (o.noise_sigma > 0) {
      cv::Mat noise(camera_size, CV_32F);
      cv::RNG noise_rng(noise_seed);
      noise_rng.fill(noise, cv::RNG::NORMAL, 0.0, o.noise_sigma);
      integrated += noise;
    }
    cv::Mat out;
    integrated.convertTo(out, CV_8U);  // rounds and saturates
    if (!o.occluder.empty()) out(o.occluder & cv::Rect(0, 0, out.cols, out.rows)).setTo(90);
    return out;
  };
  cv::Mat content(super_size, CV_32F, cv::Scalar(o.content_level));
  if (o.textured_content) {
    cv::Mat pattern(marks.size(), CV_32F);
    rng.fill(pattern, cv::RNG::UNIFORM, 0.0, 1.0);
    cv::GaussianBlur(pattern, pattern, cv::Size(0, 0), 5.0);
    cv::normalize(pattern, pattern, 0.0, 2.0 * o.content_level, cv::NORM_MINMAX);
    cv::warpPerspective(pattern, content, to_cv(H_super_projector), super_size, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  }
  Frames frames;
  frames.marks = expose(cv::max(content, light), o.seed * 7919u + 1u);
  frames.reference = expose(content, o.seed * 7919u + 2u);
  return frames;
}

Eigen::Vector2d truth_camera_px(const Rig& rig, const Eigen::Matrix3d& H_projector_surface_actual,
                                const Eigen::Vector2d& projector_px) {
  return (rig.H_camera_surface() * H_projector_surface_actual.inverse() * projector_px.homogeneous()).hnormalized();
}

}  // namespace mpar::projection_check::test

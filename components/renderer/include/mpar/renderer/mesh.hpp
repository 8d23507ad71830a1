// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace mpar::render {

/// A triangle mesh in world coordinates with one albedo texture.
/// Albedo = texture (BGR, linear 0..255 mapped to 0..1) * albedo_rgb; no gamma anywhere.
struct Mesh {
  std::string name;
  std::vector<Eigen::Vector3f> positions_m;
  std::vector<Eigen::Vector2f> uvs;  ///< (s, t); t = 0 is the texture's first (top) row
  std::vector<std::uint32_t> indices;
  cv::Mat texture_bgr;  ///< CV_8UC3; empty = white
  Eigen::Vector3f albedo_rgb{1.0F, 1.0F, 1.0F};
  /// 0 = ordinary surface. >= 1: a decal lying on another surface (poster, tag, print), drawn with
  /// a depth offset growing with the layer so it wins against its coplanar host and lower layers,
  /// and left out of the projector's shadow map (its host already casts that shadow).
  int decal_layer = 0;
};

/// Rectangle centred at `centre` spanned by unit `x_axis` (texture right) and `y_axis` (texture
/// up), size (width along x, height along y). Texel (i, j) centre maps to
/// centre + ((i + 0.5) / W - 0.5) * width * x_axis + (0.5 - (j + 0.5) / H) * height * y_axis.
Mesh make_rectangle(const std::string& name, const Eigen::Vector3d& centre, const Eigen::Vector3d& x_axis,
                    const Eigen::Vector3d& y_axis, const Eigen::Vector2d& size_m);

/// Box with edges `size_m` along the columns of R_world_box, centred at `centre`.
Mesh make_box(const std::string& name, const Eigen::Vector3d& centre, const Eigen::Matrix3d& R_world_box,
              const Eigen::Vector3d& size_m);

/// Closed cylinder (side + caps) from `base_centre` along unit `axis`, `segments` facets.
Mesh make_cylinder(const std::string& name, const Eigen::Vector3d& base_centre, const Eigen::Vector3d& axis,
                   double radius_m, double height_m, int segments);

}  // namespace mpar::render

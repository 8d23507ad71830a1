// SPDX-License-Identifier: Apache-2.0
#include <mpar/sim_rig/scene_geometry.hpp>
#include <mpar/sim_rig/tag_family.hpp>

#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>

namespace mpar::sim_rig {
namespace {

Eigen::Vector3f albedo(const Eigen::Vector3d& rgb) { return rgb.cast<float>(); }

}  // namespace

cv::Mat draw_checkerboard(const CheckerboardItem& b) {
  const int pps = b.px_per_square;
  const int margin_px = static_cast<int>(std::lround(b.margin_m / b.square_size_m * pps));
  cv::Mat tex(b.squares.y() * pps + 2 * margin_px, b.squares.x() * pps + 2 * margin_px, CV_8UC3, cv::Scalar::all(255));
  for (int r = 0; r < b.squares.y(); ++r) {
    for (int c = 0; c < b.squares.x(); ++c) {
      if ((r + c) % 2 == 0) tex(cv::Rect(margin_px + c * pps, margin_px + r * pps, pps, pps)).setTo(cv::Scalar::all(0));
    }
  }
  return tex;
}

Eigen::Vector2d checkerboard_extent_m(const CheckerboardItem& b) {
  const int margin_px = static_cast<int>(std::lround(b.margin_m / b.square_size_m * b.px_per_square));
  const double m = margin_px * b.square_size_m / b.px_per_square;
  return {b.squares.x() * b.square_size_m + 2.0 * m, b.squares.y() * b.square_size_m + 2.0 * m};
}

render::Mesh load_mesh_file(const MeshItem& item) {
  const aiScene* scene = aiImportFile(
      item.file.c_str(), aiProcess_Triangulate | aiProcess_PreTransformVertices | aiProcess_JoinIdenticalVertices);
  if (scene == nullptr) {
    throw std::runtime_error("mesh '" + item.name + "': cannot read " + item.file + ": " + aiGetErrorString());
  }
  render::Mesh mesh;
  mesh.name = item.name;
  mesh.albedo_rgb = albedo(item.albedo_rgb);
  const Eigen::Matrix3d R = rotation_from_rpy_deg(item.rotation_rpy_deg);
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* m = scene->mMeshes[mi];
    const auto base = static_cast<std::uint32_t>(mesh.positions_m.size());
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      const Eigen::Vector3d p(m->mVertices[v].x, m->mVertices[v].y, m->mVertices[v].z);
      mesh.positions_m.push_back((R * (item.scale * p) + item.translation_m).cast<float>());
      if (m->HasTextureCoords(0)) {
        mesh.uvs.emplace_back(m->mTextureCoords[0][v].x, 1.0F - m->mTextureCoords[0][v].y);
      } else {
        mesh.uvs.emplace_back(0.5F, 0.5F);
      }
    }
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      if (m->mFaces[f].mNumIndices != 3) continue;  // points and lines carry no surface
      for (unsigned k = 0; k < 3; ++k) mesh.indices.push_back(base + m->mFaces[f].mIndices[k]);
    }
  }
  aiReleaseImport(scene);
  if (mesh.indices.empty()) throw std::runtime_error("mesh '" + item.name + "': no triangles in " + item.file);
  return mesh;
}

std::vector<render::Mesh> build_scene_meshes(const SceneDescription& scene) {
  std::vector<render::Mesh> out;
  for (const PlaneItem& p : scene.planes) {
    render::Mesh m = render::make_rectangle(p.name, p.centre_m, p.x_axis, p.y_axis, p.size_m);
    m.albedo_rgb = albedo(p.albedo_rgb);
    m.decal_layer = p.decal_layer;
    out.push_back(std::move(m));
  }
  for (const BoxItem& b : scene.boxes) {
    render::Mesh m = render::make_box(b.name, b.centre_m, rotation_from_rpy_deg(b.rotation_rpy_deg), b.size_m);
    m.albedo_rgb = albedo(b.albedo_rgb);
    out.push_back(std::move(m));
  }
  for (const CylinderItem& c : scene.cylinders) {
    render::Mesh m = render::make_cylinder(c.name, c.base_centre_m, c.axis, c.radius_m, c.height_m, c.segments);
    m.albedo_rgb = albedo(c.albedo_rgb);
    out.push_back(std::move(m));
  }
  if (!scene.tags.items.empty()) {
    const TagFamilyInfo info = tag_family_info(scene.tags.family);
    for (const TagItem& t : scene.tags.items) {
      const double quad = t.size_m * info.total_width / info.width_at_border;
      render::Mesh m = render::make_rectangle(scene.tags.family + ":" + std::to_string(t.id), t.centre_m, t.x_axis,
                                              t.y_axis, {quad, quad});
      cv::cvtColor(draw_tag(scene.tags.family, t.id, scene.tags.px_per_cell), m.texture_bgr, cv::COLOR_GRAY2BGR);
      m.decal_layer = scene.tags.decal_layer;
      out.push_back(std::move(m));
    }
  }
  for (const CheckerboardItem& b : scene.checkerboards) {
    render::Mesh m = render::make_rectangle(b.name, b.centre_m, b.x_axis, b.y_axis, checkerboard_extent_m(b));
    m.texture_bgr = draw_checkerboard(b);
    m.decal_layer = b.decal_layer;
    out.push_back(std::move(m));
  }
  for (const MeshItem& item : scene.meshes) out.push_back(load_mesh_file(item));
  return out;
}

}  // namespace mpar::sim_rig

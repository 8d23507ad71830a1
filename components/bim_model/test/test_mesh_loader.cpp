// SPDX-License-Identifier: Apache-2.0
#include <mpar/bim_model/bim_model.hpp>
#include <mpar/bim_model/mesh_loader.hpp>
#include <mpar/bim_model/model_cloud.hpp>

#include "test_support.hpp"

#include <cmath>
#include <limits>

namespace mpar::bim::test {
namespace {

constexpr double kTol_m = 1e-6;

// A 2 × 1 model-unit quad in the model's z = 0 plane, front +z, uv (0,0) bottom-left as OBJ has it.
std::string quad_obj(const std::string& mtl, const std::string& material) {
  return "mtllib " + mtl + "\no quad\nv 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl " +
         material + "\nf 1/1 2/2 3/3 4/4\n";
}

BimModelSettings placed(const std::string& file) {
  BimModelSettings s;
  s.file = file;
  s.translation_m = {1.0, 2.0, 3.0};
  s.rotation_rpy_deg = {10.0, 20.0, 30.0};
  s.scale = 0.5;
  return s;
}

Eigen::Vector3d world_of(const BimModelSettings& s, const Eigen::Vector3d& p_model) {
  return s.T_world_model() * (s.scale * p_model);
}

const render::Mesh* find_mesh(const BimModel& m, const std::string& name) {
  for (const render::Mesh& mesh : m.meshes) {
    if (mesh.name == name) return &mesh;
  }
  return nullptr;
}

TEST(MeshLoader, RotationConventionIsZyx) {
  const Eigen::Matrix3d R = rotation_from_rpy_deg({0.0, 0.0, 90.0});
  EXPECT_LT((R * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  const Eigen::Vector3d rpy(10.0, 20.0, 30.0);
  const Eigen::Matrix3d expected = Eigen::AngleAxisd(30.0 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                                   Eigen::AngleAxisd(20.0 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                                   Eigen::AngleAxisd(10.0 * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_LT((rotation_from_rpy_deg(rpy) - expected).norm(), 1e-12);
}

TEST(MeshLoader, ObjWithMtlTexturePlacedByPoseAndScale) {
  TempDir dir;
  const cv::Mat tex = coded_texture(4, 2);
  cv::imwrite(dir.path("tex.png"), tex);
  dir.write("quad.mtl", "newmtl coded\nKd 0.5 0.6 0.7\nmap_Kd tex.png\n");
  const BimModelSettings s = placed(dir.write("quad.obj", quad_obj("quad.mtl", "coded")));
  const BimModel model = load_bim_model(s);

  ASSERT_EQ(model.meshes.size(), 1U);
  EXPECT_EQ(model.triangle_count, 2U);
  const render::Mesh& m = model.meshes[0];
  EXPECT_EQ(m.name, "quad");
  ASSERT_EQ(m.positions_m.size(), m.uvs.size());
  EXPECT_LT((m.albedo_rgb - Eigen::Vector3f(0.5F, 0.6F, 0.7F)).norm(), 1e-6);
  ASSERT_EQ(m.texture_bgr.size(), tex.size());
  EXPECT_EQ(cv::norm(m.texture_bgr, tex, cv::NORM_INF), 0.0);

  // Every model corner lands at T_world_model * (scale * p); bounds hold exactly those corners.
  const Eigen::Vector3d corners[4] = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}};
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& c : corners) {
    const Eigen::Vector3d w = world_of(s, c);
    box.extend(w);
    double best = 1e9;
    for (const Eigen::Vector3f& p : m.positions_m) best = std::min(best, (p.cast<double>() - w).norm());
    EXPECT_LT(best, kTol_m) << c.transpose();
  }
  EXPECT_LT((model.bounds_world_m.min() - box.min()).norm(), kTol_m);
  EXPECT_LT((model.bounds_world_m.max() - box.max()).norm(), kTol_m);

  // Texture orientation: near the model's top-left corner (OBJ v = 1) the texture's top-left texel,
  // near the bottom-right one its bottom-right texel.
  const auto uv_tl = uv_at(m, world_of(s, {0.1, 0.9, 0.0}));
  ASSERT_TRUE(uv_tl);
  EXPECT_NEAR(uv_tl->x(), 0.05, 1e-5);
  EXPECT_NEAR(uv_tl->y(), 0.1, 1e-5);
  EXPECT_EQ(texel_at(m.texture_bgr, *uv_tl), tex.at<cv::Vec3b>(0, 0));
  const auto uv_br = uv_at(m, world_of(s, {1.9, 0.1, 0.0}));
  ASSERT_TRUE(uv_br);
  EXPECT_EQ(texel_at(m.texture_bgr, *uv_br), tex.at<cv::Vec3b>(1, 3));
}

TEST(MeshLoader, ObjTexturePathWithBackslashesAndSubdirectory) {
  TempDir dir;
  std::filesystem::create_directories(dir.path("maps"));
  cv::imwrite(dir.path("maps/tex.png"), coded_texture(4, 2));
  dir.write("quad.mtl", "newmtl coded\nKd 1 1 1\nmap_Kd maps\\tex.png\n");
  const BimModel model = load_bim_model(placed(dir.write("quad.obj", quad_obj("quad.mtl", "coded"))));
  EXPECT_EQ(model.meshes.at(0).texture_bgr.cols, 4);
}

TEST(MeshLoader, OneMeshPerMaterialAndObject) {
  TempDir dir;
  dir.write("two.mtl", "newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n");
  const std::string obj =
      "mtllib two.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\n"
      "o left\nusemtl red\nf 1 2 3\no right\nusemtl blue\nf 1 3 4\nf 1 4 5\n";
  BimModelSettings s;
  s.file = dir.write("two.obj", obj);
  const BimModel model = load_bim_model(s);
  ASSERT_EQ(model.meshes.size(), 2U);
  EXPECT_EQ(model.triangle_count, 3U);
  const render::Mesh* left = find_mesh(model, "left");
  const render::Mesh* right = find_mesh(model, "right");
  ASSERT_TRUE(left && right);
  EXPECT_EQ(left->indices.size(), 3U);
  EXPECT_EQ(right->indices.size(), 6U);
  EXPECT_LT((left->albedo_rgb - Eigen::Vector3f(1, 0, 0)).norm(), 1e-6);
  EXPECT_LT((right->albedo_rgb - Eigen::Vector3f(0, 0, 1)).norm(), 1e-6);
  EXPECT_TRUE(left->texture_bgr.empty());
}

TEST(MeshLoader, AsciiPlyPolygonIsTriangulated) {
  TempDir dir;
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
  BimModelSettings s = placed(dir.write("quad.ply", ply));
  const BimModel model = load_bim_model(s);
  EXPECT_EQ(model.triangle_count, 2U);
  EXPECT_LT((model.bounds_world_m.min() - (world_of(s, {0, 0, 0})
                                               .cwiseMin(world_of(s, {1, 1, 0}))
                                               .cwiseMin(world_of(s, {1, 0, 0}))
                                               .cwiseMin(world_of(s, {0, 1, 0}))))
                .norm(),
            kTol_m);
  // Counter-clockwise seen from +z: the sampled normals are the placed +z.
  const ModelCloud cloud = sample_model_cloud(model, 0.02, 3);
  const Eigen::Vector3d up = s.T_world_model().linear() * Eigen::Vector3d::UnitZ();
  ASSERT_FALSE(cloud.normals.empty());
  for (const Eigen::Vector3f& n : cloud.normals) EXPECT_LT((n.cast<double>() - up).norm(), 1e-5);
}

TEST(MeshLoader, AsciiStlTetrahedronHasOutwardNormals) {
  TempDir dir;
  const Eigen::Vector3d v[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};  // counter-clockwise from outside
  std::string stl = "solid tet\n";
  for (const auto& f : faces) {
    stl += "facet normal 0 0 0\n outer loop\n";
    for (int k : f)
      stl += "  vertex " + std::to_string(v[k].x()) + " " + std::to_string(v[k].y()) + " " + std::to_string(v[k].z()) +
             "\n";
    stl += " endloop\nendfacet\n";
  }
  stl += "endsolid tet\n";
  BimModelSettings s = placed(dir.write("tet.stl", stl));
  const BimModel model = load_bim_model(s);
  EXPECT_EQ(model.triangle_count, 4U);
  const Eigen::Vector3d centroid = world_of(s, {0.25, 0.25, 0.25});
  const ModelCloud cloud = sample_model_cloud(model, 0.01, 5);
  ASSERT_GT(cloud.points_m.size(), 50U);
  for (std::size_t i = 0; i < cloud.points_m.size(); ++i) {
    EXPECT_NEAR(cloud.normals[i].norm(), 1.0F, 1e-6F);
    EXPECT_GT(cloud.normals[i].cast<double>().dot(cloud.points_m[i].cast<double>() - centroid), 0.0);
  }
}

// glTF 2.0 quad: positions, uvs (glTF: t = 0 is the image's top row), indices in one buffer.
std::string gltf_quad(const std::string& image_uri, const std::string& node_extra) {
  std::string buf;
  const float pos[4][3] = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}};
  const float uv[4][2] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  const std::uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
  for (const auto& p : pos)
    for (float c : p) append_raw(buf, c);
  for (const auto& t : uv)
    for (float c : t) append_raw(buf, c);
  for (std::uint16_t i : idx) append_raw(buf, i);
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
  "nodes": [{"name": "quad_node", "mesh": 0)" +
         node_extra + R"(}],
  "meshes": [{"name": "quad", "primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
  "materials": [{"name": "coded", "pbrMetallicRoughness": {"baseColorFactor": [0.25, 0.5, 1.0, 1.0], "baseColorTexture": {"index": 0}}}],
  "textures": [{"source": 0}],
  "images": [{"uri": ")" +
         image_uri + R"("}],
  "buffers": [{"byteLength": )" +
         std::to_string(buf.size()) + R"(, "uri": "data:application/octet-stream;base64,)" + base64(buf) + R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 32},
                  {"buffer": 0, "byteOffset": 80, "byteLength": 12}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [2, 1, 0]},
                {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
                {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}]})";
}

void expect_gltf_quad(const BimModelSettings& s, const cv::Mat& tex) {
  const BimModel model = load_bim_model(s);
  ASSERT_EQ(model.meshes.size(), 1U);
  EXPECT_EQ(model.triangle_count, 2U);
  const render::Mesh& m = model.meshes[0];
  EXPECT_EQ(m.name, "quad_node");
  EXPECT_LT((m.albedo_rgb - Eigen::Vector3f(0.25F, 0.5F, 1.0F)).norm(), 1e-6);
  ASSERT_EQ(m.texture_bgr.size(), tex.size());
  EXPECT_EQ(cv::norm(m.texture_bgr, tex, cv::NORM_INF), 0.0);
  const auto uv_tl = uv_at(m, world_of(s, {0.1, 0.9, 0.0}));
  ASSERT_TRUE(uv_tl);
  EXPECT_NEAR(uv_tl->y(), 0.1, 1e-5);
  EXPECT_EQ(texel_at(m.texture_bgr, *uv_tl), tex.at<cv::Vec3b>(0, 0));
  const auto uv_br = uv_at(m, world_of(s, {1.9, 0.1, 0.0}));
  ASSERT_TRUE(uv_br);
  EXPECT_EQ(texel_at(m.texture_bgr, *uv_br), tex.at<cv::Vec3b>(1, 3));
}

TEST(MeshLoader, GltfWithExternalTexture) {
  TempDir dir;
  const cv::Mat tex = coded_texture(4, 2);
  cv::imwrite(dir.path("tex.png"), tex);
  expect_gltf_quad(placed(dir.write("quad.gltf", gltf_quad("tex.png", ""))), tex);
}

TEST(MeshLoader, GltfWithEmbeddedTexture) {
  TempDir dir;
  const cv::Mat tex = coded_texture(4, 2);
  const std::string uri = "data:image/png;base64," + base64(png_bytes(tex));
  expect_gltf_quad(placed(dir.write("quad.gltf", gltf_quad(uri, ""))), tex);
}

// The same quad as a GLB: one BIN chunk holds geometry and the PNG (image by bufferView).
std::string glb_quad(const std::string& png) {
  std::string bin;
  const float pos[4][3] = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}};
  const float uv[4][2] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  const std::uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
  for (const auto& p : pos)
    for (float c : p) append_raw(bin, c);
  for (const auto& t : uv)
    for (float c : t) append_raw(bin, c);
  for (std::uint16_t i : idx) append_raw(bin, i);
  bin += std::string(4 - bin.size() % 4, '\0');  // 92 → 96: the image view starts aligned
  const std::size_t image_offset = bin.size();
  bin += png;
  while (bin.size() % 4 != 0) bin += '\0';
  std::string json = R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
  "nodes": [{"name": "quad_node", "mesh": 0}],
  "meshes": [{"name": "quad", "primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
  "materials": [{"name": "coded", "pbrMetallicRoughness": {"baseColorFactor": [0.25, 0.5, 1.0, 1.0], "baseColorTexture": {"index": 0}}}],
  "textures": [{"source": 0}],
  "images": [{"bufferView": 3, "mimeType": "image/png"}],
  "buffers": [{"byteLength": )" +
                     std::to_string(bin.size()) + R"(}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 32},
                  {"buffer": 0, "byteOffset": 80, "byteLength": 12},
                  {"buffer": 0, "byteOffset": )" +
                     std::to_string(image_offset) + R"(, "byteLength": )" + std::to_string(png.size()) + R"(}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [2, 1, 0]},
                {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
                {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}]})";
  while (json.size() % 4 != 0) json += ' ';
  std::string glb = "glTF";
  append_raw(glb, std::uint32_t{2});
  append_raw(glb, static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  append_raw(glb, static_cast<std::uint32_t>(json.size()));
  append_raw(glb, std::uint32_t{0x4E4F534A});  // "JSON"
  glb += json;
  append_raw(glb, static_cast<std::uint32_t>(bin.size()));
  append_raw(glb, std::uint32_t{0x004E4942});  // "BIN\0"
  glb += bin;
  return glb;
}

TEST(MeshLoader, GlbWithEmbeddedTexture) {
  TempDir dir;
  const cv::Mat tex = coded_texture(4, 2);
  expect_gltf_quad(placed(dir.write("quad.glb", glb_quad(png_bytes(tex)))), tex);
}

TEST(MeshLoader, MirroringNodeKeepsFrontFaces) {
  TempDir dir;
  const cv::Mat tex = coded_texture(4, 2);
  cv::imwrite(dir.path("tex.png"), tex);
  BimModelSettings s;
  s.file = dir.write("mirrored.gltf", gltf_quad("tex.png", R"(, "translation": [0, 0, 5], "scale": [-1, 1, 1])"));
  const BimModel model = load_bim_model(s);
  EXPECT_NEAR(model.bounds_world_m.min().x(), -2.0, kTol_m);
  EXPECT_NEAR(model.bounds_world_m.max().z(), 5.0, kTol_m);
  const ModelCloud cloud = sample_model_cloud(model, 0.05, 1);
  ASSERT_FALSE(cloud.normals.empty());
  for (const Eigen::Vector3f& n : cloud.normals) EXPECT_LT((n - Eigen::Vector3f::UnitZ()).norm(), 1e-6F);
}

// ---- errors ----

TEST(MeshLoaderErrors, MissingFile) {
  BimModelSettings s;
  s.file = "/nonexistent/dir/model.obj";
  expect_throw_with<std::runtime_error>([&] { load_bim_model(s); }, {"/nonexistent/dir/model.obj", "does not exist"});
}

TEST(MeshLoaderErrors, MissingMaterialLibrary) {
  TempDir dir;
  BimModelSettings s;
  s.file = dir.write("quad.obj", quad_obj("gone.mtl", "coded"));
  expect_throw_with<std::runtime_error>([&] { load_bim_model(s); }, {"quad.obj", "gone.mtl", "not found"});
}

TEST(MeshLoaderErrors, MissingTexture) {
  TempDir dir;
  dir.write("quad.mtl", "newmtl coded\nKd 1 1 1\nmap_Kd plan.png\n");
  BimModelSettings s;
  s.file = dir.write("quad.obj", quad_obj("quad.mtl", "coded"));
  expect_throw_with<std::runtime_error>([&] { load_bim_model(s); }, {"quad.obj", "coded", "plan.png", "not found"});
}

TEST(MeshLoaderErrors, UndecodableTexture) {
  TempDir dir;
  dir.write("plan.png", "this is not a PNG");
  dir.write("quad.mtl", "newmtl coded\nKd 1 1 1\nmap_Kd plan.png\n");
  BimModelSettings s;
  s.file = dir.write("quad.obj", quad_obj("quad.mtl", "coded"));
  expect_throw_with<std::runtime_error>([&] { load_bim_model(s); }, {"quad.obj", "plan.png", "cannot be decoded"});
}

TEST(MeshLoaderErrors, CorruptFiles) {
  TempDir dir;
  BimModelSettings s;
  // Binary STL announcing 1000 triangles and holding none.
  std::string stl(80, ' ');
  append_raw(stl, std::uint32_t{1000});
  s.file = dir.write("short.stl", stl);
  expect_throw_with<std::runtime_error>([&] { load_bim_model(s); }, {"short.stl", "Assimp cannot read"});
  s.file = dir.write("broken.gltf", R"({"asset": {"version": "2.0"}, "meshes": [)");
  expect_throw_with<std::runtime_error>([&] { load_bim_model(s); }, {"broken.gltf", "Assimp cannot read"});
  s.file = dir.write("bad_index.obj", "v 0 0 0\nv 1 0 0\nf 1 2 7\n");
  expect_throw_with<std::runtime_error>([&] { load_bim_model(s); }, {"bad_index.obj", "index out of range"});
  s.file = dir.write("random.glb", "glTF\x02\x00\x00\x00garbage garbage garbage");
  expect_throw_with<std::runtime_error>([&] { load_bim_model(s); }, {"random.glb", "Assimp cannot read"});
}

TEST(MeshLoaderErrors, OnlyLinesOrPointsHaveNoFaces) {
  TempDir dir;
  BimModelSettings s;
  s.file = dir.write("lines.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nl 1 2 3\n");
  expect_throw_with<std::runtime_error>([&] { load_bim_model(s); }, {"lines.obj", "no triangle faces"});
  s.file = dir.write("points.ply",
                     "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                     "end_header\n0 0 0\n1 0 0\n0 1 0\n");
  expect_throw_with<std::runtime_error>([&] { load_bim_model(s); }, {"points.ply", "no triangle faces", "3 points"});
}

TEST(MeshLoaderErrors, NonFiniteVertex) {
  TempDir dir;
  std::string stl(80, ' ');
  append_raw(stl, std::uint32_t{1});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float tri[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, nan, 1, 0};
  for (float f : tri) append_raw(stl, f);
  append_raw(stl, std::uint16_t{0});
  BimModelSettings s;
  s.file = dir.write("nan.stl", stl);
  expect_throw_with<std::runtime_error>([&] { load_bim_model(s); }, {"nan.stl", "not finite"});
}

TEST(MeshLoaderErrors, AbsurdScaleAndPose) {
  TempDir dir;
  cv::imwrite(dir.path("tex.png"), coded_texture(4, 2));
  dir.write("quad.mtl", "newmtl coded\nmap_Kd tex.png\n");
  BimModelSettings s = placed(dir.write("quad.obj", quad_obj("quad.mtl", "coded")));
  for (double bad : {0.0, -1.0, 1e9}) {
    BimModelSettings b = s;
    b.scale = bad;
    expect_throw_with<std::invalid_argument>([&] { load_bim_model(b); },
                                             {"quad.obj", "scale = ", "must be [0.0001, 10000]"});
  }
  BimModelSettings nan_scale = s;
  nan_scale.scale = std::numeric_limits<double>::quiet_NaN();
  expect_throw_with<std::invalid_argument>([&] { load_bim_model(nan_scale); },
                                           {"quad.obj", "scale = nan: must be a number"});
  BimModelSettings nan_pose = s;
  nan_pose.translation_m.y() = std::numeric_limits<double>::quiet_NaN();
  nan_pose.rotation_rpy_deg.z() = std::numeric_limits<double>::infinity();
  expect_throw_with<std::invalid_argument>([&] { load_bim_model(nan_pose); },
                                           {"translation_m = [1.0, nan, 3.0]: must be a number, not NaN",
                                            "rotation_rpy_deg = [10.0, 20.0, inf]: must be finite"});
  // Within the scale range but the placed model is 20 km or 0.2 mm long: a unit mistake.
  BimModelSettings huge = s;
  huge.scale = 1e4;
  expect_throw_with<std::invalid_argument>([&] { load_bim_model(huge); }, {"quad.obj", "extent", "units"});
  BimModelSettings tiny = s;
  tiny.scale = 1e-4;
  expect_throw_with<std::invalid_argument>([&] { load_bim_model(tiny); }, {"quad.obj", "extent"});
  BimModelSettings spacing = s;
  spacing.sample_spacing_m = 1e-4;
  expect_throw_with<std::invalid_argument>([&] { load_bim_model(spacing); }, {"sample_spacing_m"});
  EXPECT_THROW(load_mesh_file(s.file, Eigen::Isometry3d::Identity(), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace mpar::bim::test

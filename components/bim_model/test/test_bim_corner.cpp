// SPDX-License-Identifier: Apache-2.0
// The shipped as-planned BIM of the corner scene (params/bim_corner.yaml, params/bim/) against the
// simulated scene it describes (params/scene_corner.yaml, read by sim_rig): the tracker registers
// depth clouds of the sim to this model, so their surfaces must coincide.
#include <mpar/bim_model/bim_model_file.hpp>
#include <mpar/bim_model/mesh_loader.hpp>
#include <mpar/bim_model/model_cloud.hpp>
#include <mpar/bim_model/surface_query.hpp>
#include <mpar/renderer/renderer.hpp>
#include <mpar/sim_rig/scene.hpp>
#include <mpar/sim_rig/scene_geometry.hpp>

#include "corner_generator.hpp"
#include "test_support.hpp"

#include <fstream>
#include <iterator>

namespace mpar::bim::test {
namespace {

const std::string kParams = MPAR_PARAMS_DIR;

std::string read_text(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class BimCorner : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    file_ = new BimModelFile(load_bim_model_file(kParams + "/bim_corner.yaml"));
    model_ = new BimModel(load_bim_model(file_->model));
    scene_ = new sim_rig::SceneDescription(sim_rig::load_scene(kParams + "/scene_corner.yaml"));
    // The scene's solid surfaces (tags are decals lying on a wall).
    for (render::Mesh& m : sim_rig::build_scene_meshes(*scene_)) {
      if (m.decal_layer == 0) scene_meshes_.push_back(std::move(m));
    }
  }
  static void TearDownTestSuite() {
    delete file_;
    delete model_;
    delete scene_;
    scene_meshes_.clear();
  }
  static BimModelFile* file_;
  static BimModel* model_;
  static sim_rig::SceneDescription* scene_;
  static std::vector<render::Mesh> scene_meshes_;
};
BimModelFile* BimCorner::file_ = nullptr;
BimModel* BimCorner::model_ = nullptr;
sim_rig::SceneDescription* BimCorner::scene_ = nullptr;
std::vector<render::Mesh> BimCorner::scene_meshes_;

TEST_F(BimCorner, ParameterFileLoads) {
  EXPECT_EQ(file_->name, "corner");
  EXPECT_EQ(file_->model.file, kParams + "/bim/corner.obj");
  EXPECT_EQ(file_->model.scale, 1.0);
  // 3+ drill points per plane, grids on each plane, polylines crossing plane edges.
  for (const char* plane : {"wall_a", "wall_b", "floor"}) {
    int points = 0, grid_lines = 0;
    for (const PlannedPoint& p : file_->planned.points) points += p.surface == plane ? 1 : 0;
    for (const PlannedPolyline& l : file_->planned.polylines) grid_lines += l.surface == plane ? 1 : 0;
    EXPECT_GE(points, 3) << plane;
    EXPECT_GE(grid_lines, 8) << plane;
  }
}

TEST_F(BimCorner, ModelHasTheScenesObjects) {
  std::vector<std::string> expected;
  for (const auto& p : scene_->planes) expected.push_back(p.name);
  for (const auto& b : scene_->boxes) expected.push_back(b.name);
  for (const auto& c : scene_->cylinders) expected.push_back(c.name);
  ASSERT_EQ(model_->meshes.size(), expected.size());
  std::size_t triangles = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(model_->meshes[i].name, expected[i]);
    EXPECT_EQ(model_->meshes[i].indices.size(), scene_meshes_[i].indices.size()) << expected[i];
    triangles += scene_meshes_[i].indices.size() / 3;
  }
  EXPECT_EQ(model_->triangle_count, triangles);
  // Planes carry the plan texture; objects their scene albedo.
  for (std::size_t i = 0; i < scene_->planes.size(); ++i) EXPECT_FALSE(model_->meshes[i].texture_bgr.empty());
  const render::Mesh& box = model_->meshes[scene_->planes.size()];
  EXPECT_LT((box.albedo_rgb - scene_->boxes[0].albedo_rgb.cast<float>()).norm(), 1e-6F);
}

TEST_F(BimCorner, BoundsEqualTheScenes) {
  Eigen::AlignedBox3d scene_bounds;
  for (const render::Mesh& m : scene_meshes_) {
    for (const Eigen::Vector3f& p : m.positions_m) scene_bounds.extend(p.cast<double>());
  }
  EXPECT_LT((model_->bounds_world_m.min() - scene_bounds.min()).norm(), 1e-6);
  EXPECT_LT((model_->bounds_world_m.max() - scene_bounds.max()).norm(), 1e-6);
  EXPECT_LT((model_->bounds_world_m.max() - Eigen::Vector3d(1.5, 1.5, 1.2)).norm(), 1e-6);
}

TEST_F(BimCorner, SurfacesCoincideWithTheSimulatedScene) {
  // Samples of each scene surface lie on the model and samples of the model on the scene, both
  // within 1 µm (float vertices): same planes, boxes and cylinder facets.
  BimModel scene_as_model;
  scene_as_model.meshes = scene_meshes_;
  const ModelCloud from_scene = sample_mesh_cloud(scene_meshes_, 0.02, 1);
  const ModelCloud from_model = sample_model_cloud(*model_, 0.02, 1);
  ASSERT_GT(from_scene.points_m.size(), 10000U);
  EXPECT_NEAR(static_cast<double>(from_model.points_m.size()), static_cast<double>(from_scene.points_m.size()),
              0.01 * from_scene.points_m.size());
  double worst = 0.0;
  for (const Eigen::Vector3f& p : from_scene.points_m) {
    worst = std::max(worst, closest_surface_point(*model_, p.cast<double>())->distance_m);
  }
  EXPECT_LT(worst, 1e-6);
  worst = 0.0;
  for (const Eigen::Vector3f& p : from_model.points_m) {
    worst = std::max(worst, closest_surface_point(scene_as_model, p.cast<double>())->distance_m);
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_NEAR(surface_area_m2(model_->meshes), surface_area_m2(scene_meshes_), 1e-6);
}

TEST_F(BimCorner, NormalsFaceOutOfTheSolidsAndIntoTheRoom) {
  const Eigen::Vector3d room_inside(0.75, 0.75, 0.6);
  for (const render::Mesh& m : model_->meshes) {
    const ModelCloud c = sample_mesh_cloud({m}, 0.05, 2);
    ASSERT_FALSE(c.points_m.empty()) << m.name;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3f& p : m.positions_m) centre += p.cast<double>();
    centre /= static_cast<double>(m.positions_m.size());
    const bool is_plane = m.positions_m.size() == 4;
    for (std::size_t i = 0; i < c.points_m.size(); ++i) {
      const Eigen::Vector3d p = c.points_m[i].cast<double>(), n = c.normals[i].cast<double>();
      if (is_plane) {
        EXPECT_GT(n.dot(room_inside - p), 0.0) << m.name;
      } else {
        EXPECT_GT(n.dot(p - centre), 0.0) << m.name;
      }
    }
  }
}

TEST_F(BimCorner, PlannedFeaturesLieOnTheModelAndOffTheTag) {
  const auto v = planned_feature_violations(file_->planned, *model_, 1e-6);
  EXPECT_TRUE(v.empty()) << v.front();
  const auto corners = sim_rig::tag_world_corners(scene_->tags.items.at(0));
  const Eigen::Vector3d tag_centre = scene_->tags.items[0].centre_m;
  const double tag_half = 0.5 * (corners[2] - corners[0]).norm();
  for (const PlannedPoint& p : file_->planned.points) EXPECT_GT((p.position_m - tag_centre).norm(), tag_half + 0.03);
}

TEST_F(BimCorner, TextureShowsEachDrillPointWhereItIsPlanned) {
  for (const PlannedPoint& p : file_->planned.points) {
    const render::Mesh* mesh = nullptr;
    for (const render::Mesh& m : model_->meshes) mesh = m.name == p.surface ? &m : mesh;
    ASSERT_NE(mesh, nullptr) << p.name;
    const auto uv = uv_at(*mesh, p.position_m);
    ASSERT_TRUE(uv) << p.name;
    const cv::Vec3b texel = texel_at(mesh->texture_bgr, *uv);  // the cross's centre: red
    EXPECT_GT(texel[2], 200) << p.name;
    EXPECT_LT(texel[1], 60) << p.name;
    // 1 cm away diagonally, between the cross arms and inside its circle: background.
    const auto off =
        uv_at(*mesh, p.position_m + 0.007 * (mesh->positions_m[1] - mesh->positions_m[0]).cast<double>().normalized() +
                         0.007 * (mesh->positions_m[3] - mesh->positions_m[0]).cast<double>().normalized());
    ASSERT_TRUE(off) << p.name;
    EXPECT_LT(texel_at(mesh->texture_bgr, *off)[2], 60) << p.name;
  }
  // A grid line's midpoint is green.
  for (const PlannedPolyline& l : file_->planned.polylines) {
    if (l.surface.empty() || l.name.rfind("grid_", 0) != 0) continue;
    const render::Mesh* mesh = nullptr;
    for (const render::Mesh& m : model_->meshes) mesh = m.name == l.surface ? &m : mesh;
    const auto uv = uv_at(*mesh, 0.5 * (l.points_m[0] + l.points_m[1]));
    ASSERT_TRUE(uv) << l.name;
    EXPECT_GT(texel_at(mesh->texture_bgr, *uv)[1], 120) << l.name;
  }
}

// Through the renderer the projection generator will use: the BIM's depth equals the sim scene's
// depth, and drill points show red where the camera projects them.
TEST_F(BimCorner, RendersLikeTheSceneWithThePlanInPlace) {
  render::Renderer renderer;
  render::PinholeIntrinsics K;
  K.fx = K.fy = 600.0;
  K.cx = 399.5;
  K.cy = 299.5;
  K.width = 800;
  K.height = 600;
  const Eigen::Isometry3d T_world_camera =
      render::look_at({2.2, 2.2, 1.8}, {0.6, 0.6, 0.3}, Eigen::Vector3d::UnitZ());  // sees the walls' points
  // The floor's drill points stand between the boxes: they are checked from above.
  const Eigen::Isometry3d T_world_top = render::look_at({1.5, 1.5, 2.6}, {0.5, 0.5, 0.3}, Eigen::Vector3d::UnitZ());
  render::Lighting light;
  light.ambient = 1.0;
  renderer.set_projector_enabled(false);
  for (const render::Mesh& m : model_->meshes) renderer.add_mesh(m);
  const render::RenderOutput bim = renderer.render(K, T_world_camera.inverse(), light, true, true);
  const render::RenderOutput top = renderer.render(K, T_world_top.inverse(), light, true, true);

  render::Renderer scene_renderer;
  scene_renderer.set_projector_enabled(false);
  for (const render::Mesh& m : scene_meshes_) scene_renderer.add_mesh(m);
  const render::RenderOutput sim = scene_renderer.render(K, T_world_camera.inverse(), light, false, true);
  int both = 0, differ = 0;
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const float a = bim.depth_m.at<float>(v, u), b = sim.depth_m.at<float>(v, u);
      if (std::isnan(a) != std::isnan(b)) ++differ;
      if (std::isnan(a) || std::isnan(b)) continue;
      ++both;
      differ += std::abs(a - b) > 1e-4F ? 1 : 0;
    }
  }
  EXPECT_GT(both, K.width * K.height / 3);  // the corner fills ~46 % of the view
  EXPECT_EQ(differ, 0);

  int seen = 0;
  for (const PlannedPoint& p : file_->planned.points) {
    const bool floor = p.surface == "floor";
    const render::RenderOutput& view = floor ? top : bim;
    const Eigen::Vector3d p_camera = (floor ? T_world_top : T_world_camera).inverse() * p.position_m;
    const auto uv = render::project(K, p_camera);
    ASSERT_TRUE(uv) << p.name;
    const int u = static_cast<int>(std::lround(uv->x())), v = static_cast<int>(std::lround(uv->y()));
    ASSERT_TRUE(u >= 0 && v >= 0 && u < K.width && v < K.height) << p.name;
    EXPECT_NEAR(view.depth_m.at<float>(v, u), p_camera.z(), 2e-3) << p.name << " hidden";
    ++seen;
    const cv::Vec3b px = view.colour_bgr.at<cv::Vec3b>(v, u);
    EXPECT_GT(px[2], 100) << p.name;
    EXPECT_GT(px[2], px[1] + 50) << p.name;
  }
  EXPECT_EQ(seen, 12);
}

TEST_F(BimCorner, ShippedFilesAreWhatTheGeneratorWrites) {
  const corner::CornerBimFiles fresh = corner::generate_corner_bim(kParams + "/scene_corner.yaml");
  EXPECT_EQ(fresh.obj_text, read_text(kParams + "/bim/corner.obj")) << "regenerate: see components/bim_model/README.md";
  EXPECT_EQ(fresh.mtl_text, read_text(kParams + "/bim/corner.mtl"));
  EXPECT_EQ(fresh.yaml_text, read_text(kParams + "/bim_corner.yaml"));
  const cv::Mat shipped = cv::imread(kParams + "/bim/corner_plan.png", cv::IMREAD_COLOR);
  ASSERT_EQ(shipped.size(), fresh.texture_bgr.size());
  EXPECT_EQ(cv::norm(shipped, fresh.texture_bgr, cv::NORM_INF), 0.0);
  EXPECT_LT(std::filesystem::file_size(kParams + "/bim/corner_plan.png"), 300U * 1024U);
}

TEST(BimCornerGenerator, RejectsAScenePlanDoesNotFit) {
  TempDir dir;
  std::string scene = read_text(kParams + "/scene_corner.yaml");
  scene.replace(scene.find("size_m: [1.5, 1.2]"), 18, "size_m: [0.5, 1.2]");  // wall_a shrunk
  const std::string file = dir.write("scene.yaml", scene);
  expect_throw_with<std::invalid_argument>([&] { corner::generate_corner_bim(file); },
                                           {"scene.yaml", "does not fit", "lies on no plane named wall_a"});
  const std::string unknown = dir.write("unknown.yaml", read_text(kParams + "/scene_corner.yaml") + "lights: []\n");
  expect_throw_with<std::invalid_argument>([&] { corner::generate_corner_bim(unknown); }, {"lights: unknown key"});
}

TEST(BimCornerConventions, RotationMatchesSimRig) {
  for (const Eigen::Vector3d& rpy :
       {Eigen::Vector3d(10, -20, 35), Eigen::Vector3d(0, 0, -35), Eigen::Vector3d(90, 45, 180)}) {
    EXPECT_LT((rotation_from_rpy_deg(rpy) - sim_rig::rotation_from_rpy_deg(rpy)).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace mpar::bim::test

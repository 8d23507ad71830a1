// SPDX-License-Identifier: Apache-2.0
#include <mpar/sim_rig/scene.hpp>
#include <mpar/sim_rig/scene_geometry.hpp>
#include <mpar/sim_rig/tag_family.hpp>

#include "test_support.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

namespace mpar::sim_rig {
namespace {

using test::invalid_argument_message;
using test::params_file;
using test::read_text;
using test::replaced;
using test::TempDir;

TEST(SceneFiles, PlanarWallHasTags0To13OnThePlaneZ0) {
  const SceneDescription s = load_scene(params_file("scene_planar_wall.yaml"));
  EXPECT_EQ(s.name, "planar_wall");
  const auto map = tag_map(s);
  ASSERT_EQ(map.size(), 14U);
  int expected_id = 0;
  for (const auto& [id, corners] : map) {
    EXPECT_EQ(id, expected_id++);
    for (const auto& c : corners) EXPECT_EQ(c.z(), 0.0);
    // apriltag order: bottom-left, bottom-right, top-right, top-left; wall x right, y up.
    EXPECT_NEAR(corners[1].x() - corners[0].x(), 0.10, 1e-12);
    EXPECT_NEAR(corners[3].y() - corners[0].y(), 0.10, 1e-12);
    EXPECT_NEAR((corners[2] - corners[1]).y(), 0.10, 1e-12);
  }
  EXPECT_FALSE(build_scene_meshes(s).empty());
}

TEST(SceneFiles, CornerAndCheckerboardLoad) {
  const SceneDescription corner = load_scene(params_file("scene_corner.yaml"));
  EXPECT_EQ(corner.planes.size(), 3U);
  EXPECT_EQ(corner.boxes.size(), 2U);
  EXPECT_EQ(corner.cylinders.size(), 2U);
  ASSERT_EQ(corner.tags.items.size(), 1U);
  // The three planes are mutually perpendicular.
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = i + 1; j < 3; ++j) {
      const Eigen::Vector3d ni = corner.planes[i].x_axis.cross(corner.planes[i].y_axis);
      const Eigen::Vector3d nj = corner.planes[j].x_axis.cross(corner.planes[j].y_axis);
      EXPECT_NEAR(ni.dot(nj), 0.0, 1e-12);
    }
  }
  const SceneDescription board = load_scene(params_file("scene_checkerboard.yaml"));
  ASSERT_EQ(board.checkerboards.size(), 1U);
  const auto corners = checkerboard_inner_corners(board.checkerboards[0]);
  ASSERT_EQ(corners.size(), 9U * 6U);
  EXPECT_NEAR(corners[0].x(), -0.16, 1e-12);
  EXPECT_NEAR(corners[0].y(), 0.10, 1e-12);
  EXPECT_NEAR(corners[1].x() - corners[0].x(), 0.04, 1e-12);
  EXPECT_NEAR(corners[9].y() - corners[0].y(), -0.04, 1e-12);
}

TEST(SceneFiles, TagTextureFollowsTheFamilyLayout) {
  const cv::Mat tag = draw_tag("tag36h11", 0, 1);
  ASSERT_EQ(tag.rows, 10);
  // White quiet zone, black border ring.
  EXPECT_EQ(tag.at<uchar>(0, 0), 255);
  EXPECT_EQ(tag.at<uchar>(1, 1), 0);
  EXPECT_EQ(tag.at<uchar>(8, 5), 0);
  EXPECT_THROW(draw_tag("tag36h11", 587, 4), std::invalid_argument);
  EXPECT_THROW(draw_tag("tag99h1", 0, 4), std::invalid_argument);
}

struct BadScene {
  const char* what;
  const char* from;
  const char* to;
  const char* expected_key;
  const char* expected_rule;
};

TEST(SceneFiles, BadFilesFailNamingFileAndKey) {
  const std::string good = read_text(params_file("scene_planar_wall.yaml"));
  const BadScene cases[] = {
      {"missing key", "name: planar_wall\n", "", "name", "missing required key"},
      {"unknown key", "    albedo_rgb: [0.85, 0.85, 0.85]\n", "    albedo_rgb: [0.85, 0.85, 0.85]\n    colour: red\n",
       "planes[0].colour", "unknown key"},
      {"unknown tag family", "family: tag36h11", "family: tag36h12", "tags.family", "unknown tag family 'tag36h12'"},
      {"negative size", "size_m: [4.0, 2.6]", "size_m: [-4.0, 2.6]", "planes[0].size_m", "must be > 0"},
      {"duplicate id", "{id: 13,", "{id: 12,", "tags.items[13].id", "duplicate tag id 12"},
      {"id out of range", "{id: 13,", "{id: 600,", "tags.items[13].id", "must be in [0, 586]"},
      {"wrong type", "size_m: 0.10 ", "size_m: big ", "tags.size_m", "expected a number"},
      {"missing mesh file", "tags:\n", "meshes:\n  - {name: statue, file: meshes/statue_missing.obj}\ntags:\n",
       "meshes[0].file", "mesh file does not exist"},
  };
  TempDir dir;
  for (const BadScene& c : cases) {
    const std::string file = dir.write("scene.yaml", replaced(good, c.from, c.to));
    const std::string msg = invalid_argument_message([&] { load_scene(file); });
    EXPECT_NE(msg.find(file), std::string::npos) << c.what << ": " << msg;
    EXPECT_NE(msg.find(c.expected_key), std::string::npos) << c.what << ": " << msg;
    EXPECT_NE(msg.find(c.expected_rule), std::string::npos) << c.what << ": " << msg;
  }
}

TEST(SceneFiles, AllProblemsAreReportedAtOnce) {
  TempDir dir;
  const std::string file =
      dir.write("scene.yaml", "name: x\nplanes:\n  - {name: w, centre_m: [0, 0], size_m: [1, -1], shiny: 1}\n");
  const std::string msg = invalid_argument_message([&] { load_scene(file); });
  EXPECT_NE(msg.find("planes[0].centre_m: expected 3 numbers"), std::string::npos) << msg;
  EXPECT_NE(msg.find("planes[0].shiny: unknown key"), std::string::npos) << msg;
  EXPECT_NE(msg.find("planes[0].size_m: both sizes must be > 0"), std::string::npos) << msg;
}

TEST(SceneFiles, MissingOrMalformedFile) {
  TempDir dir;
  const std::string missing = (dir.path() / "nope.yaml").string();
  EXPECT_NE(invalid_argument_message([&] { load_scene(missing); }).find(missing + ": <root>: file does not exist"),
            std::string::npos);
  const std::string broken = dir.write("broken.yaml", "name: [unclosed\n");
  EXPECT_NE(invalid_argument_message([&] { load_scene(broken); }).find("malformed YAML"), std::string::npos);
  const std::string empty = dir.write("empty.yaml", "");
  EXPECT_NE(invalid_argument_message([&] { load_scene(empty); }).find("must be a map"), std::string::npos);
}

TEST(SceneFiles, MeshFileIsLoadedRelativeToTheSceneAndRayCast) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "meshes");
  // A 0.2 m square in the z = 0.5 plane made of two triangles.
  dir.write("meshes/square.obj", "v -0.1 -0.1 0\nv 0.1 -0.1 0\nv 0.1 0.1 0\nv -0.1 0.1 0\nf 1 2 3\nf 1 3 4\n");
  const std::string file = dir.write(
      "scene.yaml", "name: m\nmeshes:\n  - {name: square, file: meshes/square.obj, translation_m: [0, 0, 0.5]}\n");
  const SceneDescription s = load_scene(file);
  ASSERT_EQ(s.meshes.size(), 1U);
  EXPECT_EQ(build_scene_meshes(s).front().indices.size(), 6U);
  const RayCaster caster(s);
  const auto hit = caster.cast({0.05, 0.02, 2.0}, {0, 0, -1});
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->point_world.z(), 0.5, 1e-12);
  EXPECT_EQ(hit->surface, "square");
  EXPECT_FALSE(caster.cast({0.15, 0.0, 2.0}, {0, 0, -1}).has_value());
}

// The pose estimator is given params/tag_map_wall.yaml; the rendered poster must be exactly that
// map (its tag frames are x right, y up, z out of the wall; corners in apriltag order).
TEST(SceneFiles, PlanarWallMatchesTheTagMapThePipelineIsGiven) {
  const auto scene_map = tag_map(load_scene(params_file("scene_planar_wall.yaml")));
  const YAML::Node tags = YAML::LoadFile(params_file("tag_map_wall.yaml"))["tag_map"]["tags"];
  ASSERT_TRUE(tags.IsSequence());
  ASSERT_EQ(tags.size(), scene_map.size());
  for (const auto& t : tags) {
    const int id = t["id"].as<int>();
    ASSERT_EQ(scene_map.count(id), 1U) << "id " << id;
    const auto p = t["position_m"].as<std::vector<double>>();
    const auto q = t["orientation_xyzw"].as<std::vector<double>>();
    const double h = 0.5 * t["size_m"].as<double>();
    const Eigen::Matrix3d R = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
    const Eigen::Vector3d c(p[0], p[1], p[2]);
    const Eigen::Vector3d expected[4] = {c + R * Eigen::Vector3d(-h, -h, 0), c + R * Eigen::Vector3d(h, -h, 0),
                                         c + R * Eigen::Vector3d(h, h, 0), c + R * Eigen::Vector3d(-h, h, 0)};
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR((scene_map.at(id)[static_cast<std::size_t>(k)] - expected[k]).norm(), 0.0, 1e-9)
          << "id " << id << " corner " << k;
    }
  }
}

}  // namespace
}  // namespace mpar::sim_rig

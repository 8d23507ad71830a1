// SPDX-License-Identifier: Apache-2.0
#include <mpar/bim_model/bim_model_file.hpp>
#include <mpar/bim_model/surface_query.hpp>

#include "test_support.hpp"

namespace mpar::bim::test {
namespace {

// A 1 m × 1 m wall in the model's x–z plane (y = 0, front −y... counter-clockwise seen from −y).
constexpr const char* kWallObj = "o wall\nv 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nf 1 2 3 4\n";

std::string good_yaml(const std::string& extra_model = "", const std::string& extra_root = "") {
  return "name: lab\n"
         "model:\n"
         "  file: models/wall.obj\n"
         "  translation_m: [0.5, 0.0, 0.0]\n"
         "  rotation_rpy_deg: [0.0, 0.0, 0.0]\n"
         "  scale: 1.0\n"
         "  sample_spacing_m: 0.02\n"
         "  sample_seed: 9\n" +
         extra_model +
         "planned:\n"
         "  points:\n"
         "    - {name: drill_1, position_m: [0.75, 0.0, 0.5], surface: wall}\n"
         "    - {name: drill_2, position_m: [1.25, 0.0, 0.25], colour_rgb: [0.0, 0.0, 1.0]}\n"
         "  polylines:\n"
         "    - {name: line_1, surface: wall, points_m: [[0.6, 0.0, 0.1], [1.4, 0.0, 0.1], [1.4, 0.0, 0.9]]}\n"
         "    - {name: box_1, closed: true, colour_rgb: [1, 0, 0],\n"
         "       points_m: [[0.6, 0, 0.6], [0.8, 0, 0.6], [0.8, 0, 0.8], [0.6, 0, 0.8]]}\n" +
         extra_root;
}

class BimModelFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::filesystem::create_directories(dir_.path("models"));
    dir_.write("models/wall.obj", kWallObj);
  }
  TempDir dir_;
};

TEST_F(BimModelFileTest, ReadsEveryKeyAndResolvesTheModelPath) {
  const std::string yaml = dir_.write("bim.yaml", good_yaml());
  const BimModelFile f = load_bim_model_file(yaml);
  EXPECT_EQ(f.source_file, yaml);
  EXPECT_EQ(f.name, "lab");
  EXPECT_EQ(f.model.file, dir_.path("models/wall.obj"));
  EXPECT_EQ(f.model.translation_m, Eigen::Vector3d(0.5, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(f.model.sample_spacing_m, 0.02);
  EXPECT_EQ(f.model.sample_seed, 9U);
  ASSERT_EQ(f.planned.points.size(), 2U);
  EXPECT_EQ(f.planned.points[0].surface, "wall");
  EXPECT_EQ(f.planned.points[0].colour_rgb, Eigen::Vector3d(1, 0, 0));  // default red
  EXPECT_EQ(f.planned.points[1].colour_rgb, Eigen::Vector3d(0, 0, 1));
  ASSERT_EQ(f.planned.polylines.size(), 2U);
  EXPECT_EQ(f.planned.polylines[0].points_m.size(), 3U);
  EXPECT_FALSE(f.planned.polylines[0].closed);
  EXPECT_TRUE(f.planned.polylines[1].closed);
  EXPECT_EQ(f.planned.polylines[0].colour_rgb, Eigen::Vector3d(0, 1, 0));  // default green

  const BimModel model = load_bim_model(f.model);
  EXPECT_EQ(model.triangle_count, 2U);
  EXPECT_TRUE(planned_feature_violations(f.planned, model, 1e-6).empty());
}

TEST_F(BimModelFileTest, FeaturesOffTheSurfaceAreReported) {
  BimModelFile f = load_bim_model_file(dir_.write("bim.yaml", good_yaml()));
  const BimModel model = load_bim_model(f.model);
  f.planned.points[0].position_m.y() = 0.003;    // 3 mm in front of the wall
  f.planned.points[1].surface = "ceiling";       // no such mesh
  f.planned.polylines[0].points_m[2].x() = 1.6;  // the second segment leaves the wall
  const auto v = planned_feature_violations(f.planned, model, 1e-6);
  ASSERT_EQ(v.size(), 3U);
  EXPECT_NE(v[0].find("drill_1"), std::string::npos);
  EXPECT_NE(v[0].find("0.003 m off"), std::string::npos);
  EXPECT_NE(v[1].find("no surface named 'ceiling'"), std::string::npos);
  EXPECT_NE(v[2].find("line_1) segment 1"), std::string::npos);
  // The closed box's last segment is checked too.
  f = load_bim_model_file(dir_.path("bim.yaml"));
  f.planned.polylines[1].points_m[3] = {0.6, 0.0, 1.2};
  const auto closed = planned_feature_violations(f.planned, model, 1e-6);
  ASSERT_FALSE(closed.empty());
  EXPECT_NE(closed.back().find("box_1) segment 3"), std::string::npos);
}

TEST_F(BimModelFileTest, ClosestSurfacePoint) {
  const BimModel model = load_bim_model(load_bim_model_file(dir_.write("bim.yaml", good_yaml())).model);
  const auto hit = closest_surface_point(model, {1.0, 0.2, 0.5});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance_m, 0.2, 1e-7);
  EXPECT_LT((hit->point_m - Eigen::Vector3d(1.0, 0.0, 0.5)).norm(), 1e-7);
  EXPECT_EQ(hit->surface, "wall");
  const auto corner = closest_surface_point(model, {2.0, -1.0, 2.0});  // beyond the top-right corner
  ASSERT_TRUE(corner);
  EXPECT_LT((corner->point_m - Eigen::Vector3d(1.5, 0.0, 1.0)).norm(), 1e-7);
  EXPECT_FALSE(closest_surface_point(model, {0, 0, 0}, "ceiling"));
}

TEST_F(BimModelFileTest, UnknownKeysAreErrorsNamingFileAndKey) {
  const std::string yaml = dir_.write("bim.yaml", good_yaml("  colour: red\n", "extras: 1\n"));
  expect_throw_with<std::invalid_argument>([&] { load_bim_model_file(yaml); },
                                           {yaml, "model.colour: unknown key", "extras: unknown key", "2 problems"});
  const std::string in_point =
      dir_.write("p.yaml", good_yaml() + "    - {name: x, points_m: [[0, 0, 0], [1, 0, 0]], width_px: 3}\n");
  expect_throw_with<std::invalid_argument>([&] { load_bim_model_file(in_point); },
                                           {"planned.polylines[2].width_px: unknown key"});
}

TEST_F(BimModelFileTest, MissingMistypedAndBadValuesAllReported) {
  std::string text = good_yaml();
  text.replace(text.find("  scale: 1.0\n"), 13, "  scale: huge\n");
  text.replace(text.find("  sample_seed: 9\n"), 17, "");
  text.replace(text.find("[0.5, 0.0, 0.0]"), 15, "[.nan, 0.0, 0.0]");
  text.replace(text.find("name: drill_2"), 13, "name: drill_1");
  text.replace(text.find("[0.0, 0.0, 1.0]"), 15, "[0.0, 0.0, 2.0]");
  text += "    - {name: lonely, points_m: [[0, 0, 0]]}\n";
  const std::string yaml = dir_.write("bad.yaml", text);
  expect_throw_with<std::invalid_argument>(
      [&] { load_bim_model_file(yaml); },
      {yaml, "model.scale: expected a number (got 'huge')", "model.sample_seed: missing required key",
       "model.translation_m[0]: expected a finite number", "planned.points[1].name: duplicate feature name 'drill_1'",
       "planned.points[1].colour_rgb: each channel must be in [0, 1]",
       "planned.polylines[2].points_m: a polyline needs at least 2 points"});
}

TEST_F(BimModelFileTest, RuleViolationsAndMissingModel) {
  std::string text = good_yaml();
  text.replace(text.find("  scale: 1.0\n"), 13, "  scale: 0\n");
  text.replace(text.find("  sample_spacing_m: 0.02\n"), 25, "  sample_spacing_m: 2.0\n");
  text.replace(text.find("models/wall.obj"), 15, "models/none.obj");
  const std::string yaml = dir_.write("bad.yaml", text);
  expect_throw_with<std::invalid_argument>(
      [&] { load_bim_model_file(yaml); },
      {yaml, "model.scale = 0.0: must be [0.0001, 10000]", "model.sample_spacing_m = 2.0: must be (0.0005, 0.5] m",
       "model.file: model file does not exist"});
}

TEST_F(BimModelFileTest, MissingFileAndMalformedYaml) {
  expect_throw_with<std::invalid_argument>([&] { load_bim_model_file(dir_.path("none.yaml")); },
                                           {"none.yaml", "does not exist"});
  const std::string broken = dir_.write("broken.yaml", "name: [unclosed\n");
  expect_throw_with<std::invalid_argument>([&] { load_bim_model_file(broken); }, {"broken.yaml", "malformed YAML"});
  const std::string list = dir_.write("list.yaml", "- 1\n- 2\n");
  expect_throw_with<std::invalid_argument>([&] { load_bim_model_file(list); }, {"list.yaml", "must be a map"});
  const std::string empty = dir_.write("empty.yaml", "name: x\n");
  expect_throw_with<std::invalid_argument>([&] { load_bim_model_file(empty); },
                                           {"model: missing required key", "planned: missing required key"});
}

}  // namespace
}  // namespace mpar::bim::test

// SPDX-License-Identifier: Apache-2.0
// The surfaces file: the shipped ones load, and every rule is refused with the file, key and rule.
#include <gtest/gtest.h>

#include <filesystem>

#include <mpar/projection_check/check_settings.hpp>

namespace mpar::projection_check {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    parse_check_surfaces(yaml, "test.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(CheckSurfaces, EveryShippedFileLoads) {
  int n = 0;
  for (const auto& f : std::filesystem::directory_iterator(std::string(MPAR_PARAMS_DIR) + "/check")) {
    SCOPED_TRACE(f.path().string());
    const auto surfaces = load_check_surfaces(f.path().string());
    EXPECT_FALSE(surfaces.empty());
    ++n;
  }
  EXPECT_GE(n, 1);
}

TEST(CheckSurfaces, WallFileHasTheDotsAndTheProjectedTag) {
  const auto s = load_check_surfaces(std::string(MPAR_PARAMS_DIR) + "/check/surfaces_wall.yaml");
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].name, "wall");
  EXPECT_EQ(s[0].mapping, SurfaceMapping::homography);
  EXPECT_EQ(s[0].dots.rows * s[0].dots.cols, 14);
  EXPECT_TRUE(s[0].has_tag);
  EXPECT_EQ(s[0].tag.id, 20);
  EXPECT_TRUE(s[0].T_world_surface.isApprox(Eigen::Isometry3d::Identity()));
}

TEST(CheckSurfaces, RayCastSurfaceTakesItsPose) {
  const auto s = parse_check_surfaces(
      "surfaces:\n  - name: floor\n    mapping: ray_cast\n"
      "    T_world_surface: {translation_m: [0.1, 0.2, 0.3], rotation_rpy_deg: [90, 0, 0]}\n"
      "    dots: {rows: 2, cols: 2, width_m: 0.2, height_m: 0.2}\n",
      "test.yaml");
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].mapping, SurfaceMapping::ray_cast);
  EXPECT_NEAR(s[0].T_world_surface.translation().y(), 0.2, 1e-12);
  EXPECT_NEAR(s[0].T_world_surface.linear()(2, 1), 1.0, 1e-12);  // Rx(90): y -> z
  EXPECT_FALSE(s[0].has_tag);
}

TEST(CheckSurfaces, RefusesWithFileKeyAndRule) {
  const std::string dots = "    dots: {rows: 2, cols: 2, width_m: 0.2, height_m: 0.2}\n";
  EXPECT_NE(error_of("surfaces: []\n").find("test.yaml: surfaces: must be a non-empty list"), std::string::npos);
  EXPECT_NE(error_of("surfaces:\n  - name: w\n    colour: red\n" + dots).find("surfaces[0].colour"), std::string::npos);
  EXPECT_NE(error_of("surfaces:\n  - name: ''\n" + dots).find("surfaces[0].name: must not be empty"),
            std::string::npos);
  EXPECT_NE(error_of("surfaces:\n  - name: w\n    mapping: guess\n" + dots).find("must be homography or ray_cast"),
            std::string::npos);
  EXPECT_NE(error_of("surfaces:\n  - name: w\n").find("surfaces[0].dots: required"), std::string::npos);
  EXPECT_NE(
      error_of("surfaces:\n  - name: w\n    dots: {rows: 1, cols: 2, width_m: 0.2, height_m: 0.2}\n").find("rows = 1"),
      std::string::npos);
  EXPECT_NE(error_of("surfaces:\n  - name: w\n    dots: {rows: 2, cols: 2, width_m: wide, height_m: 0.2}\n")
                .find("surfaces[0].dots.width_m: must be a double"),
            std::string::npos);
  EXPECT_NE(
      error_of("surfaces:\n  - name: w\n    dots: {rows: 2, cols: 2, depth_m: 1}\n").find("dots.depth_m: unknown key"),
      std::string::npos);
  EXPECT_NE(error_of("surfaces:\n  - name: w\n" + dots + "  - name: w\n" + dots).find("'w' is used twice"),
            std::string::npos);
  EXPECT_NE(
      error_of(
          "surfaces:\n  - name: w\n    T_world_surface: {translation_m: [0, 0, 1], rotation_rpy_deg: [0, 0, 0]}\n" +
          dots)
          .find("a homography surface is the tag map's plane"),
      std::string::npos);
  EXPECT_NE(error_of("surfaces:\n  - name: w\n" + dots + "    projected_tag: {id: -3}\n").find("projected_tag"),
            std::string::npos);
}

}  // namespace
}  // namespace mpar::projection_check

// SPDX-License-Identifier: Apache-2.0
#include <mpar/bim_model/model_cloud.hpp>

#include "test_support.hpp"

#include <cmath>

namespace mpar::bim::test {
namespace {

// An n × n grid of cells (2 triangles each) covering [0, side]² in z = 0, counter-clockwise from +z.
render::Mesh grid_quad(double side_m, int n, bool flip = false) {
  render::Mesh m;
  m.name = "grid";
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      m.positions_m.emplace_back(static_cast<float>(side_m * i / n), static_cast<float>(side_m * j / n), 0.0F);
      m.uvs.emplace_back(0.0F, 0.0F);
    }
  }
  auto id = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const std::uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      const std::uint32_t ccw[6] = {a, b, c, a, c, d};
      const std::uint32_t cw[6] = {a, c, b, a, d, c};
      for (int k = 0; k < 6; ++k) m.indices.push_back(flip ? cw[k] : ccw[k]);
    }
  }
  return m;
}

// Points per 0.1 m × 0.1 m bin of the unit square.
std::vector<int> bin_counts(const ModelCloud& c) {
  std::vector<int> bins(100, 0);
  for (const Eigen::Vector3f& p : c.points_m) {
    const int i = std::min(9, static_cast<int>(p.x() * 10.0F));
    const int j = std::min(9, static_cast<int>(p.y() * 10.0F));
    ++bins[j * 10 + i];
  }
  return bins;
}

TEST(ModelCloud, DensityOnOneSquareMetreAtOneCentimetre) {
  for (int n : {1, 10}) {  // 2 triangles, and 200 triangles that must share one lattice
    const std::vector<render::Mesh> meshes{grid_quad(1.0, n)};
    EXPECT_NEAR(surface_area_m2(meshes), 1.0, 1e-9);
    const ModelCloud c = sample_mesh_cloud(meshes, 0.01, 42);
    ASSERT_EQ(c.points_m.size(), c.normals.size());
    // Expected 10000 (1 m² / 1 cm²); the brief allows ±10 %, stratification gives far less.
    EXPECT_NEAR(static_cast<double>(c.points_m.size()), 10000.0, 100.0) << "n = " << n;
    // Even: every 10 cm × 10 cm bin holds 100 ± 15.
    for (int count : bin_counts(c)) EXPECT_NEAR(count, 100, 15) << "n = " << n;
    for (std::size_t i = 0; i < c.points_m.size(); ++i) {
      const Eigen::Vector3f& p = c.points_m[i];
      EXPECT_TRUE(p.x() >= 0.0F && p.x() <= 1.0F && p.y() >= 0.0F && p.y() <= 1.0F);
      EXPECT_NEAR(p.z(), 0.0F, 1e-7F);
      EXPECT_LT((c.normals[i] - Eigen::Vector3f::UnitZ()).norm(), 1e-6F);
    }
  }
}

TEST(ModelCloud, NoNearDuplicatesAcrossSharedEdges) {
  // A stratified lattice puts at most a few point pairs closer than a fifth of the spacing; two
  // independent per-triangle lattices would double up along every shared diagonal.
  const ModelCloud c = sample_mesh_cloud({grid_quad(0.5, 10)}, 0.01, 7);
  int close_pairs = 0;
  std::vector<std::vector<std::size_t>> cells(50 * 50);
  for (std::size_t i = 0; i < c.points_m.size(); ++i) {
    const int x = std::min(49, static_cast<int>(c.points_m[i].x() / 0.01F));
    const int y = std::min(49, static_cast<int>(c.points_m[i].y() / 0.01F));
    cells[y * 50 + x].push_back(i);
  }
  for (std::size_t i = 0; i < c.points_m.size(); ++i) {
    const int x = std::min(49, static_cast<int>(c.points_m[i].x() / 0.01F));
    const int y = std::min(49, static_cast<int>(c.points_m[i].y() / 0.01F));
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (x + dx < 0 || x + dx >= 50 || y + dy < 0 || y + dy >= 50) continue;
        for (std::size_t j : cells[(y + dy) * 50 + x + dx]) {
          if (j > i && (c.points_m[i] - c.points_m[j]).norm() < 0.002F) ++close_pairs;
        }
      }
    }
  }
  // Uniform jitter: P(two neighbours closer than 0.2 s) ≈ 4 · π·0.04/4 / ... ≈ 1–2 % of points.
  EXPECT_LT(close_pairs, static_cast<int>(0.03 * c.points_m.size()));
}

TEST(ModelCloud, NormalsFollowTheWinding) {
  const ModelCloud c = sample_mesh_cloud({grid_quad(0.3, 3, true)}, 0.01, 1);
  ASSERT_GT(c.normals.size(), 800U);
  for (const Eigen::Vector3f& n : c.normals) EXPECT_LT((n + Eigen::Vector3f::UnitZ()).norm(), 1e-6F);
}

TEST(ModelCloud, CylinderFacetsDensity) {
  // 96 thin facets (≈ 4 mm wide at 1 cm spacing) plus caps: count follows the area.
  const render::Mesh cyl = render::make_cylinder("c", {0, 0, 0}, {0, 0, 1}, 0.06, 0.35, 96);
  const double area = surface_area_m2({cyl});
  EXPECT_NEAR(area, 2 * M_PI * 0.06 * 0.35 + 2 * M_PI * 0.06 * 0.06, 0.002);
  const ModelCloud c = sample_mesh_cloud({cyl}, 0.005, 9);
  EXPECT_NEAR(static_cast<double>(c.points_m.size()), area / 25e-6, 0.03 * area / 25e-6);
  for (std::size_t i = 0; i < c.points_m.size(); ++i) {
    EXPECT_NEAR(c.normals[i].norm(), 1.0F, 1e-6F);
    EXPECT_LE(std::hypot(c.points_m[i].x(), c.points_m[i].y()), 0.06F + 1e-6F);
  }
}

TEST(ModelCloud, GentlyCurvedSurfaceKeepsItsDensity) {
  // A quarter cylinder (r = 1 m, 0.5 m high) of 4000 facets 0.0225° apart: neighbours pass the
  // coplanarity test, yet the whole strip is not flat.
  render::Mesh m;
  const int n = 4000;
  for (int i = 0; i <= n; ++i) {
    const double phi = 0.5 * M_PI * i / n;
    for (double z : {0.0, 0.5}) {
      m.positions_m.emplace_back(static_cast<float>(std::cos(phi)), static_cast<float>(std::sin(phi)),
                                 static_cast<float>(z));
      m.uvs.emplace_back(0.0F, 0.0F);
    }
  }
  for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(n); ++i) {
    const std::uint32_t b0 = 2 * i, t0 = 2 * i + 1, b1 = 2 * i + 2, t1 = 2 * i + 3;
    for (std::uint32_t k : {b0, b1, t1, b0, t1, t0}) m.indices.push_back(k);
  }
  const double area = surface_area_m2({m});
  EXPECT_NEAR(area, 0.25 * M_PI, 1e-4);
  const ModelCloud c = sample_mesh_cloud({m}, 0.01, 4);
  EXPECT_NEAR(static_cast<double>(c.points_m.size()), area / 1e-4, 0.02 * area / 1e-4);
  for (std::size_t i = 0; i < c.points_m.size(); ++i) {
    const Eigen::Vector3d p = c.points_m[i].cast<double>();
    EXPECT_NEAR(std::hypot(p.x(), p.y()), 1.0, 1e-6);
    EXPECT_GT(c.normals[i].cast<double>().dot(Eigen::Vector3d(p.x(), p.y(), 0.0)), 0.999);  // outward
  }
}

TEST(ModelCloud, DeterministicForASeed) {
  const std::vector<render::Mesh> meshes{
      grid_quad(1.0, 4), render::make_box("b", {2, 0, 0.5}, Eigen::Matrix3d::Identity(), {0.3, 0.2, 0.1})};
  const ModelCloud a = sample_mesh_cloud(meshes, 0.02, 123);
  const ModelCloud b = sample_mesh_cloud(meshes, 0.02, 123);
  const ModelCloud other = sample_mesh_cloud(meshes, 0.02, 124);
  ASSERT_EQ(a.points_m.size(), b.points_m.size());
  for (std::size_t i = 0; i < a.points_m.size(); ++i) {
    EXPECT_EQ(a.points_m[i], b.points_m[i]);
    EXPECT_EQ(a.normals[i], b.normals[i]);
  }
  std::size_t same = 0;
  for (std::size_t i = 0; i < std::min(a.points_m.size(), other.points_m.size()); ++i) {
    same += a.points_m[i] == other.points_m[i] ? 1 : 0;
  }
  EXPECT_LT(same, a.points_m.size() / 100);
}

TEST(ModelCloud, RejectsBadSpacingAndHugeClouds) {
  const std::vector<render::Mesh> meshes{grid_quad(1.0, 1)};
  for (double bad : {0.0, 5e-4, 0.6, -0.01, std::nan("")}) {
    expect_throw_with<std::invalid_argument>([&] { sample_mesh_cloud(meshes, bad, 1); }, {"spacing_m"});
  }
  const std::vector<render::Mesh> big{grid_quad(100.0, 1)};  // 1e4 m² at 1 mm = 1e10 points
  expect_throw_with<std::invalid_argument>([&] { sample_mesh_cloud(big, 0.001, 1); }, {"exceed"});
}

}  // namespace
}  // namespace mpar::bim::test

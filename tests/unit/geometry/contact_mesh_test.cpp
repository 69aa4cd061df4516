// SPDX-License-Identifier: MIT
#include "stirdem/geometry/contact_mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "support/meshes.hpp"

namespace stirdem {
namespace {

// The unit cube [0, 1]^3, faces out.
SurfaceMesh cube() {
  return test::box_mesh({0, 0, 0}, {1, 1, 1});
}

// The exact signed distance of the unit cube.
double cube_distance(const Vec3& x) {
  const Vec3 q{std::abs(x.x - 0.5) - 0.5, std::abs(x.y - 0.5) - 0.5, std::abs(x.z - 0.5) - 0.5};
  const Vec3 out{std::max(q.x, 0.0), std::max(q.y, 0.0), std::max(q.z, 0.0)};
  return norm(out) + std::min(std::max({q.x, q.y, q.z}), 0.0);
}

TEST(ClosestOnTriangle, NamesTheVoronoiRegion) {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  auto at = [&](Vec3 x) { return closest_on_triangle(x, a, b, c); };
  EXPECT_EQ(at({0.2, 0.2, 1}).feature, Feature::face);
  EXPECT_LT(norm(at({0.2, 0.2, 1}).point_m - Vec3{0.2, 0.2, 0}), 1e-15);
  EXPECT_EQ(at({-1, -1, 0.3}).feature, Feature::vertex0);
  EXPECT_EQ(at({2, -0.1, 0}).feature, Feature::vertex1);
  EXPECT_EQ(at({-0.1, 2, 0}).feature, Feature::vertex2);
  EXPECT_EQ(at({0.5, -1, 0}).feature, Feature::edge0);
  EXPECT_NEAR(at({0.5, -1, 0}).point_m.x, 0.5, 1e-15);
  EXPECT_EQ(at({1, 1, 0}).feature, Feature::edge1);
  EXPECT_NEAR(at({1, 1, 0}).point_m.x, 0.5, 1e-15);
  EXPECT_EQ(at({-1, 0.5, 0}).feature, Feature::edge2);
}

TEST(ContactMesh, CubeIsClosedAndItsDistanceExact) {
  const ContactMesh m(cube());
  EXPECT_EQ(m.facets(), 12u);
  EXPECT_TRUE(m.topology().closed());
  EXPECT_EQ(m.topology().flipped_edges, 0u);
  EXPECT_EQ(m.topology().components, 1u);
  EXPECT_NEAR(m.signed_volume_m3(), 1.0, 1e-14);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 2.0);
  for (int k = 0; k < 2000; ++k) {
    const Vec3 x{u(rng), u(rng), u(rng)};
    const ContactMesh::FacetQuery q = m.query(x);
    ASSERT_NEAR(q.distance_m, cube_distance(x), 1e-12) << x.x << " " << x.y << " " << x.z;
    ASSERT_NEAR(norm(q.point_m + q.normal * q.distance_m - x), 0.0, 1e-12);
  }
}

TEST(ContactMesh, FacetsWithinAreTheBruteForceOnes) {
  SurfaceMesh fine;
  // A sphere of 20 x 40 quads: many facets, many cells.
  const int nt = 20, np = 40;
  fine.points_m.push_back({0, 0, -1});
  for (int i = 1; i < nt; ++i)
    for (int j = 0; j < np; ++j) {
      const double th = M_PI * i / nt, ph = 2 * M_PI * j / np;
      fine.points_m.push_back(
          {std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), -std::cos(th)});
    }
  fine.points_m.push_back({0, 0, 1});
  const auto ring = [&](int i, int j) {
    return static_cast<std::uint32_t>(1 + (i - 1) * np + (j % np));
  };
  const auto top = static_cast<std::uint32_t>(fine.points_m.size() - 1);
  for (int j = 0; j < np; ++j) {
    fine.triangles.push_back({0, ring(1, j + 1), ring(1, j)});
    fine.triangles.push_back({top, ring(nt - 1, j), ring(nt - 1, j + 1)});
    for (int i = 1; i + 1 < nt; ++i) {
      fine.triangles.push_back({ring(i, j), ring(i, j + 1), ring(i + 1, j + 1)});
      fine.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i + 1, j)});
    }
  }
  const ContactMesh m(fine);
  EXPECT_TRUE(m.topology().closed());
  EXPECT_GT(m.signed_volume_m3(), 0.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.3, 1.3);
  std::vector<std::uint32_t> got;
  for (int k = 0; k < 300; ++k) {
    const Vec3 x{u(rng), u(rng), u(rng)};
    const double reach = 0.05 + 0.2 * (k % 3);
    m.facets_within(x, reach, got);
    std::vector<std::uint32_t> want;
    for (std::uint32_t f = 0; f < m.facets(); ++f)
      if (std::abs(m.query_facet(x, f).distance_m) < reach) want.push_back(f);
    ASSERT_EQ(got, want);
  }
}

TEST(ContactMesh, WeldsAndFindsFeatures) {
  // Two triangles that share an edge only once their vertices are welded.
  SurfaceMesh two;
  two.points_m = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 1e-13}, {1, 1, 0}, {0, 1, 0}};
  two.triangles = {{0, 1, 2}, {3, 4, 5}};
  EXPECT_EQ(ContactMesh(two).topology().boundary_edges, 6u);
  const ContactMesh welded(two, 1e-9);
  EXPECT_EQ(welded.vertices_m().size(), 4u);
  EXPECT_EQ(welded.topology().boundary_edges, 4u);
  EXPECT_TRUE(welded.share_vertex(0, 1));
  // The shared edge is edge1 (vertex 1 to vertex 2) of the first triangle.
  EXPECT_TRUE(welded.feature_on(0, Feature::edge1, 1));
  EXPECT_FALSE(welded.feature_on(0, Feature::edge0, 1));
  EXPECT_TRUE(welded.feature_on(0, Feature::vertex2, 1));
  EXPECT_FALSE(welded.feature_on(0, Feature::face, 1));
}

TEST(MeshProblem, NamesTheTriangle) {
  SurfaceMesh m = cube();
  EXPECT_EQ(mesh_problem(m), "");
  m.triangles[4] = {1, 1, 2};
  EXPECT_NE(mesh_problem(m).find("triangle 5 has no area"), std::string::npos);
  m = cube();
  m.points_m[3].y = std::nan("");
  EXPECT_NE(mesh_problem(m).find("vertex 4"), std::string::npos);
  m = cube();
  m.triangles[0][0] = 99;
  EXPECT_NE(mesh_problem(m).find("triangle 1 names vertex 100"), std::string::npos);
  EXPECT_EQ(mesh_problem(SurfaceMesh{}), "it has no triangles");
}

}  // namespace
}  // namespace stirdem

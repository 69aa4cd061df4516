// SPDX-License-Identifier: MIT
// The shapes drawn as triangles: every vertex lies on the surface the contacts see (at any angle
// of the group), the faces look toward the particles, and the areas and volumes are the exact
// ones of the polygons of so many segments, converging on the analytic shapes.

#include <gtest/gtest.h>

#include <cmath>

#include "stirdem/core/constants.hpp"
#include "stirdem/geometry/stirred_mill.hpp"
#include "stirdem/geometry/surface_mesh.hpp"

namespace stirdem {
namespace {

Tessellation box_of(double half, int segments) {
  Tessellation t;
  t.box = {{-half, -half, -half}, {half, half, half}};
  t.segments = segments;
  return t;
}

// Signed volume by the divergence theorem: positive when the faces look outward.
double enclosed_volume(const SurfaceMesh& m) {
  double v = 0.0;
  for (const auto& t : m.triangles)
    v += dot(m.points_m[t[0]], cross(m.points_m[t[1]], m.points_m[t[2]])) / 6.0;
  return v;
}

Vec3 face_normal(const SurfaceMesh& m, const std::array<std::uint32_t, 3>& t) {
  return cross(m.points_m[t[1]] - m.points_m[t[0]], m.points_m[t[2]] - m.points_m[t[0]]);
}

TEST(SurfaceMesh, VerticesLieOnTheTurnedShapeAtEveryAngle) {
  StirredMill mill;
  mill.chamber_diameter_m = 0.1;
  mill.chamber_height_m = 0.12;
  mill.shaft_diameter_m = 0.02;
  mill.shaft_length_m = 0.1;
  mill.pin_count = 3;
  mill.pin_diameter_m = 0.008;
  mill.pin_length_m = 0.03;
  mill.first_pin_from_top_m = 0.03;
  mill.pin_spacing_m = 0.02;
  mill.speed_rpm = 300;
  ASSERT_EQ(stirred_mill_problem(mill), "");
  const MillGeometry g = build_stirred_mill(mill);
  const Tessellation t = stirred_mill_tessellation(mill);
  for (const double angle : {0.0, 0.7, 2.9}) {
    for (const Shape& s : g.shapes) {
      const ShapeGroup* group =
          s.group >= 0 ? &g.groups[static_cast<std::size_t>(s.group)] : nullptr;
      PlacedShape placed(s, group);
      placed.set_angle(angle);
      SurfaceMesh m = tessellate(s.geometry, t);
      if (group != nullptr) m = turned(std::move(m), *group, angle);
      ASSERT_GT(m.triangles.size(), 10u) << s.name;
      for (const Vec3& x : m.points_m)
        ASSERT_NEAR(placed.query(x).distance_m, 0.0, 1e-15) << s.name << " at " << angle;
      // Each face looks toward the side the particles are on (the query's normal there).
      for (const auto& tri : m.triangles) {
        const Vec3 c = (m.points_m[tri[0]] + m.points_m[tri[1]] + m.points_m[tri[2]]) / 3.0;
        const Vec3 n = face_normal(m, tri);
        if (norm(n) < 1e-14) continue;
        EXPECT_GT(dot(n, placed.query(c).normal), 0.0) << s.name;
      }
    }
  }
}

TEST(SurfaceMesh, MillFloorAndWallAreTheChambersPolygons) {
  const int n = 48;
  const double r = 0.05, h = 0.12;
  Tessellation t;
  t.box = {{-r, -r, 0.0}, {r, r, h}};
  t.shells.push_back({{0, 0, 0}, {0, 0, 1}, r});
  t.segments = n;
  // The inscribed n-gon of the chamber: area n r^2 sin(2 pi / n) / 2, perimeter 2 n r sin(pi / n).
  const SurfaceMesh floor = tessellate(Plane{{0, 0, 0}, {0, 0, 1}}, t);
  EXPECT_NEAR(floor.area_m2(), 0.5 * n * r * r * std::sin(2 * pi / n), 1e-15);
  const SurfaceMesh wall = tessellate(CylinderShell{{0, 0, 0}, {0, 0, 1}, r}, t);
  EXPECT_NEAR(wall.area_m2(), 2 * n * r * std::sin(pi / n) * h, 1e-15);
  // A plane along the axis is cut to the chamber's width and height (a rectangle, inscribed).
  const SurfaceMesh across = tessellate(Plane{{0, 0, 0}, {1, 0, 0}}, t);
  EXPECT_NEAR(across.area_m2(), 2 * r * h, 2 * r * h * (1 - std::cos(pi / n)));
}

TEST(SurfaceMesh, CapsuleConvergesOnItsAreaAndVolumeAndTheCylinderIsAPrism) {
  const double r = 0.004, l = 0.03;
  const Capsule cap{{0, 0, 0}, {l, 0, 0}, r};
  const FiniteCylinder cyl{{0, 0, 0}, {0, 0.5 * l, 0.5 * l}, r};
  const double cap_area = 2 * pi * r * l + 4 * pi * r * r;
  const double cap_volume = pi * r * r * l + 4.0 / 3.0 * pi * r * r * r;
  const double cyl_length = l * std::sqrt(0.5);
  double last_error = 1.0;
  for (const int n : {24, 48, 96}) {
    const SurfaceMesh a = tessellate(cap, box_of(1.0, n));
    const SurfaceMesh b = tessellate(cyl, box_of(1.0, n));
    const double error = std::abs(a.area_m2() / cap_area - 1);
    EXPECT_LT(error, 4.0 / (n * n)) << n;  // (an inscribed polygon: 1 - pi^2 / (6 n^2) and less)
    EXPECT_LT(error, last_error / 3.5) << n;
    last_error = error;
    EXPECT_NEAR(enclosed_volume(a) / cap_volume, 1.0, 10.0 / (n * n)) << n;
    // The cylinder is a prism on the inscribed n-gon.
    const double end_area = 0.5 * n * r * r * std::sin(2 * pi / n);
    EXPECT_NEAR(b.area_m2(), 2 * n * r * std::sin(pi / n) * cyl_length + 2 * end_area, 1e-17) << n;
    EXPECT_NEAR(enclosed_volume(b), end_area * cyl_length, 1e-19) << n;
  }
}

TEST(SurfaceMesh, TurningAFullCircleGivesTheMeshBack) {
  ShapeGroup g;
  g.axis_point_m = {0.01, -0.02, 0};
  g.axis = normalized(Vec3{0.2, 0.1, 1.0});
  g.angular_speed_rad_s = 3;
  const SurfaceMesh m =
      tessellate(Capsule{{0.03, 0, 0.01}, {0.05, 0.01, 0.02}, 0.004}, box_of(1, 32));
  const SurfaceMesh back = turned(m, g, 2 * pi);
  ASSERT_EQ(back.points_m.size(), m.points_m.size());
  for (std::size_t k = 0; k < m.points_m.size(); ++k)
    EXPECT_NEAR(norm(back.points_m[k] - m.points_m[k]), 0.0, 1e-16);
}

}  // namespace
}  // namespace stirdem

// SPDX-License-Identifier: MIT
// Closed-form checks of the shapes' signed distances and normals, and of moving shapes.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "stirdem/core/constants.hpp"
#include "stirdem/geometry/shape.hpp"

namespace stirdem {
namespace {

void expect_vec(const Vec3& a, const Vec3& b, double tol = 1e-12) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(Shapes, Plane) {
  const Plane floor{{0, 0, 1}, {0, 0, 1}};
  const SurfaceQuery q = query_surface(floor, {3, -2, 1.25});
  EXPECT_DOUBLE_EQ(q.distance_m, 0.25);
  expect_vec(q.normal, {0, 0, 1});
  EXPECT_DOUBLE_EQ(query_surface(floor, {0, 0, 0.5}).distance_m, -0.5);
}

TEST(Shapes, CylinderShellInside) {
  const CylinderShell chamber{{0, 0, 0}, {0, 0, 1}, 0.09};
  const SurfaceQuery q = query_surface(chamber, {0.03, 0.04, 0.1});
  EXPECT_NEAR(q.distance_m, 0.09 - 0.05, 1e-15);
  expect_vec(q.normal, {-0.6, -0.8, 0});
}

TEST(Shapes, CapsuleSideAndEnd) {
  const Capsule pin{{0, 0, 0}, {1, 0, 0}, 0.1};
  SurfaceQuery q = query_surface(pin, {0.5, 0.3, 0});
  EXPECT_NEAR(q.distance_m, 0.2, 1e-15);
  expect_vec(q.normal, {0, 1, 0});
  q = query_surface(pin, {1.3, 0, 0.4});  // beyond the end: distance to the end point
  EXPECT_NEAR(q.distance_m, 0.5 - 0.1, 1e-15);
  expect_vec(q.normal, {0.6, 0, 0.8});
}

TEST(Shapes, FiniteCylinderSideEndRimInside) {
  const FiniteCylinder shaft{{0, 0, 0}, {0, 0, 2}, 0.5};
  SurfaceQuery q = query_surface(shaft, {1.5, 0, 1});  // side
  EXPECT_NEAR(q.distance_m, 1.0, 1e-15);
  expect_vec(q.normal, {1, 0, 0});
  q = query_surface(shaft, {0.2, 0, 2.7});  // flat end
  EXPECT_NEAR(q.distance_m, 0.7, 1e-15);
  expect_vec(q.normal, {0, 0, 1});
  q = query_surface(shaft, {0.5 + 0.3, 0, -0.4});  // rim
  EXPECT_NEAR(q.distance_m, 0.5, 1e-15);
  expect_vec(q.normal, {0.6, 0, -0.8});
  expect_vec(q.surface_point_m({0.8, 0, -0.4}), {0.5, 0, 0}, 1e-15);
  q = query_surface(shaft, {0.4, 0, 1.0});  // inside, nearest the side
  EXPECT_NEAR(q.distance_m, -0.1, 1e-15);
  expect_vec(q.normal, {1, 0, 0});
}

TEST(Shapes, RotatingPinFollowsItsGroup) {
  // A pin along +x turning about z at omega: after a quarter turn it lies along +y.
  const ShapeGroup stirrer{"stirrer", {0, 0, 0}, {0, 0, 1}, 2.0};
  const Shape pin{"pin", FiniteCylinder{{-0.06, 0, 0.1}, {0.06, 0, 0.1}, 0.0085}, 0, 0};
  PlacedShape placed(pin, &stirrer);
  placed.set_angle(pi / 2);
  const SurfaceQuery q = placed.query({0.02, 0.05, 0.1});
  EXPECT_NEAR(q.distance_m, 0.02 - 0.0085, 1e-14);
  expect_vec(q.normal, {1, 0, 0}, 1e-14);
  // Surface velocity omega x r.
  expect_vec(stirrer.surface_velocity_m_s({0, 0.05, 0.1}), {-0.1, 0, 0});
}

TEST(Shapes, NoSurfacePointIsFartherFromTheAxisThanTheSweepRadius) {
  // A turn of d(angle) moves every surface point by at most sweep_radius * d(angle).
  const ShapeGroup stirrer{"stirrer", {0.001, 0, 0}, {0, 0, 1}, 42.0};
  const Shape pin{"pin", FiniteCylinder{{-0.06, 0.01, 0.1}, {0.05, 0.01, 0.12}, 0.0085}, 0, 0};
  const Shape knob{"knob", Capsule{{0.01, 0.02, 0.1}, {0.03, -0.01, 0.1}, 0.004}, 0, 0};
  for (const Shape& shape : {pin, knob}) {
    PlacedShape placed(shape, &stirrer);
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(-0.1, 0.1);
    double farthest = 0.0;
    for (int k = 0; k < 20000; ++k) {
      placed.set_angle(0.001 * k);
      const Vec3 x{u(rng), u(rng), 0.11 + 0.2 * u(rng)};
      const Vec3 on_surface = placed.query(x).surface_point_m(x);
      const Vec3 d = on_surface - stirrer.axis_point_m;
      farthest = std::max(farthest, std::hypot(d.x, d.y));
    }
    EXPECT_LE(farthest, placed.sweep_radius_m() + 1e-12) << shape.name;
    // Tight for a capsule (its ends are spheres); a flat end's rim lies a little inside.
    EXPECT_GT(farthest, (shape.name == "knob" ? 0.98 : 0.9) * placed.sweep_radius_m())
        << shape.name;
  }
  const Shape shaft{"shaft", FiniteCylinder{{0.001, 0, 0}, {0.001, 0, 0.2}, 0.013}, 0, 0};
  EXPECT_EQ(PlacedShape(shaft, &stirrer).sweep_radius_m(), 0.0);  // coaxial: nothing moves
}

TEST(Shapes, CoaxialShapesAreInvariantUnderTheirRotation) {
  const ShapeGroup g{"g", {0, 0, 0}, {0, 0, 1}, 1.0};
  EXPECT_TRUE(is_invariant_under(FiniteCylinder{{0, 0, 0.04}, {0, 0, 0.224}, 0.013}, g));
  EXPECT_TRUE(is_invariant_under(CylinderShell{{0, 0, 5}, {0, 0, -1}, 0.09}, g));
  EXPECT_TRUE(is_invariant_under(Plane{{1, 2, 3}, {0, 0, 1}}, g));
  EXPECT_FALSE(is_invariant_under(FiniteCylinder{{-0.06, 0, 0.1}, {0.06, 0, 0.1}, 0.0085}, g));
}

TEST(Shapes, IsBeyondIsASafeAndTightPreTest) {
  // is_beyond(x, reach) may only say yes where the true distance is at least reach, and must say
  // yes for most of the points well away (it is the step's filter before the full query).
  const ShapeGroup stirrer{"stirrer", {0.01, -0.02, 0}, normalized(Vec3{0.1, 0.2, 1.0}), 40.0};
  const std::vector<Shape> shapes = {
      {"floor", Plane{{0, 0, -0.05}, normalized(Vec3{0.1, 0, 1})}, 0, -1},
      {"chamber", CylinderShell{{0, 0, 0}, {0, 0, 1}, 0.05}, 0, -1},
      {"pin", FiniteCylinder{{0.01, -0.02, 0.01}, {0.04, 0.0, 0.012}, 0.004}, 0, 0},
      {"rounded pin", Capsule{{0.0, 0.0, -0.01}, {-0.03, 0.01, -0.012}, 0.003}, 0, 0}};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.06, 0.06);
  for (const Shape& shape : shapes) {
    SCOPED_TRACE(shape.name);
    PlacedShape placed(shape, shape.group >= 0 ? &stirrer : nullptr);
    int far = 0, said_beyond = 0;
    for (int k = 0; k < 20000; ++k) {
      if (k % 1000 == 0) placed.set_angle(0.37 * k);
      const Vec3 x{u(rng), u(rng), u(rng)};
      const double reach = 0.003;
      const double distance = placed.query(x).distance_m;
      const bool beyond = placed.is_beyond(x, reach);
      if (beyond) {
        EXPECT_GE(distance, reach) << x.x << " " << x.y << " " << x.z;
      }
      if (distance > 2 * reach + 0.004) {  // farther than the capsule bound can miss
        ++far;
        said_beyond += beyond ? 1 : 0;
      }
    }
    EXPECT_GT(far, 1000);
    EXPECT_EQ(said_beyond, far);
  }
}

}  // namespace
}  // namespace stirdem

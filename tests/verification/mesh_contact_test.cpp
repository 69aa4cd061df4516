// SPDX-License-Identifier: MIT
// Beads against triangle meshes, each held against the analytic contact it must equal: a
// meshed plane against the plane (rolling and sliding across its edges and vertices), a
// block's convex edge against the sphere-line contact (a capsule of vanishing radius), its
// corner against the sphere-point contact (a plane normal to the approach).

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "stirdem/core/constants.hpp"
#include "stirdem/geometry/contact_mesh.hpp"
#include "stirdem/geometry/surface_mesh.hpp"
#include "support/meshes.hpp"
#include "support/scenes.hpp"

namespace stirdem {
namespace {

using test::material;

// The square [-half, half]^2 at z = 0 in n x n cells of two triangles, facing +z.
SurfaceMesh grid_plane(double half, int n) {
  SurfaceMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      m.points_m.push_back({-half + 2.0 * half * i / n, -half + 2.0 * half * j / n, 0.0});
  const auto at = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

// The block [-a, a]^2 x [-2a, 0], facing out.
SurfaceMesh block(double a) {
  return test::box_mesh({-a, -a, -2.0 * a}, {a, a, 0.0});
}

Shape mesh_shape(const SurfaceMesh& m, int material) {
  return Shape{"mesh", MeshShape{std::make_shared<const ContactMesh>(m), "test"}, material, -1};
}

struct Bead {
  Vec3 position_m, velocity_m_s, angular_velocity_rad_s;
};

// The bead's path against one shape: its position at every step, and the contacts it ended.
struct Path {
  std::vector<Vec3> at;
  std::size_t events = 0;
};
Path path(const Shape& shape, const Bead& b, double radius, int steps, Vec3 g, double mu = 0.3) {
  ContactSpec spec;
  spec.law = NormalLaw::hertz;
  spec.restitution = 0.5;
  spec.sliding_friction = mu;
  Simulation sim(
      test::setup_with({material("steel", 7800, 2e11, 0.3), test::rigid_wall()}, spec, {}, {shape}),
      test::settings(2e-7, g, 0.2 * radius));
  sim.add_particle({b.position_m, b.velocity_m_s, b.angular_velocity_rad_s, radius, 0});
  Path p;
  for (int k = 0; k < steps; ++k) {
    sim.step();
    p.at.push_back(sim.particles().position_m[0]);
    p.events += sim.step_events().size();
  }
  return p;
}

double largest_gap(const Path& a, const Path& b) {
  double worst = 0.0;
  for (std::size_t k = 0; k < a.at.size(); ++k) worst = std::max(worst, norm(a.at[k] - b.at[k]));
  return worst;
}

double lowest(const Path& a, const Vec3& toward) {
  double low = 1e300;
  for (const Vec3& x : a.at) low = std::min(low, dot(x, toward));
  return low;
}

TEST(MeshContact, MeshedPlaneGivesThePlanesPath) {
  // Set down sliding and spinning on a slope of 10 degrees (gravity tilted), it slides and
  // then rolls down across some fifteen edges and vertices of triangles 0.8 mm wide,
  // held by static friction: a force doubled at an edge moves the path by micrometres, and a
  // contact that ended at each edge (its history lost) would be one event per triangle.
  const double r = 0.002, slope = 10.0 * pi / 180.0;
  const Vec3 g{9.81 * std::sin(slope), 0, -9.81 * std::cos(slope)};
  const Bead b{{0.0003, 0.0001, r}, {0.3, 0.1, 0}, {0, -100, 0}};
  const auto flat = path(test::plane_shape({0, 0, 0}, {0, 0, 1}, 1), b, r, 100000, g);
  const auto meshed = path(mesh_shape(grid_plane(0.05, 125), 1), b, r, 100000, g);
  EXPECT_GT(flat.at.back().x - flat.at.front().x, 0.005);  // (it went across many triangles)
  EXPECT_LT(largest_gap(flat, meshed), 1e-9);
  EXPECT_EQ(meshed.events, flat.events);
}

TEST(MeshContact, BeadOnAVertexRestsAsOnThePlane) {
  // Six triangles meet at the grid's vertex (0, 0): one contact, not six.
  const double r = 0.002;
  const Bead b{{0, 0, r - 1e-7}, {}, {}};
  const auto flat = path(test::plane_shape({0, 0, 0}, {0, 0, 1}, 1), b, r, 5000, {0, 0, -9.81});
  const auto meshed = path(mesh_shape(grid_plane(0.01, 10), 1), b, r, 5000, {0, 0, -9.81});
  EXPECT_LT(largest_gap(flat, meshed), 1e-12);
  EXPECT_EQ(meshed.events, flat.events);
}

TEST(MeshContact, ConvexEdgeImpactIsTheSphereLineContact) {
  // At 45 degrees onto the block's edge x = a, z = 0 (along y) with a slip along it: the bead
  // touches only the edge, as it would touch a line (a capsule of radius 1e-12 m).
  const double a = 0.01, r = 0.002;
  const Vec3 in = normalized(Vec3{1, 0, 1});
  const Bead b{Vec3{a, 0, 0} + in * (r + 2e-6), in * -0.7 + Vec3{0, 0.4, 0}, {5, 0, 0}};
  const Shape line{"line", Capsule{{a, -1, 0}, {a, 1, 0}, 1e-12}, 1, -1};
  const auto analytic = path(line, b, r, 3000, {});
  const auto meshed = path(mesh_shape(block(a), 1), b, r, 3000, {});
  EXPECT_LT(lowest(analytic, in) - a * in.x, r - 1e-6);  // (the impact happened)
  EXPECT_LT(largest_gap(analytic, meshed), 1e-9);
  EXPECT_EQ(meshed.events, 1u);
}

TEST(MeshContact, CornerImpactIsTheSpherePointContact) {
  // Straight onto the corner (a, a, 0) along its diagonal: three faces, three edges and the
  // vertex are in reach, and the contact is the one of a plane normal to the approach.
  const double a = 0.01, r = 0.002;
  const Vec3 corner{a, a, 0}, in = normalized(Vec3{1, 1, 1});
  const Bead b{corner + in * (r + 2e-6), in * -0.7, {}};
  const auto analytic = path(test::plane_shape(corner, in, 1), b, r, 3000, {});
  const auto meshed = path(mesh_shape(block(a), 1), b, r, 3000, {});
  EXPECT_LT(lowest(analytic, in) - dot(corner, in), r - 1e-6);
  EXPECT_LT(largest_gap(analytic, meshed), 1e-9);
  EXPECT_EQ(meshed.events, 1u);
}

TEST(MeshContact, TurningPinHitsAsTheAnalyticPin) {
  // A pin turning about z at 40 rad/s sweeps into a resting bead: the 256-segment mesh of the
  // pin (facets 0.002 % inside its circle) hits it as the analytic flat-ended cylinder does.
  const double r = 0.002;
  const FiniteCylinder pin{{-0.03, 0, 0.01}, {0.03, 0, 0.01}, 0.004};
  Tessellation t;
  t.segments = 256;
  const SurfaceMesh m = tessellate(pin, t);
  const ShapeGroup turning{"stirrer", {0, 0, 0}, {0, 0, 1}, 40.0};
  auto run = [&](const ShapeGeometry& g, Vec3 start) {
    ContactSpec spec;
    spec.law = NormalLaw::hertz;
    spec.restitution = 0.5;
    spec.sliding_friction = 0.3;
    Simulation sim(test::setup_with({material("steel", 7800, 2e11, 0.3), test::rigid_wall()}, spec,
                                    {turning}, {Shape{"pin", g, 1, 0}}),
                   test::settings(2e-7, {}, 0.2 * r));
    sim.add_particle({start, {}, {}, r, 0});
    Path p;
    for (int k = 0; k < 40000; ++k) {
      sim.step();
      p.at.push_back(sim.particles().position_m[0]);
      p.events += sim.step_events().size();
    }
    return p;
  };
  const MeshShape meshed_pin{std::make_shared<const ContactMesh>(m, 1e-12), "test"};
  // On its side; and on the rim of its end, where the bead sees the end's fan of triangles
  // and few of the side's (a facet's own side of the surface is not the bead's: a contact
  // signed by it once launched beads out of a mill), and where the 256-gon's edges turn the
  // rebound by up to 0.7 degrees from the circle's: 5 % of the radius over the flight after.
  const std::pair<Vec3, double> starts[] = {{{0.02, 0.01, 0.01}, 2e-6},
                                            {{0.02934, 0.01, 0.0135}, 1e-4}};
  for (const auto& [start, within_m] : starts) {
    SCOPED_TRACE(start.x);
    const Path analytic = run(pin, start);
    const Path meshed = run(meshed_pin, start);
    EXPECT_EQ(analytic.events, 1u);
    EXPECT_EQ(meshed.events, analytic.events);
    EXPECT_LT(largest_gap(analytic, meshed), within_m);
  }
}
}  // namespace
}  // namespace stirdem

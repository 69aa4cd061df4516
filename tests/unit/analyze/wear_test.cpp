// SPDX-License-Identifier: MIT
// The wear sums: Archard's load times sliding distance for a sphere that slides into rolling
// on a plane (closed form), the impact energies of an oblique impact, the cells of the
// surface maps (area, coordinates), and on the small pin mill every surface's map and the
// beads' sums add up to the ledger.

#include <gtest/gtest.h>

#include <cmath>

#include "stirdem/analyze/wear_recorder.hpp"
#include "stirdem/app/mill_job.hpp"
#include "stirdem/case/mill_case.hpp"
#include "stirdem/core/constants.hpp"
#include "support/scenes.hpp"

namespace stirdem {
namespace {

using test::material;

struct Slide {
  double mass_kg;
  WearSums bead, plane;
  EnergyLedger ledger;
};

// A steel sphere resting on a plane at its static overlap, launched at v0 without spin.
Slide slide_on_plane(double v0, double mu, double g) {
  const Material bead = material("steel", 7800, 2e11, 0.3);
  ContactSpec spec;
  spec.restitution = 0.3;
  spec.sliding_friction = mu;
  spec.normal_stiffness_N_m = 1e6;
  const double radius = 0.005;
  SceneSetup setup = test::setup_with({bead, test::rigid_wall()}, spec, {},
                                      {test::plane_shape({0, 0, 0}, {0, 0, 1}, 1)});
  const double mass = 7800 * 4.0 / 3.0 * pi * std::pow(radius, 3);
  const double dt = linear_contact_duration_s(1e6, mass, 0.3) / 50;
  Simulation sim(setup, test::settings(dt, {0, 0, -g}, 0.1 * radius));
  sim.add_particle({{0, 0, radius - mass * g / 1e6}, {v0, 0, 0}, {}, radius, 0});
  sim.initialize();
  const EnergyLedger start = sim.ledger();
  sim.record_contact_increments(true);
  std::vector<SurfaceMap> maps;
  maps.emplace_back(0, setup.shapes[0], nullptr, Vec3{0, 0, 0}, Vec3{0, 0, 1}, 0.5, 0.01, 8);
  WearRecorder rec(sim, std::move(maps), 0.0);
  const double slide_time = 2 * v0 / (7 * mu * g);
  const auto steps = static_cast<long>(2 * slide_time / dt);
  for (long k = 0; k < steps; ++k) {
    sim.step();
    rec.on_step(sim);
  }
  sim.place_open_contacts();
  rec.on_step(sim);
  WearSums plane;
  for (const WearSums& c : rec.maps()[0].cells()) {
    plane.channel_J += c.channel_J;
    plane.archard_N_m += c.archard_N_m;
    plane.impacts += c.impacts;
  }
  EnergyLedger window;
  window.channel_J = sim.ledger().channel_J - start.channel_J;
  return {mass, rec.beads()[0], plane, window};
}

TEST(WearSums, ArchardIsLoadTimesSlidingDistance) {
  // Friction slows the contact point at (1 + m R^2 / I) mu g = 7/2 mu g, so it slides
  // v0^2 / (7 mu g) under the load m g: the Archard sum is m v0^2 / (7 mu).
  const double v0 = 1.0, mu = 0.4, g = 9.81;
  const Slide s = slide_on_plane(v0, mu, g);
  const double want = s.mass_kg * v0 * v0 / (7.0 * mu);
  EXPECT_NEAR(s.bead.archard_N_m / want, 1.0, 0.01);
  // The plane wears under the same load and slip; its map holds all of the contact's losses.
  EXPECT_NEAR(s.plane.archard_N_m, s.bead.archard_N_m, 1e-14 * want);
  EXPECT_NEAR(s.plane.channel_J.losses(), s.ledger.channel_J.losses(),
              1e-12 * s.ledger.channel_J.losses());
  EXPECT_NEAR(s.bead.shear_J(), s.ledger.channel_J.sum(LossMode::shear), 1e-15);
}

TEST(WearSums, ImpactEnergiesSplitTheApproach) {
  // An oblique impact without gravity: the contact begins with the launch velocity, so its
  // impact energies are 1/2 m v_n^2 and 1/2 m v_t^2 (m* = m against a wall).
  const Material bead = material("steel", 7800, 2e11, 0.3);
  ContactSpec spec;
  spec.restitution = 0.5;
  spec.sliding_friction = 0.3;
  spec.normal_stiffness_N_m = 1e6;
  const double radius = 0.005, v_n = 0.8, v_t = 1.5;
  SceneSetup setup = test::setup_with({bead, test::rigid_wall()}, spec, {},
                                      {test::plane_shape({0, 0, 0}, {0, 0, 1}, 1)});
  const double mass = 7800 * 4.0 / 3.0 * pi * std::pow(radius, 3);
  const double dt = linear_contact_duration_s(1e6, mass, 0.5) / 50;
  Simulation sim(setup, test::settings(dt, {}, 0.1 * radius));
  sim.add_particle({{0, 0, radius + 0.5 * v_n * dt}, {v_t, 0, -v_n}, {}, radius, 0});
  sim.record_contact_increments(true);
  WearRecorder rec(sim, {}, 0.5 * 0.5 * mass * v_t * v_t);
  for (int k = 0; k < 200; ++k) {
    sim.step();
    rec.on_step(sim);
  }
  const WearSums& b = rec.beads()[0];
  EXPECT_EQ(b.impacts, 1.0);
  EXPECT_NEAR(b.impact_normal_J, 0.5 * mass * v_n * v_n, 1e-12 * mass);
  EXPECT_NEAR(b.impact_shear_J, 0.5 * mass * v_t * v_t, 1e-12 * mass);
  EXPECT_EQ(b.impact_shear_above_J, b.impact_shear_J);  // above the threshold (half of it)
}

TEST(SurfaceMap, CellsCoverEachSurface) {
  MillCase c = read_mill_case(STIRDEM_SOURCE_DIR "/examples/08_small_pin_mill/case.toml");
  const double R = 0.5 * c.mill.chamber_diameter_m, H = c.mill.chamber_height_m;
  for (std::size_t s = 0; s < c.setup.shapes.size(); ++s) {
    const Shape& shape = c.setup.shapes[s];
    const ShapeGroup* group = shape.group >= 0 ? &c.setup.groups[0] : nullptr;
    const bool plane = std::holds_alternative<Plane>(shape.geometry);
    const SurfaceMap m(s, shape, group, {0, 0, 0}, {0, 0, 1}, plane ? R : H, 0.002, 24);
    double area = 0.0;
    for (std::size_t k = 0; k < m.size(); ++k) area += m.area_m2(k);
    double want = 0.0;
    if (plane) want = pi * R * R;
    if (std::holds_alternative<CylinderShell>(shape.geometry)) want = 2 * pi * R * H;
    if (const auto* cyl = std::get_if<FiniteCylinder>(&shape.geometry))
      want = 2 * pi * cyl->radius_m * (norm(cyl->end_m - cyl->start_m) + cyl->radius_m);
    EXPECT_NEAR(area / want, 1.0, 1e-12) << shape.name;
  }
  // Pin 1 (along +x at angle zero, turning counterclockwise): the leading face is +y on its
  // +x half and -y on its other half; phi = 90 degrees is its top on both.
  const Shape& pin = c.setup.shapes.back();
  ASSERT_EQ(pin.name.rfind("pin", 0), 0u);
  const auto& cyl = std::get<FiniteCylinder>(pin.geometry);
  const SurfaceMap m(c.setup.shapes.size() - 1, pin, &c.setup.groups[0], {0, 0, 0}, {0, 0, 1}, H,
                     0.002, 4);
  const Vec3 centre = 0.5 * (cyl.start_m + cyl.end_m);
  const Vec3 along = normalized(cyl.end_m - cyl.start_m);
  const Vec3 lead = cross(Vec3{0, 0, 1}, along);
  const double r = cyl.radius_m, out = 0.015;
  const Vec3 up{0, 0, 1};
  // A point at phi on the +along half, and its mirror image on the other half.
  auto at = [&](double phi, double side) {
    return centre + along * (side * out) + lead * (side * r * std::cos(phi)) +
           up * (r * std::sin(phi));
  };
  for (double side : {1.0, -1.0}) {
    EXPECT_EQ(m.cell_of(at(0.3, side), 0.0) % 4, 0u) << side;             // leading
    EXPECT_EQ(m.cell_of(at(0.5 * pi + 0.3, side), 0.0) % 4, 1u) << side;  // top
    EXPECT_EQ(m.cell_of(at(pi + 0.3, side), 0.0) % 4, 2u) << side;        // trailing
  }
  const Vec3 p = at(0.3, 1.0);
  // Turned with its group, the same body point stays in the same cell.
  EXPECT_EQ(m.cell_of(rotate_about(p, {0, 0, 1}, 1.1), 1.1), m.cell_of(p, 0.0));
  // The tip faces are rows of their own.
  EXPECT_EQ(m.part(m.cell_of(cyl.end_m + along * 1e-5, 0.0)), "end_face");
  // A contact point lies inside the overlap: half an overlap inside the tip face is the face,
  // half an overlap inside the side next to the tip is the side.
  const double half_overlap = 2e-5;
  EXPECT_EQ(m.part(m.cell_of(cyl.end_m - along * half_overlap + up * (0.5 * r), 0.0)), "end_face");
  EXPECT_EQ(m.part(m.cell_of(cyl.start_m + along * half_overlap, 0.0)), "start_face");
  EXPECT_EQ(m.part(m.cell_of(cyl.end_m - along * 0.001 + up * (r - half_overlap), 0.0)), "side");
}

TEST(WearRecorder, MapsAndBeadsAddUpToTheLedger) {
  MillCase c = read_mill_case(STIRDEM_SOURCE_DIR "/examples/08_small_pin_mill/case.toml");
  Simulation sim(c.setup, c.settings);
  fill_mill(sim, c);
  sim.initialize();
  for (int k = 0; k < 3000; ++k) sim.step();
  sim.record_contact_increments(true, 7);
  std::vector<SurfaceMap> maps;
  for (std::size_t s = 0; s < c.setup.shapes.size(); ++s) {
    const Shape& shape = c.setup.shapes[s];
    const ShapeGroup* group = shape.group >= 0 ? &c.setup.groups[0] : nullptr;
    const bool plane = std::holds_alternative<Plane>(shape.geometry);
    maps.emplace_back(s, shape, group, Vec3{0, 0, 0}, Vec3{0, 0, 1},
                      plane ? 0.5 * c.mill.chamber_diameter_m : c.mill.chamber_height_m, 0.003, 12);
  }
  WearRecorder rec(sim, std::move(maps), 0.0);
  const EnergyLedger start = sim.ledger();
  for (int k = 0; k < 1200; ++k) {
    sim.step();
    rec.on_step(sim);
  }
  sim.place_open_contacts();
  rec.on_step(sim);
  const EnergyLedger& end = sim.ledger();
  const double scale = (end.channel_J - start.channel_J).losses();
  ASSERT_GT(scale, 0.0);
  for (const SurfaceMap& m : rec.maps()) {
    EventEnergies sum;
    for (const WearSums& cell : m.cells()) sum += cell.channel_J;
    const ChannelEnergies want =
        end.surface_channel_J[m.shape_index()] - start.surface_channel_J[m.shape_index()];
    for (const ChannelInfo& ch : kEventChannels)
      EXPECT_NEAR(sum[ch.channel], want[ch.channel], 1e-10 * scale) << m.name() << " " << ch.name;
  }
  EventEnergies beads;
  for (const WearSums& b : rec.beads()) beads += b.channel_J;
  for (const ChannelInfo& ch : kEventChannels)
    EXPECT_NEAR(beads[ch.channel], (end.channel_J - start.channel_J)[ch.channel], 1e-10 * scale);
}

}  // namespace
}  // namespace stirdem

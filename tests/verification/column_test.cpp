// SPDX-License-Identifier: MIT
// A settled column: the floor carries the column's weight (issue 2, verification 6).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "stirdem/core/constants.hpp"
#include "support/scenes.hpp"

namespace stirdem {
namespace {

using test::material;

TEST(SettledColumn, FloorCarriesTheWeight) {
  // Beads poured into a tube with frictionless side walls (no Janssen arching onto the wall):
  // once settled, the floor's force equals the beads' weight within 1 %.
  const Material bead = material("bead", 2500, 1e9, 0.25);
  const Material floor = material("floor", 7800, 2e11, 0.3);
  const Material side = material("side", 7800, 2e11, 0.3);
  ContactSpec spec;
  spec.restitution = 0.3;
  spec.sliding_friction = 0.5;
  spec.normal_stiffness_N_m = 1e5;
  ContactSpec frictionless = spec;
  frictionless.sliding_friction = 0.0;
  std::vector<Material> mats{bead, floor, side};
  SceneSetup setup;
  setup.contacts = build_contact_table(mats, spec, {{0, 2, frictionless}});
  setup.materials = mats;
  const double tube = 0.02;
  setup.shapes = {test::plane_shape({0, 0, 0}, {0, 0, 1}, 1),
                  Shape{"tube", CylinderShell{{0, 0, 0}, {0, 0, 1}, tube}, 2, -1}};
  const double r = 0.0015;
  const double mass = 2500 * 4.0 / 3.0 * pi * r * r * r;
  const double dt = linear_contact_duration_s(1e5, 0.5 * mass, 0.3) / 20;
  const double g = 9.81;
  Simulation sim(std::move(setup), test::settings(dt, {0, 0, -g}, 0.3 * r, 1));
  double weight = 0.0;
  for (const ParticleInit& p : test::random_gas(250, 0.8 * r, r, {-0.7 * tube, -0.7 * tube, 0},
                                                {0.7 * tube, 0.7 * tube, 0.08}, 0.0, 3)) {
    sim.add_particle(p);
    weight += 2500 * 4.0 / 3.0 * pi * std::pow(p.radius_m, 3) * g;
  }
  // Settle for 0.4 s, then average the floor force over 0.05 s.
  const int settle = static_cast<int>(0.4 / dt);
  for (int k = 0; k < settle; ++k) sim.step();
  const int average = static_cast<int>(0.05 / dt);
  double floor_force = 0.0;
  for (int k = 0; k < average; ++k) {
    sim.step();
    floor_force += sim.shape_forces()[0].z / average;
  }
  const double kinetic_per_bead = sim.ledger().kinetic_J() / sim.particles().size();
  EXPECT_LT(kinetic_per_bead, 1e-3 * mass * g * r);  // settled
  EXPECT_NEAR(floor_force / weight, 1.0, 0.01);
  std::printf("[measured] floor force / weight = %.6f, kinetic energy per bead %.3g J\n",
              floor_force / weight, kinetic_per_bead);
  EXPECT_NEAR(sim.shape_forces()[1].z / weight, 0.0, 1e-12);  // frictionless wall: no lift
}

}  // namespace
}  // namespace stirdem

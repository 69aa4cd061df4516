// SPDX-License-Identifier: MIT
// Energy: conservation without losses, and the ledger's balance with losses and a rotating
// shape doing work (issue 2, verification 5).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "stirdem/core/constants.hpp"
#include "support/scenes.hpp"

namespace stirdem {
namespace {

using test::material;

double total_energy(const EnergyLedger& l) {
  return l.stored_J();
}

// 500 spheres in a closed box, e = 1, mu = 0, gravity on; returns the largest drift of
// kinetic + potential + elastic energy over 1e5 steps, relative to the total.
double elastic_gas_drift(NormalLaw law, double steps_per_contact, unsigned seed) {
  const Material glass = material("glass", 2500, 1e8, 0.25);
  ContactSpec spec;
  spec.law = law;
  spec.restitution = 1.0;
  spec.sliding_friction = 0.0;
  spec.normal_stiffness_N_m = 1e4;
  const double size = 0.05;
  SceneSetup setup =
      test::setup_with({glass, test::rigid_wall()}, spec, {}, test::box_walls(size, 1));
  const double r = 0.002;
  const double mass = 2500 * 4.0 / 3.0 * pi * r * r * r;
  const double t_c =
      law == NormalLaw::linear
          ? linear_contact_duration_s(1e4, 0.5 * mass, 1.0)
          : hertz_contact_duration_s(setup.contacts.get(0, 0).youngs_star_Pa, r / 2, mass / 2, 2.0);
  Simulation sim(std::move(setup),
                 test::settings(t_c / steps_per_contact, {0, 0, -9.81}, 0.4 * r, 1));
  for (const ParticleInit& p :
       test::random_gas(500, r, r, {0, 0, 0}, {size, size, size}, 1.0, seed))
    sim.add_particle(p);
  EXPECT_EQ(sim.particles().size(), 500u);
  sim.initialize();
  const double e0 = total_energy(sim.ledger());
  double worst = 0.0;
  for (int k = 0; k < 100000; ++k) {
    sim.step();
    if (k % 100 == 0) worst = std::max(worst, std::abs(total_energy(sim.ledger()) - e0));
  }
  EXPECT_GT(sim.neighbor_builds(), 10u);
  return worst / e0;
}

TEST(Energy, ElasticFrictionlessGasConservesEnergy) {
  // Velocity Verlet conserves energy to O(dt^2) per collision, but entering and leaving a
  // contact between steps costs or gains about (omega dt)^2 / 6 of the collision's energy, at
  // random, so the total walks. The linear law's force has a kink at first touch and walks
  // most: 0.09-0.24 % over these 1e5 steps at 20 steps per contact (three seeds), a quarter
  // of that at 40. Hertz starts smoothly and stays far inside 0.1 % at 20.
  for (unsigned seed : {7u, 8u}) {
    const double linear = elastic_gas_drift(NormalLaw::linear, 40, seed);
    const double hertz = elastic_gas_drift(NormalLaw::hertz, 20, seed);
    EXPECT_LT(linear, 1e-3);
    EXPECT_LT(hertz, 1e-3);
    std::printf(
        "[measured] elastic gas seed %u: largest drift over 1e5 steps %.3g (linear, 40 "
        "steps/contact), %.3g (Hertz, 20)\n",
        seed, linear, hertz);
  }
}

struct BalanceCase {
  NormalLaw law;
  RollingModel rolling;
  ContactConvention convention = ContactConvention::stirdem;
};

TEST(Energy, LedgerBalancesWithLossesAndARotatingPaddle) {
  // A box of beads stirred by a rotating capsule (a paddle through the axis) under gravity,
  // with damping, friction and rolling resistance: over every window, the work of the paddle
  // equals the change of stored energy plus the losses within 0.5 %.
  const Material bead = material("bead", 4000, 5e8, 0.25);
  const Material steel = material("steel", 7800, 2e11, 0.3);
  for (BalanceCase c :
       {BalanceCase{NormalLaw::linear, RollingModel::none},
        BalanceCase{NormalLaw::linear, RollingModel::epsd},
        BalanceCase{NormalLaw::hertz, RollingModel::constant_torque},
        BalanceCase{NormalLaw::hertz, RollingModel::epsd},
        // LIGGGHTS's conventions: the dashpot beyond the Coulomb limit while
        // sticking, the history shortened by its projection; still balanced.
        BalanceCase{NormalLaw::linear, RollingModel::epsd, ContactConvention::liggghts},
        BalanceCase{NormalLaw::hertz, RollingModel::none, ContactConvention::liggghts}}) {
    const bool liggghts = c.convention == ContactConvention::liggghts;
    SCOPED_TRACE(std::string(c.law == NormalLaw::hertz ? "hertz" : "linear") + " rolling " +
                 std::to_string(static_cast<int>(c.rolling)) + (liggghts ? " liggghts" : ""));
    ContactSpec spec;
    spec.law = c.law;
    spec.restitution = 0.4;
    spec.sliding_friction = 0.4;
    spec.normal_stiffness_N_m = 1e5;
    spec.rolling = c.rolling;
    spec.rolling_friction = c.rolling == RollingModel::none ? 0.0 : 0.05;
    spec.convention = c.convention;
    const double size = 0.04;
    const double r = 0.002;
    std::vector<Shape> shapes = test::box_walls(size, 2);
    ShapeGroup paddle{"paddle", {size / 2, size / 2, 0}, {0, 0, 1}, rpm_to_rad_s(200)};
    shapes.push_back(Shape{
        "blade", Capsule{{size * 0.15, size / 2, 0.006}, {size * 0.85, size / 2, 0.006}, 0.003}, 1,
        0});
    SceneSetup setup = test::setup_with({bead, steel, steel}, spec, {paddle}, shapes);
    const double mass = 4000 * 4.0 / 3.0 * pi * r * r * r;
    const double dt = c.law == NormalLaw::linear
                          ? linear_contact_duration_s(1e5, 0.5 * mass, 0.4) / 20
                          : hertz_contact_duration_s(setup.contacts.get(0, 0).youngs_star_Pa, r / 2,
                                                     mass / 2, 2.0) /
                                20;
    Simulation sim(std::move(setup), test::settings(dt, {0, 0, -9.81}, 0.3 * r, 1));
    for (const ParticleInit& p :
         test::random_gas(300, r, 1.25 * r, {0, 0, 0.01}, {size, size, size}, 0.5, 11))
      sim.add_particle(p);
    sim.initialize();
    const int windows = 10;
    const int steps_per_window = static_cast<int>(0.03 / dt / windows);
    EnergyLedger start = sim.ledger();
    double total_work = 0.0;
    double worst = 0.0;
    for (int w = 0; w < windows; ++w) {
      for (int k = 0; k < steps_per_window; ++k) sim.step();
      const EnergyLedger& now = sim.ledger();
      const double work = now.work_in_J() - start.work_in_J();
      const double losses = now.dissipated_J() - start.dissipated_J();
      const double scale = std::max(std::abs(work), losses);
      EXPECT_LT(std::abs(balance_residual_J(start, now)) / scale, 5e-3) << "window " << w;
      worst = std::max(worst, std::abs(balance_residual_J(start, now)) / scale);
      total_work += work;
      start = now;
    }
    EXPECT_GT(total_work, 0.0);  // the paddle did work on the charge
    std::printf("[measured] balance %s rolling %d%s: worst window error %.3g\n",
                c.law == NormalLaw::hertz ? "hertz" : "linear", static_cast<int>(c.rolling),
                liggghts ? " (LIGGGHTS's conventions)" : "", worst);
  }
}

}  // namespace
}  // namespace stirdem

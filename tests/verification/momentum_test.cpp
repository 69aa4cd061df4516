// SPDX-License-Identifier: MIT
// Newton's third law across the whole pair pass: a cloud of beads that collapses on itself, with
// friction, damping and rolling resistance but no walls and no gravity, keeps its linear and
// angular momentum to round-off. Thousands of beads make several chunks, so most contacts have
// their partner in another chunk and reach it as spills; one lost, doubled or misrouted spill
// changes the momenta by a contact's impulse, some 1e-4 of them.

#include <gtest/gtest.h>

#include <cmath>

#include "support/scenes.hpp"

namespace stirdem {
namespace {

struct Momenta {
  Vec3 linear_kg_m_s;
  Vec3 angular_kg_m2_s;        // about the origin: sum of m x * v + I omega
  double linear_scale = 0.0;   // sum of m |v|
  double angular_scale = 0.0;  // sum of m |x| |v| + I |omega|
};

Momenta momenta(const ParticleStore& p) {
  Momenta m;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position_m[i];
    const Vec3& v = p.velocity_m_s[i];
    const Vec3& w = p.angular_velocity_rad_s[i];
    m.linear_kg_m_s += v * p.mass_kg[i];
    m.angular_kg_m2_s += cross(x, v) * p.mass_kg[i] + w * p.inertia_kg_m2[i];
    m.linear_scale += p.mass_kg[i] * norm(v);
    m.angular_scale += p.mass_kg[i] * norm(x) * norm(v) + p.inertia_kg_m2[i] * norm(w);
  }
  return m;
}

TEST(Momentum, CollapsingCloudKeepsLinearAndAngularMomentum) {
  for (RollingModel rolling :
       {RollingModel::none, RollingModel::constant_torque, RollingModel::epsd}) {
    ContactSpec spec;
    spec.normal_stiffness_N_m = 1e4;
    spec.restitution = 0.3;
    spec.sliding_friction = 0.4;
    spec.rolling = rolling;
    spec.rolling_friction = 0.05;
    const double half = 0.02;
    const double dt = 3e-6;  // about 20 steps per contact of two of the smallest beads
    Simulation sim(test::setup_with({test::material("bead", 2500, 1e8, 0.25)}, spec),
                   test::settings(dt, {}, 3e-4, 1));
    // Random velocities plus a pull to the centre, and random spins.
    std::vector<ParticleInit> cloud =
        test::random_gas(3000, 0.0006, 0.001, {-half, -half, -half}, {half, half, half}, 0.3, 7);
    for (std::size_t k = 0; k < cloud.size(); ++k) {
      ParticleInit& b = cloud[k];
      b.velocity_m_s -= b.position_m * 60.0;
      b.angular_velocity_rad_s = {100.0 * std::sin(1.0 * k), 100.0 * std::cos(2.0 * k),
                                  100.0 * std::sin(3.0 * k)};
      sim.add_particle(b);
    }
    ASSERT_EQ(sim.particles().size(), 3000u);
    sim.initialize();
    const Momenta before = momenta(sim.particles());
    std::size_t events = 0, most_open = 0;
    for (int k = 0; k < 4000; ++k) {
      sim.step();
      events += sim.step_events().size();
      most_open = std::max(most_open, sim.active_contacts());
    }
    const Momenta after = momenta(sim.particles());
    EXPECT_GT(events, 3000u);  // more ended contacts than beads
    EXPECT_GT(most_open, 1000u);
    EXPECT_GT(sim.neighbor_builds(), 3u);
    EXPECT_LT(norm(after.linear_kg_m_s - before.linear_kg_m_s), 1e-12 * before.linear_scale);
    EXPECT_LT(norm(after.angular_kg_m2_s - before.angular_kg_m2_s), 1e-12 * before.angular_scale);
    // (The collapse turns much of the kinetic energy into heat: the momenta were kept while the
    // motion changed, not because it did not.)
    EXPECT_LT(after.linear_scale, 0.8 * before.linear_scale);
  }
}

}  // namespace
}  // namespace stirdem

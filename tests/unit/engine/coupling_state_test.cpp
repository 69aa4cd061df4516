// SPDX-License-Identifier: MIT
// A coupling's state in a checkpoint is a section of its own: a state saved by one coupling and
// loaded by another (a dry bed continued wet, a wet one continued dry) skips the other's section
// and sets its body forces afresh, its own; the same coupling takes its state back bit for bit.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "support/scenes.hpp"

namespace stirdem {
namespace {

constexpr int kBeads = 300;

ContactSpec spec() {
  ContactSpec s;
  s.restitution = 0.3;
  s.sliding_friction = 0.4;
  s.normal_stiffness_N_m = 1e5;
  return s;
}

SlurrySettings slurry() {
  SlurrySettings s;
  s.present = true;
  s.density_kg_m3 = 1400.0;
  s.viscosity_Pa_s = 0.05;
  s.drag = DragLaw::stokes;
  return s;
}

// The stirred box's scene, dry or with the slurry, with no particles (to load a state into).
Simulation empty_box(bool wet) {
  const Simulation made = test::stirred_box(0, spec(), 1);
  SimulationSettings settings = made.settings();
  if (wet) settings.slurry = slurry();
  return Simulation(made.setup(), settings);
}

std::string state_after(bool wet, int steps) {
  Simulation sim = empty_box(wet);
  for (const ParticleInit& p :
       test::random_gas(kBeads, 0.001, 0.0015, {0, 0, 0}, {0.045, 0.045, 0.045}, 0.5, 5))
    sim.add_particle(p);
  for (int k = 0; k < steps; ++k) sim.step();
  ByteWriter out;
  sim.save(out);
  return out.bytes();
}

// The particles that touch nothing (their force is the body force alone).
std::vector<std::size_t> free_particles(const Simulation& sim) {
  std::vector<char> touching(sim.particles().size(), 0);
  std::vector<std::size_t> index_of_id(kBeads, 0);
  for (std::size_t i = 0; i < sim.particles().size(); ++i) index_of_id[sim.particles().id[i]] = i;
  for (const auto& [a, b] : sim.touching_pairs())
    touching[index_of_id[a]] = touching[index_of_id[b]] = 1;
  for (const auto& [a, s] : sim.touching_shapes()) touching[index_of_id[a]] = 1;
  // (and those whose contact ended in the step: its last half step's force is in theirs)
  for (const ContactEvent& e : sim.step_events()) {
    touching[index_of_id[e.particle_id]] = 1;
    if (e.kind == ContactKind::bead_bead) touching[index_of_id[e.partner]] = 1;
  }
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < touching.size(); ++i)
    if (!touching[i]) out.push_back(i);
  return out;
}

TEST(CouplingState, ADryStateContinuedWetFeelsTheSlurryFromItsFirstStep) {
  const std::string dry = state_after(false, 50);
  Simulation wet = empty_box(true);
  ByteReader in(dry, "dry state");
  wet.load(in);
  EXPECT_TRUE(in.at_end());
  wet.step();
  const ParticleStore& p = wet.particles();
  const std::vector<std::size_t> free = free_particles(wet);
  ASSERT_GT(free.size(), 50u);
  std::size_t not_gravity = 0;  // (the dry state's preset forces would be gravity's)
  for (std::size_t i : free) {
    // The force that closed the step is the slurry's: weight less buoyancy, and drag.
    const double volume = 4.0 / 3.0 * pi * std::pow(p.radius_m[i], 3);
    const Vec3 weight{0, 0, -9.81 * (p.mass_kg[i] - 1400.0 * volume)};
    const double drag = 6.0 * pi * 0.05 * p.radius_m[i];  // Stokes
    const Vec3 expected = weight + p.velocity_m_s[i] * -drag;
    EXPECT_NEAR(p.force_N[i].z, wet.body_force_N(i).z, 1e-12 * norm(weight));
    // (The drag at the half step's velocity: within a step's change of the velocity.)
    EXPECT_NEAR(p.force_N[i].z, expected.z, 0.05 * norm(weight)) << i;
    not_gravity += std::abs(p.force_N[i].z - p.mass_kg[i] * -9.81) > 0.2 * 1400.0 * volume * 9.81;
  }
  EXPECT_GT(not_gravity, free.size() * 3 / 4);
}

TEST(CouplingState, AWetStateContinuedDryFeelsGravityAlone) {
  const std::string wet = state_after(true, 50);
  Simulation dry = empty_box(false);
  ByteReader in(wet, "wet state");
  dry.load(in);
  EXPECT_TRUE(in.at_end());
  dry.step();
  const ParticleStore& p = dry.particles();
  const std::vector<std::size_t> free = free_particles(dry);
  ASSERT_GT(free.size(), 50u);
  for (std::size_t i : free) EXPECT_EQ(p.force_N[i].z, p.mass_kg[i] * -9.81) << i;
}

TEST(CouplingState, TheSameCouplingTakesItsStateBackBitForBit) {
  for (const bool wet : {false, true}) {
    // A run of 80 steps, and one saved at 40 and loaded into a new simulation for the rest.
    Simulation whole = empty_box(wet);
    for (const ParticleInit& p :
         test::random_gas(kBeads, 0.001, 0.0015, {0, 0, 0}, {0.045, 0.045, 0.045}, 0.5, 5))
      whole.add_particle(p);
    for (int k = 0; k < 80; ++k) whole.step();
    const std::string half = state_after(wet, 40);
    Simulation rest = empty_box(wet);
    ByteReader in(half, "half");
    rest.load(in);
    for (int k = 0; k < 40; ++k) rest.step();
    EXPECT_EQ(
        std::memcmp(&whole.ledger().channel_J, &rest.ledger().channel_J, sizeof(ChannelEnergies)),
        0)
        << (wet ? "wet" : "dry");
    EXPECT_EQ(whole.particles().position_m.size(), rest.particles().position_m.size());
    EXPECT_EQ(std::memcmp(whole.particles().position_m.data(), rest.particles().position_m.data(),
                          sizeof(Vec3) * whole.particles().size()),
              0)
        << (wet ? "wet" : "dry");
  }
}

}  // namespace
}  // namespace stirdem

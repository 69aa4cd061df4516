// SPDX-License-Identifier: MIT
// The cell grid and Verlet list against brute-force O(N^2) contact detection, and the contact
// history across neighbour rebuilds.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "stirdem/core/constants.hpp"
#include "support/scenes.hpp"

namespace stirdem {
namespace {

using test::material;

std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_touching(const ParticleStore& p) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (p.id[i] >= p.id[j]) continue;
      const double reach = p.radius_m[i] + p.radius_m[j];
      if (norm2(p.position_m[i] - p.position_m[j]) < reach * reach)
        pairs.emplace_back(p.id[i], p.id[j]);
    }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

TEST(NeighborList, SameContactsAsBruteForceOnDensePackings) {
  // Random, overlapping, polydisperse packings of several densities, also after the particles
  // moved and the list was rebuilt (and re-sorted) many times.
  const Material bead = material("bead", 2500, 1e9, 0.25);
  ContactSpec spec;
  spec.normal_stiffness_N_m = 1e4;
  for (unsigned seed : {1u, 2u, 3u}) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const int n = 600 * static_cast<int>(seed);
    const double box = 0.016 * std::cbrt(static_cast<double>(seed));  // solids fraction ~0.6
    Simulation sim(test::setup_with({bead}, spec), test::settings(1e-5, {}, 2e-4, 1));
    for (int k = 0; k < n; ++k)
      sim.add_particle({{box * u(rng), box * u(rng), box * u(rng)},
                        {u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5},
                        {},
                        0.0005 + 0.001 * u(rng),
                        0});
    sim.initialize();
    const auto expected = brute_force_touching(sim.particles());
    EXPECT_GT(expected.size(), static_cast<std::size_t>(n));  // dense: more contacts than beads
    EXPECT_EQ(sim.touching_pairs(), expected);
    for (int k = 0; k < 300; ++k) sim.step();
    EXPECT_GT(sim.neighbor_builds(), 3u);
    EXPECT_EQ(sim.touching_pairs(), brute_force_touching(sim.particles()));
  }
}

TEST(NeighborList, TurningPinsFindEveryParticleTheyTouch) {
  // Two pins turning fast through a bed of slow particles: the candidates are taken at the build
  // angle and rebuilt when the pin tips moved half the skin. At every step the particles
  // touching a shape are the ones a brute-force query of every particle and shape finds.
  const Material bead = material("bead", 2500, 1e9, 0.25);
  ContactSpec spec;
  spec.normal_stiffness_N_m = 1e4;
  const ShapeGroup stirrer{"stirrer", {0, 0, 0}, {0, 0, 1}, 60.0};
  std::vector<Shape> shapes = {
      {"pin", FiniteCylinder{{-0.02, 0, 0.004}, {0.02, 0, 0.004}, 0.002}, 1, 0},
      {"pin 2", Capsule{{0, -0.02, 0.009}, {0, 0.02, 0.009}, 0.002}, 1, 0},
      {"shaft", FiniteCylinder{{0, 0, 0}, {0, 0, 0.02}, 0.003}, 1, 0}};
  Simulation sim(test::setup_with({bead, test::rigid_wall()}, spec, {stirrer}, shapes),
                 test::settings(2e-6, {}, 4e-4, 1));
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 3000; ++k) {
    const Vec3 x{0.025 * u(rng), 0.025 * u(rng), 0.0065 + 0.006 * u(rng)};
    if (std::hypot(x.x, x.y) > 0.004) sim.add_particle({x, {}, {}, 0.0008, 0});
  }
  auto brute_force = [&] {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> touching;
    std::vector<PlacedShape> placed;
    for (const Shape& s : sim.setup().shapes) placed.emplace_back(s, &sim.setup().groups[0]);
    for (PlacedShape& s : placed) s.set_angle(60.0 * sim.time_s());
    const ParticleStore& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::uint32_t s = 0; s < placed.size(); ++s)
        if (placed[s].query(p.position_m[i]).distance_m < p.radius_m[i])
          touching.emplace_back(p.id[i], s);
    std::sort(touching.begin(), touching.end());
    return touching;
  };
  std::size_t most = 0;
  for (int k = 0; k < 1500; ++k) {
    sim.step();
    const auto touching = sim.touching_shapes();
    ASSERT_EQ(touching, brute_force()) << "step " << k;
    most = std::max(most, touching.size());
  }
  EXPECT_GT(most, 20u);                   // the pins did meet particles
  EXPECT_GT(sim.neighbor_builds(), 10u);  // and the lists were rebuilt as they turned
}

TEST(NeighborList, HistorySurvivesRebuilds) {
  // A sphere rolling on a plane against a resting sphere keeps pressing: the same run with a
  // skin so small that the list is rebuilt almost every step must give the same trajectory.
  auto run = [](double skin) {
    const Material steel = material("steel", 7800, 2e11, 0.3);
    ContactSpec spec;
    spec.restitution = 0.5;
    spec.sliding_friction = 0.3;
    spec.normal_stiffness_N_m = 1e5;
    Simulation sim(test::setup_with({steel, test::rigid_wall()}, spec, {},
                                    {test::plane_shape({0, 0, 0}, {0, 0, 1}, 1)}),
                   test::settings(2e-6, {0, 0, -9.81}, skin));
    sim.add_particle({{0, 0, 0.002}, {0.3, 0, 0}, {}, 0.002, 0});
    sim.add_particle({{0.0045, 0, 0.002}, {0, 0, 0}, {0, 5, 0}, 0.002, 0});
    for (int k = 0; k < 20000; ++k) sim.step();
    return std::make_pair(sim.particles().position_m, sim.neighbor_builds());
  };
  const auto [few, few_builds] = run(1e-3);
  const auto [many, many_builds] = run(2e-7);
  EXPECT_GT(many_builds, 50 * few_builds);
  ASSERT_EQ(few.size(), many.size());
  for (std::size_t i = 0; i < few.size(); ++i) EXPECT_LT(norm(few[i] - many[i]), 1e-12);
}

}  // namespace
}  // namespace stirdem

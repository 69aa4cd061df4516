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

// SPDX-License-Identifier: MIT
// Many spheres in a box: particle-steps per second of the full production step (neighbour
// lists, contacts with the energy ledger and contact events, walls, integration), and the
// share of time per phase.
//
//   build/release/bench/stirdem-bench-box                      # 10k and 100k, 1 and 2 threads
//   build/release/bench/stirdem-bench-box --benchmark_format=json

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "stirdem/core/constants.hpp"
#include "stirdem/engine/simulation.hpp"

namespace stirdem {
namespace {

// A dense bed: beads of 2.25 mm radius on a simple cubic lattice of spacing one diameter less
// 1 nm (about the static overlap under the bed's weight) in a box, so that every bead touches
// its six neighbours, under gravity with small random velocities; linear law with the lab
// mill's k_n, e and mu. About 3 contacts per bead, as in a packed mill charge.
Simulation make_box(int beads, int threads) {
  Material bead{"bead", 4000.0, 1e9, 0.25};
  Material steel{"steel", 7800.0, 2e11, 0.3};
  ContactSpec spec;
  spec.normal_stiffness_N_m = 1e7;
  spec.restitution = 0.2;
  spec.sliding_friction = 0.4;
  SceneSetup setup;
  setup.materials = {bead, steel};
  setup.contacts = build_contact_table(setup.materials, spec);
  const double radius = 0.00225;
  const double spacing = 2.0 * radius - 1e-9;
  const int per_side = static_cast<int>(std::ceil(std::sqrt(beads / 2.0)));
  const double width = per_side * spacing;
  for (const auto& [point, normal] :
       std::vector<std::pair<Vec3, Vec3>>{{{0, 0, 0}, {0, 0, 1}},
                                          {{0, 0, 0}, {1, 0, 0}},
                                          {{width, 0, 0}, {-1, 0, 0}},
                                          {{0, 0, 0}, {0, 1, 0}},
                                          {{0, width, 0}, {0, -1, 0}}})
    setup.shapes.push_back(Shape{"wall", Plane{point, normal}, 1, -1});
  SimulationSettings settings;
  const double m_min = 4000.0 * 4.0 / 3.0 * pi * std::pow(radius, 3);
  settings.time_step_s = linear_contact_duration_s(1e7, 0.5 * m_min, 0.2) / 20;
  settings.neighbor_skin_m = 0.4 * radius;
  settings.threads = threads;
  Simulation sim(std::move(setup), settings);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < beads; ++k) {
    const int ix = k % per_side, iy = (k / per_side) % per_side, iz = k / (per_side * per_side);
    sim.add_particle({{(ix + 0.5) * spacing, (iy + 0.5) * spacing, (iz + 0.5) * spacing},
                      {0.01 * (u(rng) - 0.5), 0.01 * (u(rng) - 0.5), 0.01 * (u(rng) - 0.5)},
                      {},
                      radius,
                      0});
  }
  for (int k = 0; k < 200; ++k) sim.step();
  return sim;
}

void BM_DenseBox(benchmark::State& state) {
  const int beads = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  Simulation sim = make_box(beads, threads);
  const PhaseTimes before = sim.phase_times();
  std::int64_t steps = 0;
  for (auto _ : state) {
    sim.step();
    ++steps;
  }
  const PhaseTimes spent = sim.phase_times() - before;
  const double total = spent.total();
  state.counters["particle_steps_per_second"] =
      benchmark::Counter(static_cast<double>(steps) * beads, benchmark::Counter::kIsRate);
  state.counters["contacts_per_bead"] = static_cast<double>(sim.active_contacts()) / beads;
  state.counters["neighbor_share"] = spent.neighbor_s / total;
  state.counters["pairs_share"] = spent.pair_contacts_s / total;
  state.counters["walls_share"] = spent.wall_contacts_s / total;
  state.counters["integration_share"] = spent.integration_s / total;
}

BENCHMARK(BM_DenseBox)
    ->ArgNames({"beads", "threads"})
    ->Args({10000, 1})
    ->Args({10000, 2})
    ->Args({100000, 1})
    ->Args({100000, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

}  // namespace
}  // namespace stirdem

BENCHMARK_MAIN();

// SPDX-License-Identifier: MIT
// A run is bitwise the same for a fixed thread count, and for any thread count (the particles
// are cut into chunks whose sums do not depend on the thread that computes them).

#include <gtest/gtest.h>

#include <cstring>

#include "stirdem/core/constants.hpp"
#include "support/scenes.hpp"

namespace stirdem {
namespace {

struct Outcome {
  std::vector<Vec3> positions;
  EnergyLedger ledger;
  std::size_t events = 0;
};

Outcome stirred_box(int threads) {
  ContactSpec spec;
  spec.restitution = 0.3;
  spec.sliding_friction = 0.4;
  spec.normal_stiffness_N_m = 1e5;
  Simulation sim = test::stirred_box(1600, spec, threads);
  Outcome o;
  for (int k = 0; k < 3000; ++k) {
    sim.step();
    o.events += sim.step_events().size();
  }
  // Report by stable id, since the store's order is the cell order.
  o.positions.resize(sim.particles().size());
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    o.positions[sim.particles().id[i]] = sim.particles().position_m[i];
  o.ledger = sim.ledger();
  return o;
}

TEST(Threads, FixedThreadCountIsBitwiseReproducible) {
  const Outcome a = stirred_box(2);
  const Outcome b = stirred_box(2);
  ASSERT_EQ(a.positions.size(), b.positions.size());
  EXPECT_EQ(std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * sizeof(Vec3)),
            0);
  EXPECT_EQ(a.ledger.dissipated_J(), b.ledger.dissipated_J());
  EXPECT_EQ(a.events, b.events);
  EXPECT_GT(a.events, 100u);
}

TEST(Threads, OneAndTwoThreadsGiveTheSameRun) {
  // 1600 particles make four chunks, so the two threads split the work and hand forces across.
  const Outcome one = stirred_box(1);
  const Outcome two = stirred_box(2);
  ASSERT_EQ(one.positions.size(), two.positions.size());
  EXPECT_EQ(
      std::memcmp(one.positions.data(), two.positions.data(), one.positions.size() * sizeof(Vec3)),
      0);
  EXPECT_EQ(one.ledger.dissipated_J(), two.ledger.dissipated_J());
  EXPECT_EQ(one.ledger.group_work_J, two.ledger.group_work_J);
  EXPECT_EQ(one.events, two.events);
}

}  // namespace
}  // namespace stirdem

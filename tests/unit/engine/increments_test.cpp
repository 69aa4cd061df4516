// SPDX-License-Identifier: MIT
// The per-contact increments that the engine hands to analyzers: over a run they add up to the
// ledger, channel by channel, surface by surface and for the bead-bead contacts, however often
// the contacts are placed; every contact that begins is one impact; and they are the same, in
// the same order, for one and two threads.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <span>

#include "support/scenes.hpp"

namespace stirdem {
namespace {

struct Recorded {
  EnergyLedger start, end;
  EventEnergies all_J, bead_bead_J;
  std::vector<EventEnergies> surface_J;
  std::vector<ContactIncrement> last_step;
  std::size_t increments = 0;
  std::size_t impacts = 0;
  std::size_t events = 0;
  double archard_N_m = 0.0;
};

Recorded stirred_box(int threads, bool record = true, std::uint64_t placement_steps = 1) {
  ContactSpec spec;
  spec.restitution = 0.3;
  spec.sliding_friction = 0.4;
  spec.normal_stiffness_N_m = 1e5;
  spec.rolling = RollingModel::epsd;
  spec.rolling_friction = 0.05;
  Simulation sim = test::stirred_box(1200, spec, threads);
  const std::size_t shapes = sim.setup().shapes.size();
  sim.record_contact_increments(record, placement_steps);
  Recorded r;
  sim.initialize();
  r.start = sim.ledger();
  r.surface_J.assign(shapes, {});
  auto add = [&] {
    for (const ContactIncrement& c : sim.step_increments()) {
      r.all_J += c.energy_J;
      r.archard_N_m += c.archard_N_m;
      r.impacts += c.impact ? 1 : 0;
      if (c.kind == ContactKind::bead_bead)
        r.bead_bead_J += c.energy_J;
      else
        r.surface_J[c.partner] += c.energy_J;
    }
    r.increments += sim.step_increments().size();
  };
  add();  // (the impacts of the first force evaluation: no energy yet)
  for (int k = 0; k < 1500; ++k) {
    sim.step();
    add();
    r.events += sim.step_events().size();
  }
  r.last_step.assign(sim.step_increments().begin(), sim.step_increments().end());
  r.end = sim.ledger();
  sim.close_open_contacts();  // (the open contacts' energy not placed yet)
  add();
  r.events += sim.step_events().size();
  return r;
}

template <class A, class B>  // (the ledger has every channel, the increments the losses)
void expect_close(const A& a, const B& b, const char* what) {
  for (const ChannelInfo& c : kEventChannels) {
    const double scale = std::max(std::abs(b[c.channel]), 1e-15);
    EXPECT_NEAR(a[c.channel] / scale, b[c.channel] / scale, 1e-10) << what << " " << c.name;
  }
}

TEST(ContactIncrements, AddUpToTheLedger) {
  const Recorded r = stirred_box(1);
  ASSERT_GT(r.increments, 10000u);
  expect_close(r.all_J, r.end.channel_J - r.start.channel_J, "all contacts");
  expect_close(r.bead_bead_J, r.end.bead_bead_channel_J - r.start.bead_bead_channel_J, "bead-bead");
  for (std::size_t s = 0; s < r.surface_J.size(); ++s)
    expect_close(r.surface_J[s], r.end.surface_channel_J[s] - r.start.surface_channel_J[s],
                 "surface");
  // The blade (the last shape) has losses; every contact event is one impact.
  EXPECT_GT(r.surface_J.back().losses(), 0.0);
  EXPECT_EQ(r.impacts, r.events);
  EXPECT_GT(r.archard_N_m, 0.0);
  // Every contact's increment is placed at its contact point, inside the box.
  for (const ContactIncrement& c : r.last_step)
    for (double x : {c.point_m.x, c.point_m.y, c.point_m.z}) {
      EXPECT_GE(x, -1e-5);  // (half an overlap inside a wall)
      EXPECT_LE(x, 0.045 + 1e-5);
    }
}

// Placed every 10 steps, the contacts bring the same energy and Archard sum in a third of the
// increments (most contacts here are short: their end places them).
TEST(ContactIncrements, PlacedEveryFewStepsAddUpTheSame) {
  const Recorded every = stirred_box(1);
  const Recorded tenth = stirred_box(1, true, 10);
  expect_close(tenth.all_J, every.all_J, "placed every 10 steps");
  expect_close(tenth.bead_bead_J, every.bead_bead_J, "bead-bead, every 10 steps");
  EXPECT_NEAR(tenth.archard_N_m, every.archard_N_m, 1e-10 * every.archard_N_m);
  EXPECT_EQ(tenth.impacts, every.impacts);
  EXPECT_LT(tenth.increments - tenth.impacts, (every.increments - every.impacts) / 3);
  // (The run is the same: placing changes nothing in it.)
  EXPECT_EQ(tenth.end.channel_J.J, every.end.channel_J.J);
}

TEST(ContactIncrements, SameForAnyThreadCountAndOffByDefault) {
  const Recorded one = stirred_box(1);
  const Recorded two = stirred_box(2);
  ASSERT_EQ(one.last_step.size(), two.last_step.size());
  for (std::size_t k = 0; k < one.last_step.size(); ++k) {
    EXPECT_EQ(one.last_step[k].particle_id, two.last_step[k].particle_id);
    EXPECT_EQ(one.last_step[k].partner, two.last_step[k].partner);
    EXPECT_EQ(
        std::memcmp(&one.last_step[k].energy_J, &two.last_step[k].energy_J, sizeof(EventEnergies)),
        0);
  }
  const Recorded off = stirred_box(1, false);
  EXPECT_EQ(off.increments, 0u);
  // Recording changes nothing in the run.
  EXPECT_EQ(off.end.channel_J.J, one.end.channel_J.J);
}

}  // namespace
}  // namespace stirdem

// SPDX-License-Identifier: MIT
// The per-contact increments that the engine hands to analyzers: over a run they add up to the
// ledger, channel by channel, surface by surface and for the bead-bead contacts, and they are
// the same, in the same order, for one and two threads.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "support/scenes.hpp"

namespace stirdem {
namespace {

struct Recorded {
  EnergyLedger start, end;
  ChannelEnergies all_J, bead_bead_J;
  std::vector<ChannelEnergies> surface_J;
  std::vector<double> surface_work_J;
  std::vector<ContactIncrement> last_step;
  std::size_t increments = 0;
};

Recorded stirred_box(int threads, bool record = true) {
  ContactSpec spec;
  spec.restitution = 0.3;
  spec.sliding_friction = 0.4;
  spec.normal_stiffness_N_m = 1e5;
  spec.rolling = RollingModel::epsd;
  spec.rolling_friction = 0.05;
  Simulation sim = test::stirred_box(1200, spec, threads);
  const std::size_t shapes = sim.setup().shapes.size();
  sim.record_contact_increments(record);
  Recorded r;
  sim.initialize();
  r.start = sim.ledger();
  r.surface_J.assign(shapes, {});
  r.surface_work_J.assign(shapes, 0.0);
  for (int k = 0; k < 1500; ++k) {
    sim.step();
    for (const ContactIncrement& c : sim.step_increments()) {
      r.all_J += c.energy_J;
      if (c.kind == ContactKind::bead_bead) {
        r.bead_bead_J += c.energy_J;
      } else {
        r.surface_J[c.partner] += c.energy_J;
        r.surface_work_J[c.partner] += c.work_by_partner_J;
      }
    }
    r.increments += sim.step_increments().size();
  }
  r.last_step.assign(sim.step_increments().begin(), sim.step_increments().end());
  r.end = sim.ledger();
  return r;
}

void expect_close(const ChannelEnergies& a, const ChannelEnergies& b, const char* what) {
  for (const ChannelInfo& c : kChannels) {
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
  // The blade (the last shape) does the paddle's work, and its contacts have losses.
  const double work = r.end.group_work_J[0] - r.start.group_work_J[0];
  EXPECT_GT(work, 0.0);
  EXPECT_NEAR(r.surface_work_J.back(), work, 1e-10 * work);
  EXPECT_GT(r.surface_J.back().losses(), 0.0);
  // Every contact's increment is placed at its contact point, inside the box.
  for (const ContactIncrement& c : r.last_step)
    for (double x : {c.point_m.x, c.point_m.y, c.point_m.z}) {
      EXPECT_GE(x, -1e-5);  // (half an overlap inside a wall)
      EXPECT_LE(x, 0.045 + 1e-5);
    }
}

TEST(ContactIncrements, SameForAnyThreadCountAndOffByDefault) {
  const Recorded one = stirred_box(1);
  const Recorded two = stirred_box(2);
  ASSERT_EQ(one.last_step.size(), two.last_step.size());
  for (std::size_t k = 0; k < one.last_step.size(); ++k) {
    EXPECT_EQ(one.last_step[k].particle_id, two.last_step[k].particle_id);
    EXPECT_EQ(one.last_step[k].partner, two.last_step[k].partner);
    EXPECT_EQ(std::memcmp(&one.last_step[k].energy_J, &two.last_step[k].energy_J,
                          sizeof(ChannelEnergies)),
              0);
  }
  const Recorded off = stirred_box(1, false);
  EXPECT_EQ(off.increments, 0u);
  // Recording changes nothing in the run.
  EXPECT_EQ(off.end.channel_J.J, one.end.channel_J.J);
}

}  // namespace
}  // namespace stirdem

// SPDX-License-Identifier: MIT
// A particle taken out of a run (worn to nothing, or gone through an outlet): its open contacts
// end as events and increments, so that over the run the events and the increments still add
// up to the ledger channel by channel and the spectra count them; the rest of the run goes on
// with its contacts' histories, the same for one and two threads.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <map>

#include "stirdem/analyze/spectra.hpp"
#include "support/scenes.hpp"

namespace stirdem {
namespace {

Species beads() {
  Species s;
  s.name = "beads";
  s.material = 0;
  s.sizes.listed = true;
  s.sizes.diameters_m = {0.0025};
  s.sizes.mass_fractions = {1.0};
  return s;
}

struct Removal {
  std::uint32_t removed_id = 0;
  std::size_t open_at_removal = 0;  // the removed particle's contacts then
  std::vector<ContactEvent> removal_events;
  EventEnergies events_J, increments_J;
  std::uint64_t events = 0, spectrum_events = 0;
  EnergyLedger start, end;
  std::size_t particles_after = 0;
};

ContactSpec spec() {
  ContactSpec s;
  s.restitution = 0.3;
  s.sliding_friction = 0.4;
  s.normal_stiffness_N_m = 1e5;
  return s;
}

Removal remove_busiest(int threads) {
  Simulation sim = test::stirred_box(600, spec(), threads);
  sim.record_contact_increments(true, 7);
  SpectrumAnalyzer spectra({true, 5.0, 0.0}, {beads()}, 0.05);
  Removal r;
  sim.initialize();
  r.start = sim.ledger();
  const auto take = [&] {
    for (const ContactEvent& e : sim.step_events()) {
      r.events_J += e.energy_J;
      spectra.add(e);
      ++r.events;
    }
    for (const ContactIncrement& c : sim.step_increments()) r.increments_J += c.energy_J;
  };
  for (int k = 0; k < 8000; ++k) {  // (the beads settle onto the floor and the paddle)
    sim.step();
    take();
  }
  // The particle with the most contacts now (pairs and shapes).
  std::map<std::uint32_t, std::size_t> contacts;
  for (const auto& [a, b] : sim.touching_pairs()) ++contacts[a], ++contacts[b];
  for (const auto& [a, s] : sim.touching_shapes()) ++contacts[a];
  const auto busiest =
      std::max_element(contacts.begin(), contacts.end(),
                       [](const auto& x, const auto& y) { return x.second < y.second; });
  r.removed_id = busiest->first;
  r.open_at_removal = busiest->second;
  const std::size_t before = sim.particles().size();
  sim.remove_particle(r.removed_id);
  r.removal_events.assign(sim.step_events().begin(), sim.step_events().end());
  take();
  r.particles_after = sim.particles().size();
  EXPECT_EQ(r.particles_after, before - 1);
  for (int k = 0; k < 2000; ++k) {
    sim.step();
    take();
  }
  r.end = sim.ledger();
  sim.close_open_contacts();
  take();
  r.spectrum_events = spectra.events(ContactKind::bead_bead) +
                      spectra.events(ContactKind::bead_wall) +
                      spectra.events(ContactKind::bead_stirrer);
  EXPECT_EQ(std::count(sim.particles().id.begin(), sim.particles().id.end(), r.removed_id), 0);
  return r;
}

void expect_close(const EventEnergies& a, const ChannelEnergies& b, const char* what) {
  for (const ChannelInfo& c : kEventChannels) {
    const double scale = std::max(std::abs(b[c.channel]), 1e-15);
    EXPECT_NEAR(a[c.channel] / scale, b[c.channel] / scale, 1e-10) << what << " " << c.name;
  }
}

TEST(ParticleRemoval, ItsContactsCloseIntoTheEventsTheLedgerAndTheSpectra) {
  const Removal r = remove_busiest(1);
  // Its contacts end at the removal, each naming it, none by separation.
  ASSERT_GE(r.open_at_removal, 3u);
  EXPECT_EQ(r.removal_events.size(), r.open_at_removal);
  for (const ContactEvent& e : r.removal_events) {
    EXPECT_TRUE(e.particle_id == r.removed_id ||
                (e.kind == ContactKind::bead_bead && e.partner == r.removed_id));
    EXPECT_FALSE(e.ended_by_separation);
  }
  // Every event, those the removal ended among them, and every increment add up to the
  // ledger's losses: nothing of the removed contacts is lost or counted twice.
  const ChannelEnergies ledger_J = r.end.channel_J - r.start.channel_J;
  expect_close(r.events_J, ledger_J, "events");
  expect_close(r.increments_J, ledger_J, "increments");
  EXPECT_GT(ledger_J.losses(), 0.0);
  EXPECT_EQ(r.spectrum_events, r.events);
}

TEST(ParticleRemoval, TheSameForAnyThreadCount) {
  const Removal one = remove_busiest(1);
  const Removal two = remove_busiest(2);
  EXPECT_EQ(one.removed_id, two.removed_id);
  EXPECT_EQ(one.events, two.events);
  EXPECT_EQ(std::memcmp(&one.end.channel_J, &two.end.channel_J, sizeof(ChannelEnergies)), 0);
  EXPECT_EQ(one.end.stored, two.end.stored);
}

TEST(ParticleRemoval, AnIdNotInTheRunIsRefused) {
  Simulation sim = test::stirred_box(20, spec(), 1);
  EXPECT_THROW(sim.remove_particle(1000000), std::invalid_argument);
  sim.remove_particle(3);
  EXPECT_THROW(sim.remove_particle(3), std::invalid_argument);
  sim.step();  // (before the first step: no lists yet)
  EXPECT_EQ(sim.particles().size(), 19u);
}

}  // namespace
}  // namespace stirdem

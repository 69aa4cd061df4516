// SPDX-License-Identifier: MIT
// The watchdog: quiet for a sound mill, and each of its checks names the particle that went
// wrong (a bead outside the chamber, a bead deep inside a wall, a non-finite state), or the
// window whose energy balance is off.

#include <gtest/gtest.h>

#include "stirdem/app/mill_job.hpp"
#include "stirdem/app/watchdog.hpp"
#include "stirdem/case/mill_case.hpp"
#include "support/cli.hpp"

namespace stirdem {
namespace {

// The small pin mill filled (the checks look at step 0 and every kDeepCheckSteps after it).
struct FilledMill {
  MillCase c = parse_mill_case(test::read_text(test::example("08_small_pin_mill")), "small");
  Simulation sim{c.setup, c.settings};
  FilledMill() { fill_mill(sim, c); }
};

TEST(Watchdog, QuietForASoundMill) {
  FilledMill m;
  m.sim.initialize();
  BalanceWatch balance(m.sim);
  while (m.sim.step_count() < 2 * kEnergyBalanceWindowSteps) {
    m.sim.step();
    ASSERT_FALSE(watchdog(m.sim)) << *watchdog(m.sim);
    ASSERT_FALSE(outside_chamber(m.sim, m.c.mill)) << *outside_chamber(m.sim, m.c.mill);
    ASSERT_FALSE(balance.check(m.sim)) << *balance.check(m.sim);
  }
}

// Energy that comes from nowhere (a bead added at 100 m/s halfway through a window, which no work
// brought in) is the window's residual: the balance check stops the run, naming the window.
TEST(Watchdog, AnEnergyBalanceThatIsOffStopsTheRun) {
  FilledMill m;
  m.sim.initialize();
  BalanceWatch balance(m.sim);
  for (std::uint64_t k = 0; k < kEnergyBalanceWindowSteps / 2; ++k) m.sim.step();
  m.sim.add_particle({{0.0, 0.02, 0.05}, {100.0, 0.0, 0.0}, {}, 0.003, 0});
  std::optional<std::string> why;
  while (!why && m.sim.step_count() < 2 * kEnergyBalanceWindowSteps) {
    m.sim.step();
    why = balance.check(m.sim);
  }
  ASSERT_TRUE(why);
  EXPECT_EQ(m.sim.step_count(), kEnergyBalanceWindowSteps);
  EXPECT_NE(why->find("the energy balance over steps 0 to " +
                      std::to_string(kEnergyBalanceWindowSteps) + " is off by "),
            std::string::npos)
      << *why;
}

TEST(Watchdog, ABeadOutsideTheChamberIsNamed) {
  FilledMill m;
  // (Placed there: a wall would push it back in within a step, the check being for one that
  // passed through.)
  const std::uint32_t id = m.sim.add_particle({{0.5, 0.0, 0.02}, {}, {}, 0.003, 0});
  m.sim.initialize();
  const auto why = outside_chamber(m.sim, m.c.mill);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("particle " + std::to_string(id) + " (beads) left the chamber, at (0.5"),
            std::string::npos)
      << *why;
}

TEST(Watchdog, ABeadDeepInTheFloorIsNamed) {
  const MillCase c = parse_mill_case(test::read_text(test::example("08_small_pin_mill")), "small");
  Simulation sim(c.setup, c.settings);  // (empty: the bead meets only the floor)
  const std::uint32_t id = sim.add_particle({{0.0, 0.02, 0.0005}, {}, {}, 0.003, 0});
  sim.initialize();
  const auto why = watchdog(sim);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("particle " + std::to_string(id) + " (beads) is "), std::string::npos)
      << *why;
  EXPECT_NE(why->find("% of its radius inside shape \"floor\""), std::string::npos) << *why;
}

}  // namespace
}  // namespace stirdem

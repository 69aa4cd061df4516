// SPDX-License-Identifier: MIT
// The mill's physics checks on the small pin mill (examples/08_small_pin_mill): the energy
// balance over the sampling window, power against speed, and no power without losses.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>

#include "stirdem/app/mill_job.hpp"
#include "stirdem/case/mill_case.hpp"
#include "support/cli.hpp"

namespace stirdem {
namespace {

std::string small_mill() {
  return test::read_text(test::example("08_small_pin_mill"));
}

MillRunSummary run(const std::string& text, const std::string& name) {
  const MillCase c = parse_mill_case(text, name);
  RunDirectory dir(test::scratch_dir(name) / "run", false);
  const std::atomic<bool> stop{false};
  MillRunSummary s = run_mill(c, dir, stop, nullptr);
  EXPECT_TRUE(s.complete);
  EXPECT_TRUE(s.settled);
  return s;
}

TEST(Mill, EnergyBalancesOverTheSamplingWindow) {
  // Stirrer work = losses + change of stored energy within 1 %.
  const MillRunSummary s = run(small_mill(), "balance");
  EXPECT_GT(s.stirrer_work_J, 0.0);
  EXPECT_LT(std::abs(s.energy_balance_error_rel), 0.01);
  // The ledger and the torque agree: mean torque x angular speed = mean power.
  EXPECT_NEAR(s.torque_mean_N_m * s.speed_rpm * 2 * 3.14159265358979 / 60 / s.power.mean, 1.0,
              0.02);
  std::printf("[measured] small mill: power %.4g +- %.2g W, balance error %.3g\n", s.power.mean,
              s.power.standard_error, s.energy_balance_error_rel);
}

TEST(Mill, PowerIsZeroAtRestAndGrowsWithSpeed) {
  const std::string base =
      test::with(test::with(small_mill(), "spin_up_revolutions = 2", "spin_up_s = 0.4"),
                 "sampling_revolutions = 4", "sampling_s = 0.8");
  const MillRunSummary at_rest = run(test::with(base, "speed_rpm = 300", "speed_rpm = 0"), "rest");
  const MillRunSummary slow = run(test::with(base, "speed_rpm = 300", "speed_rpm = 150"), "slow");
  const MillRunSummary fast = run(base, "fast");
  EXPECT_EQ(at_rest.power.mean, 0.0);
  EXPECT_EQ(at_rest.stirrer_work_J, 0.0);
  const double slow_vs_rest = slow.power.mean / slow.power.standard_error;
  const double fast_vs_slow = (fast.power.mean - slow.power.mean) /
                              std::hypot(fast.power.standard_error, slow.power.standard_error);
  EXPECT_GT(slow_vs_rest, 3.0);
  EXPECT_GT(fast_vs_slow, 3.0);
  std::printf(
      "[measured] small mill power: 0 rpm %.3g W, 150 rpm %.4g +- %.2g W, 300 rpm %.4g +- %.2g W\n",
      at_rest.power.mean, slow.power.mean, slow.power.standard_error, fast.power.mean,
      fast.power.standard_error);
}

TEST(Mill, WithoutLossesTheMeanPowerVanishes) {
  // e = 1, no friction, no dashpots: in a steady state the stirrer's power is what the
  // contacts dissipate, zero. (With frictionless walls the energy in the rotating frame is
  // conserved, so the charge cannot heat up without bound.)
  std::string text = test::with(small_mill(), "restitution = 0.3", "restitution = 1.0");
  text = test::with(text, "sliding_friction = 0.4", "sliding_friction = 0.0");
  text = test::with(text, "spin_up_revolutions = 2", "spin_up_revolutions = 4");
  text = test::with(text, "[run]", "[run]\nsettle_max_s = 0.3");
  const MillCase c = parse_mill_case(text, "elastic");
  RunDirectory dir(test::scratch_dir("elastic") / "run", false);
  const std::atomic<bool> stop{false};
  const MillRunSummary s = run_mill(c, dir, stop, nullptr);
  const MillRunSummary lossy = run(small_mill(), "lossy");
  EXPECT_EQ(s.dissipation_W(), 0.0);
  EXPECT_LT(std::abs(s.power.mean), 3.0 * s.power.standard_error);
  EXPECT_LT(std::abs(s.power.mean), 0.05 * lossy.power.mean);
  std::printf("[measured] lossless small mill: power %.3g +- %.2g W (lossy: %.4g W)\n",
              s.power.mean, s.power.standard_error, lossy.power.mean);
}

}  // namespace
}  // namespace stirdem

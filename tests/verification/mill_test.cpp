// SPDX-License-Identifier: MIT
// The mill's physics checks on the small pin mill (examples/08_small_pin_mill): the energy
// balance over the sampling window, power against speed, no power without losses, and the
// stages: a soft preparation gives the power of a full-stiffness one, the spin-up ends on the
// settled power and the sampling on the power's standard error, the window taking in the
// spin-up's settled part.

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

// The small mill's stages, from `preparation`, with a fixed sampling window of 12 revolutions.
std::string staged_mill(const std::string& preparation, const std::string& spin_up) {
  std::string text = test::with(small_mill(), "spin_up_revolutions = 2", spin_up);
  text = test::with(text, "sampling_revolutions = 4", "sampling_revolutions = 12");
  return test::with(text, "[run]", "[run]\npreparation = \"" + preparation + "\"");
}

TEST(Mill, SoftPreparationGivesThePowerOfAFullOne) {
  // Full stiffness throughout and a fixed spin-up of 2 revolutions, against the soft
  // preparation (settled and stirred for 3 revolutions at 0.055 x the stiffness with a 4.3 x
  // longer step, then raised while stirred for 1 more) and a spin-up that ends on the settled
  // power.
  const MillRunSummary full = run(staged_mill("full", "spin_up_revolutions = 2"), "full");
  const MillRunSummary soft = run(staged_mill("soft", "min_spin_up_revolutions = 0.25"), "soft");
  const double apart = std::abs(soft.power.mean - full.power.mean) /
                       std::hypot(soft.power.standard_error, full.power.standard_error);
  EXPECT_LT(apart, 2.0);
  EXPECT_EQ(full.soft_stiffness_factor, 1.0);
  EXPECT_LT(soft.soft_stiffness_factor, 0.1);
  // The soft stages ran at the longer step, the spin-up and the sampling at the case's. The
  // lengthening by hand: an impact at the tip speed 0.691 m/s may overlap 5 % of the 3 mm
  // radius, so a contact may last pi 0.05 0.003 / 0.691 = 6.82e-4 s, 4.26 times the case's
  // 1.60e-4 s.
  const double dt = full.time_step_s;
  ASSERT_GE(soft.stages.size(), 4u);
  EXPECT_NEAR(soft.stages.front().time_step_s / dt, 4.26, 0.05);
  EXPECT_EQ(soft.stages.back().name, "sampling");
  EXPECT_DOUBLE_EQ(soft.stages.back().time_step_s, dt);
  EXPECT_DOUBLE_EQ(soft.stages[soft.stages.size() - 2].time_step_s, dt);
  EXPECT_EQ(soft.spin_up_end, "settled power (MSER-5)");
  // (MSER's cut moves with the trajectory: 0.51 of the full spin-up at 16 steps per contact,
  // under 0.5 at 20.)
  EXPECT_LT(soft.spin_up_s, 0.6 * full.spin_up_s);
  EXPECT_LT(std::abs(soft.energy_balance_error_rel), 0.01);
  std::printf(
      "[measured] small mill power: full preparation %.4g +- %.2g W, soft %.4g +- %.2g W "
      "(%.2f standard errors apart); spin-up at the case's stiffness: full %.3g s, soft %.3g s\n",
      full.power.mean, full.power.standard_error, soft.power.mean, soft.power.standard_error, apart,
      full.spin_up_s, soft.spin_up_s);
}

TEST(Mill, TheRiseStirsForItsRevolutionsInEqualStepsAtEachStiffness) {
  std::string text = test::with(small_mill(), "spin_up_revolutions = 2",
                                "spin_up_revolutions = 0.25\nrise_revolutions = 0.5");
  text = test::with(text, "sampling_revolutions = 4", "sampling_revolutions = 1");
  const MillRunSummary s = run(text, "rise");
  double rise_s = 0.0, steps_s = 0.0;  // (steps_s: one step at each stiffness)
  std::vector<std::uint64_t> steps;
  for (const StageTime& st : s.stages) {
    if (!st.name.starts_with("rise to")) continue;
    rise_s += st.simulated_s;
    steps_s += st.time_step_s;
    steps.push_back(st.steps);
  }
  ASSERT_GE(steps.size(), 2u);
  for (std::uint64_t n : steps) EXPECT_EQ(n, steps.front());
  EXPECT_GT(steps.front(), 400u);  // (more than rise_steps)
  // Whole steps: at most one step more at each stiffness than the half revolution asks.
  const double asked_s = 0.5 * 60.0 / s.speed_rpm;
  EXPECT_GE(rise_s, asked_s - 1e-12);
  EXPECT_LT(rise_s, asked_s + steps_s);
  EXPECT_LT(std::abs(s.energy_balance_error_rel), 0.01);
}

TEST(Mill, TheWindowTakesInTheSpinUpAfterMsersCut) {
  // Both stages end on what is measured: the window starts where MSER-5 cut the spin-up's
  // power series (at a power interval), so the spin-up's settled part is sampled, not stepped
  // again. The same run with the window at the spin-up's end follows the same trajectory
  // through the spin-up and samples from there.
  std::string text = test::with(small_mill(), "spin_up_revolutions = 2",
                                "min_spin_up_revolutions = 0.5\nmax_spin_up_revolutions = 6");
  text = test::with(text, "sampling_revolutions = 4",
                    "target_sem_rel = 0.05\nmax_sampling_revolutions = 60");
  const MillRunSummary in = run(text, "window_in");
  const MillRunSummary after =
      run(test::with(text, "[run]", "[run]\nwindow_from_settled_spin_up = false"), "window_after");
  ASSERT_EQ(in.spin_up_end, "settled power (MSER-5)");
  ASSERT_EQ(after.spin_up_end, in.spin_up_end);
  const StageTime& spin_in = in.stages[in.stages.size() - 2];
  const StageTime& sampled_in = in.stages.back();
  ASSERT_EQ(spin_in.name, "spin-up");
  // The spin-up stepped as far in both; its settled part is the window's start.
  EXPECT_EQ(spin_in.steps, after.stages[after.stages.size() - 2].steps);
  EXPECT_GT(in.window_in_spin_up_s, 0.0);
  EXPECT_NEAR(in.spin_up_s + in.window_in_spin_up_s, spin_in.simulated_s, 1e-9);
  EXPECT_NEAR(in.sampling_s, in.window_in_spin_up_s + sampled_in.simulated_s, 1e-9);
  EXPECT_NEAR(after.spin_up_s, spin_in.simulated_s, 1e-12);
  EXPECT_EQ(after.window_in_spin_up_s, 0.0);
  // MSER cuts at most half the series: at least half the spin-up is in the window.
  EXPECT_GE(in.window_in_spin_up_s, 0.5 * spin_in.simulated_s - 2.0 * in.time_step_s);
  EXPECT_EQ(in.sampling_end, "target standard error");
  EXPECT_LE(in.power.standard_error, 0.05 * in.power.mean);
  EXPECT_LT(std::abs(in.energy_balance_error_rel), 0.01);
  const double apart = std::abs(in.power.mean - after.power.mean) /
                       std::hypot(in.power.standard_error, after.power.standard_error);
  EXPECT_LT(apart, 2.0);
  std::printf(
      "[measured] small mill, window from MSER's cut: %.4g +- %.2g W over %.3g s (%.3g s of it "
      "in the spin-up, %.3g s stepped for it); from the spin-up's end: %.4g +- %.2g W over "
      "%.3g s\n",
      in.power.mean, in.power.standard_error, in.sampling_s, in.window_in_spin_up_s,
      sampled_in.simulated_s, after.power.mean, after.power.standard_error, after.sampling_s);
}

TEST(Mill, SamplingEndsAtTheTargetStandardError) {
  std::string text = test::with(small_mill(), "sampling_revolutions = 4",
                                "target_sem_rel = 0.05\nmax_sampling_revolutions = 60");
  const MillRunSummary s = run(text, "target");
  EXPECT_EQ(s.sampling_end, "target standard error");
  EXPECT_LE(s.power.standard_error, 0.05 * s.power.mean);
  // Ended well before the most, after at least the least (1 revolution, 32 intervals).
  const double revolution_s = 60.0 / s.speed_rpm;
  EXPECT_LT(s.sampling_s, 30.0 * revolution_s);
  EXPECT_GE(s.sampling_s, 1.0 * revolution_s - s.time_step_s);
  // A target of 0 samples to the most.
  text = test::with(text, "target_sem_rel = 0.05\nmax_sampling_revolutions = 60",
                    "target_sem_rel = 0\nmax_sampling_revolutions = 2");
  const MillRunSummary most = run(text, "most");
  EXPECT_EQ(most.sampling_end, "most");
  EXPECT_NEAR(most.sampling_s, 2.0 * revolution_s, most.time_step_s);
  std::printf("[measured] small mill sampled %.3g s to a standard error of %.2g %%\n", s.sampling_s,
              100.0 * s.power.standard_error / s.power.mean);
}

}  // namespace
}  // namespace stirdem

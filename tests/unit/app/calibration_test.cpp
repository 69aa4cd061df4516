// SPDX-License-Identifier: MIT
// The calibration search on made-up runs: a noisy response with a known root.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "stirdem/app/calibration.hpp"
#include "stirdem/core/error.hpp"

namespace stirdem {
namespace {

// A power that grows with friction as the small mill's does (convex), with noise of a known
// standard error.
Evaluation noisy_run(const std::vector<double>& x, double sem, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, sem);
  return {x, {0.4 + 1.2 * x[0] + 1.5 * x[0] * x[0] + noise(rng)}, {sem}, true};
}

const CalibrationRange kFriction{"contact.sliding_friction", 0.1, 0.6};

TEST(Calibration, FindsTheRootWithinTheTolerance) {
  // 0.4 + 1.2 x + 1.5 x^2 = 1.0 at x = 0.3123; the tolerance 0.03 (3 %) is 3 standard errors.
  std::mt19937_64 rng(11);
  const CalibrationTarget target{"power_mean_W", 1.0, 0.03};
  const CalibrationResult r =
      calibrate({kFriction}, {target}, 8,
                [&](const std::vector<double>& x, std::size_t) { return noisy_run(x, 0.01, rng); });
  ASSERT_TRUE(r.x.has_value()) << r.ended_by;
  EXPECT_EQ(r.ended_by.rfind("converged", 0), 0u) << r.ended_by;
  const double root = (-1.2 + std::sqrt(1.44 + 4 * 1.5 * 0.6)) / 3.0;
  // Within the tolerance on the response, so within 0.03 / slope (2.14) + noise of x.
  EXPECT_NEAR(r.x->at(0), root, 0.03 / 2.14 + 3 * 0.01 / 2.14);
  EXPECT_LE(r.evaluations.size(), 6u);
  EXPECT_LE(std::abs(r.evaluations.back().value[0] - 1.0), 0.03);
}

TEST(Calibration, SaysWhenTheRangeDoesNotBracketTheTarget) {
  std::mt19937_64 rng(3);
  const CalibrationResult r = calibrate(
      {{"contact.sliding_friction", 0.5, 0.6}}, {{"power_mean_W", 1.0, 0.03}}, 8,
      [&](const std::vector<double>& x, std::size_t) { return noisy_run(x, 0.001, rng); });
  EXPECT_FALSE(r.x.has_value());
  EXPECT_EQ(r.evaluations.size(), 2u);
  EXPECT_EQ(r.ended_by.rfind("not bracketed", 0), 0u) << r.ended_by;
}

TEST(Calibration, StopsAtTheMostRunsOrTheNoise) {
  // A tolerance far below the noise: the ends soon differ by less than their noise, or the
  // runs run out; either way it says so.
  std::mt19937_64 rng(5);
  const CalibrationResult r =
      calibrate({kFriction}, {{"power_mean_W", 1.0, 1e-6}}, 5,
                [&](const std::vector<double>& x, std::size_t) { return noisy_run(x, 0.05, rng); });
  EXPECT_LE(r.evaluations.size(), 5u);
  EXPECT_TRUE(r.ended_by.rfind("the most runs", 0) == 0 ||
              r.ended_by.rfind("within the noise", 0) == 0)
      << r.ended_by;
}

TEST(Calibration, TwoOptionsAgainstTwoTargets) {
  // Power rising with friction and falling a little with restitution; the normal share rising
  // with restitution and falling with friction (as the demo mill's do), with noise. The
  // made-up truth: friction 0.27, restitution 0.55.
  std::mt19937_64 rng(17);
  std::normal_distribution<double> noise(0.0, 1.0);
  auto respond = [&](const std::vector<double>& x, std::size_t) {
    const double mu = x[0], e = x[1];
    const double power = 40 + 450 * mu - 30 * e + 150 * mu * mu + 1.0 * noise(rng);
    const double share = 0.35 - 0.3 * mu + 0.4 * e + 0.1 * mu * e + 0.002 * noise(rng);
    return Evaluation{x, {power, share}, {1.0, 0.002}, true};
  };
  const double mu = 0.27, e = 0.55;
  const double power = 40 + 450 * mu - 30 * e + 150 * mu * mu;
  const double share = 0.35 - 0.3 * mu + 0.4 * e + 0.1 * mu * e;
  const CalibrationResult r = calibrate(
      {kFriction, {"contact.restitution", 0.2, 0.9}},
      {{"power_mean_W", power, 3.0}, {"normal_share_of_dissipation", share, 0.006}}, 10, respond);
  ASSERT_TRUE(r.x.has_value()) << r.ended_by;
  EXPECT_EQ(r.ended_by.rfind("converged", 0), 0u) << r.ended_by;
  EXPECT_LE(r.evaluations.size(), 8u);
  // Within the tolerances on the targets: friction to about 3 / 530, restitution 0.006 / 0.4.
  EXPECT_NEAR(r.x->at(0), mu, 0.02);
  EXPECT_NEAR(r.x->at(1), e, 0.04);
}

TEST(Calibration, ParsesTargetsAndRanges) {
  const CalibrationTarget a = parse_calibration_target("power_mean_W=121+-3");
  EXPECT_EQ(a.key, "power_mean_W");
  EXPECT_DOUBLE_EQ(a.value, 121.0);
  EXPECT_DOUBLE_EQ(a.tolerance, 3.0);
  EXPECT_DOUBLE_EQ(parse_calibration_target("power_mean_W=121+-5%").tolerance, 6.05);
  EXPECT_DOUBLE_EQ(parse_calibration_target("power_mean_W=100").tolerance, 2.0);
  const CalibrationRange r = parse_calibration_range("contact.sliding_friction=0.1:0.6");
  EXPECT_EQ(r.key, "contact.sliding_friction");
  EXPECT_DOUBLE_EQ(r.low, 0.1);
  EXPECT_DOUBLE_EQ(r.high, 0.6);
  EXPECT_THROW(parse_calibration_range("contact.sliding_friction=0.6:0.1"), InputError);
  EXPECT_THROW(parse_calibration_range("contact.sliding_friction=0.1"), InputError);
  EXPECT_THROW(parse_calibration_target("power_mean_W=1+-0"), InputError);
  EXPECT_THROW(parse_calibration_target("power_mean_W"), InputError);
}

}  // namespace
}  // namespace stirdem

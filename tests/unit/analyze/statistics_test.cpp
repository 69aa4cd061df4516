// SPDX-License-Identifier: MIT
// Block-averaged standard error, and the spectra's energy classes.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "stirdem/analyze/spectra.hpp"
#include "stirdem/analyze/statistics.hpp"

namespace stirdem {
namespace {

TEST(Statistics, IndependentSamples) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(10.0, 2.0);
  std::vector<double> v(4096);
  for (double& x : v) x = noise(rng);
  const SeriesStatistics s = series_statistics(v);
  EXPECT_NEAR(s.mean, 10.0, 0.15);
  EXPECT_NEAR(s.standard_deviation, 2.0, 0.1);
  // sigma / sqrt(n) = 0.03125; blocking takes the largest level, a little above.
  EXPECT_NEAR(s.standard_error / (2.0 / 64.0), 1.0, 0.35);
}

TEST(Statistics, CorrelatedSamplesNeedBlocking) {
  // AR(1) with phi = 0.9: the error of the mean is sqrt((1 + phi)/(1 - phi)) = 4.36 times the
  // naive sigma / sqrt(n).
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double phi = 0.9;
  std::vector<double> v(1 << 16);
  double x = 0.0;
  for (double& y : v) y = x = phi * x + noise(rng);
  const SeriesStatistics s = series_statistics(v);
  const double naive = s.standard_deviation / std::sqrt(static_cast<double>(v.size()));
  EXPECT_NEAR(s.standard_error / naive, std::sqrt((1 + phi) / (1 - phi)), 0.8);
}

TEST(EnergyClasses, LinearClassesAreTheLegacyOnes) {
  // Class k holds (k-1) w < E <= k w; its label in the legacy file is k w.
  const EnergyClasses c{false, 0.0, 0.05};
  EXPECT_EQ(c.index_of(0.0), 0);
  EXPECT_EQ(c.index_of(0.01), 1);
  EXPECT_EQ(c.index_of(0.05), 1);
  EXPECT_EQ(c.index_of(0.0500001), 2);
  EXPECT_DOUBLE_EQ(c.upper_J(2), 0.1);
}

TEST(EnergyClasses, LogClasses) {
  const EnergyClasses c{true, 5.0, 0.0};
  const int k = c.index_of(3e-5);
  EXPECT_LE(c.lower_J(k), 3e-5);
  EXPECT_GT(c.upper_J(k), 3e-5);
  EXPECT_NEAR(c.upper_J(k) / c.lower_J(k), std::pow(10.0, 0.2), 1e-12);
}

}  // namespace
}  // namespace stirdem

// SPDX-License-Identifier: MIT
// The batch grinding population balance against its analytical solutions: a mono-size feed's
// first-order decay, Reid's solution (1965) for distinct rates, the limit where two rates are
// equal, and the mass kept over many steps of changing rates.

#include "stirdem/grind/population_balance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace stirdem {
namespace {

// A root-2 sieve series from 1.18 mm down, and the pan.
SizeClasses sieve_series(int sieves) {
  std::vector<double> a;
  for (int k = 0; k < sieves; ++k) a.push_back(1.18e-3 * std::pow(2.0, -0.5 * k));
  return SizeClasses(a);
}

TEST(BreakageFunction, IsAustinsCumulativeForm) {
  const BreakageFunction b{0.6, 0.9, 3.5};
  // B(x, y) = phi (x/y)^gamma + (1 - phi) (x/y)^beta (Austin and Luckie 1972).
  EXPECT_NEAR(b.cumulative(0.5), 0.6 * std::pow(0.5, 0.9) + 0.4 * std::pow(0.5, 3.5), 1e-15);
  EXPECT_EQ(b.cumulative(1.0), 1.0);
  EXPECT_EQ(b.cumulative(0.0), 0.0);
}

TEST(BreakageMatrix, EachClassesFragmentsSumToOneAndFallFiner) {
  const SizeClasses c = sieve_series(10);
  const auto b = breakage_matrix(c, {0.6, 0.9, 3.5});
  for (int j = 0; j + 1 < c.count(); ++j) {
    double sum = 0.0;
    for (int i = 0; i < c.count(); ++i) {
      if (i <= j) {
        EXPECT_EQ(b[i][j], 0.0);
      }
      sum += b[i][j];
    }
    EXPECT_NEAR(sum, 1.0, 1e-14) << "class " << j;
  }
  // The pan does not break.
  for (int i = 0; i < c.count(); ++i) EXPECT_EQ(b[i][c.count() - 1], 0.0);
}

TEST(BatchGrinding, AMonoSizeFeedDecaysAsExpMinusSt) {
  const SizeClasses c = sieve_series(8);
  std::vector<double> feed(8, 0.0);
  feed[0] = 0.85;
  BatchGrinding g(breakage_matrix(c, {0.6, 0.9, 3.5}), feed);
  std::vector<double> rates(8, 0.3);
  rates[0] = 0.07;
  for (int step = 1; step <= 50; ++step) {
    g.advance(rates, 0.4);
    // First-order breakage of the top class: m_0 = m_0(0) exp(-S_0 t).
    EXPECT_NEAR(g.mass()[0] / (0.85 * std::exp(-0.07 * 0.4 * step)), 1.0, 1e-12);
  }
  EXPECT_NEAR(g.total_mass(), 0.85, 1e-12 * 0.85);
}

// Reid (1965): with distinct rates, m_i(t) = sum_{j<=i} a_ij exp(-S_j t), a_ij = (sum_{k=j}^{i-1}
// b_ik S_k a_kj) / (S_i - S_j) for j < i and a_ii = m_i(0) - sum_{j<i} a_ij.
std::vector<double> reid(const std::vector<std::vector<double>>& b, const std::vector<double>& s,
                         const std::vector<double>& m0, double t) {
  const std::size_t n = m0.size();
  std::vector<std::vector<double>> a(n, std::vector<double>(n, 0.0));
  std::vector<double> m(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    double off = 0.0;
    for (std::size_t j = 0; j < i; ++j) {
      double sum = 0.0;
      for (std::size_t k = j; k < i; ++k) sum += b[i][k] * s[k] * a[k][j];
      a[i][j] = sum / (s[i] - s[j]);
      off += a[i][j];
    }
    a[i][i] = m0[i] - off;
    for (std::size_t j = 0; j <= i; ++j) m[i] += a[i][j] * std::exp(-s[j] * t);
  }
  return m;
}

TEST(BatchGrinding, MatchesReidsSolution) {
  const SizeClasses c = sieve_series(12);
  const auto b = breakage_matrix(c, {0.55, 1.1, 4.0});
  std::vector<double> rates(12), feed(12, 0.0);
  // Austin's S_i = a x_i^alpha (sizes in mm), distinct; the pan's zero.
  for (int i = 0; i < 12; ++i) rates[i] = 0.2 * std::pow(c.upper_m(i) / 1e-3, 1.2);
  rates[11] = 0.0;
  feed[0] = 0.6, feed[1] = 0.25, feed[2] = 0.15;
  BatchGrinding g(b, feed);
  for (int step = 0; step < 40; ++step) g.advance(rates, 0.25);
  const std::vector<double> expected = reid(b, rates, feed, 40 * 0.25);
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(g.mass()[i], expected[i], 1e-9) << "class " << i;
}

TEST(BatchGrinding, HoldsWhereTwoRatesAreEqual) {
  // Three classes, the two above the pan at the same rate S: m_1 = b_10 S t exp(-S t) m_0(0),
  // Reid's limit as S_1 -> S_0.
  const std::vector<std::vector<double>> b{{0, 0, 0}, {0.7, 0, 0}, {0.3, 1.0, 0}};
  BatchGrinding g(b, {1.0, 0.0, 0.0});
  const double s = 0.5, t = 3.0;
  g.advance({s, s, 0.0}, t);
  EXPECT_NEAR(g.mass()[1], 0.7 * s * t * std::exp(-s * t), 1e-13);
  EXPECT_NEAR(g.total_mass(), 1.0, 1e-14);
}

TEST(BatchGrinding, KeepsTheMassOverManyStepsOfChangingRates) {
  const SizeClasses c = sieve_series(16);
  std::vector<double> feed(16, 0.0);
  feed[0] = 0.85;
  BatchGrinding g(breakage_matrix(c, {0.5, 0.8, 3.0}), feed);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 2.0);
  for (int step = 0; step < 2000; ++step) {
    std::vector<double> rates(16);
    for (double& r : rates) r = u(rng);
    g.advance(rates, 0.05);
    for (double m : g.mass()) ASSERT_GE(m, -1e-15);
  }
  EXPECT_NEAR(g.total_mass() / 0.85, 1.0, 1e-12);
  // Most of it ground into the pan by now.
  EXPECT_GT(g.mass().back(), 0.5 * 0.85);
}

TEST(FractureEnergy, TheMedianBreaksHalfAndTheSpreadIsTheLogNormals) {
  // Silica-like numbers: E_inf 100 J/kg, d0 1 mm, phi 1.2, sigma 0.7.
  const FractureEnergy f{100.0, 1e-3, 1.2, 0.7};
  const double d = 0.6e-3;
  const double e50 = 100.0 * (1.0 + std::pow(1e-3 / d, 1.2));
  EXPECT_NEAR(f.median_J_kg(d), e50, 1e-12 * e50);
  // Events all at one energy: half the particles at the median, 84.13 % one sigma above it,
  // 15.87 % one below (the normal distribution's Phi(+-1)).
  EXPECT_NEAR(f.breakage_probability(e50, d), 0.5, 1e-15);
  EXPECT_NEAR(f.breakage_probability(e50 * std::exp(0.7), d), 0.841344746068543, 1e-12);
  EXPECT_NEAR(f.breakage_probability(e50 * std::exp(-0.7), d), 0.158655253931457, 1e-12);
  EXPECT_EQ(f.breakage_probability(0.0, d), 0.0);
  // Finer particles are stronger (a larger median).
  EXPECT_GT(f.median_J_kg(0.3e-3), f.median_J_kg(0.6e-3));
}

TEST(BatchGrinding, RefusesABreakageMatrixThatLosesMass) {
  EXPECT_THROW(BatchGrinding({{0, 0}, {0.9, 0}}, {1.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(SizeClasses({1e-3}), std::invalid_argument);
  EXPECT_THROW(SizeClasses({1e-3, 2e-3}), std::invalid_argument);
}

}  // namespace
}  // namespace stirdem

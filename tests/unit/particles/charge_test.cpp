// SPDX-License-Identifier: MIT
// Size distributions of the charge and the loose layered fill.

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "stirdem/core/constants.hpp"
#include "stirdem/particles/charge.hpp"

namespace stirdem {
namespace {

double sphere_mass(double rho, double d) {
  return rho * pi / 6 * d * d * d;
}

TEST(Charge, ListedSizesInEqualMasses) {
  // The lab mill's real charge: 7.01 kg of 4, 5, 6 mm beads in equal masses, ~31,500 beads.
  Species s;
  s.density_kg_m3 = 4000;
  s.sizes.listed = true;
  s.sizes.diameters_m = {0.004, 0.005, 0.006};
  s.sizes.mass_fractions = {1.0 / 3, 1.0 / 3, 1.0 / 3};
  s.mass_kg = 7.01;
  std::mt19937_64 rng(1);
  const std::vector<double> d = draw_diameters(s, rng);
  for (double size : s.sizes.diameters_m) {
    const auto n = std::count(d.begin(), d.end(), size);
    EXPECT_NEAR(n * sphere_mass(4000, size), 7.01 / 3, sphere_mass(4000, size));
  }
  EXPECT_NEAR(static_cast<double>(d.size()), 31500, 100);
  EXPECT_EQ(s.sizes.class_of(0.0049), 1u);
  EXPECT_EQ(s.sizes.class_name(2), "6 mm");
}

TEST(Charge, UniformRangeReachesTheMass) {
  Species s;
  s.density_kg_m3 = 4000;
  s.sizes.min_diameter_m = 0.014;
  s.sizes.max_diameter_m = 0.016;
  s.mass_kg = 7.01;
  std::mt19937_64 rng(3);
  const std::vector<double> d = draw_diameters(s, rng);
  double mass = 0;
  for (double x : d) {
    EXPECT_GE(x, 0.014);
    EXPECT_LE(x, 0.016);
    mass += sphere_mass(4000, x);
  }
  EXPECT_NEAR(mass, 7.01, sphere_mass(4000, 0.016));
}

TEST(Charge, LayeredPackingHasNoOverlapsAndStaysInside) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0.004, 0.006);
  std::vector<double> d(3000);
  for (double& x : d) x = u(rng);
  std::sort(d.begin(), d.end(), std::greater<>());
  const Shape shaft{"shaft", FiniteCylinder{{0, 0, 0.02}, {0, 0, 0.1}, 0.01}, 0, -1};
  const Shape wall{"wall", CylinderShell{{0, 0, 0}, {0, 0, 1}, 0.05}, 0, -1};
  const std::vector<PlacedShape> shapes{PlacedShape(shaft, nullptr), PlacedShape(wall, nullptr)};
  const std::vector<Vec3> x = layered_packing(d, {-0.05, -0.05, 0.0}, {0.05, 0.05, 0.1}, shapes);
  ASSERT_EQ(x.size(), d.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_LE(std::hypot(x[i].x, x[i].y) + d[i] / 2, 0.05 + 1e-12);
    EXPECT_GE(x[i].z - d[i] / 2, -1e-12);
    EXPECT_GE(shapes[0].query(x[i]).distance_m, d[i] / 2 - 1e-12);
    for (std::size_t j = 0; j < i; ++j)
      ASSERT_GE(norm(x[i] - x[j]), (d[i] + d[j]) / 2) << i << " " << j;
  }
}

}  // namespace
}  // namespace stirdem

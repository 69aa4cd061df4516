// SPDX-License-Identifier: MIT
// The slurry's closures against their sources' numbers and limits.

#include "stirdem/dynamics/slurry.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace stirdem {
namespace {

TEST(SlurryProperties, KriegerDoughertyMeetsEinsteinWhenDilute) {
  // (1 - phi/phi_m)^(-2.5 phi_m) = 1 + 2.5 phi + O(phi^2): at phi = 1e-4 the second-order term
  // is below 1e-7.
  for (double phi_max : {0.58, 0.6, 0.64})
    EXPECT_NEAR(krieger_dougherty_relative_viscosity(1e-4, phi_max),
                einstein_relative_viscosity(1e-4), 1e-7);
  // phi/phi_m = 0.45 with phi_m = 0.6: 0.55^-1.5.
  EXPECT_NEAR(krieger_dougherty_relative_viscosity(0.27, 0.6), std::pow(0.55, -1.5), 1e-12);
}

TEST(SlurryProperties, TheLabSlurryMixes) {
  // 850 g of silica sand (2670 kg/m3) in 850 g of water: 318.4 + 850 cm3 (water at 1000 kg/m3).
  SlurryRecipe r;
  r.solids_mass_kg = 0.85;
  r.solids_density_kg_m3 = 2670;
  r.liquid_mass_kg = 0.85;
  r.liquid_density_kg_m3 = 1000;
  r.liquid_viscosity_Pa_s = 1e-3;
  const SlurryProperties p = mix_slurry(r);
  const double solids_m3 = 0.85 / 2670;
  EXPECT_NEAR(p.volume_m3, solids_m3 + 0.85e-3, 1e-12);
  EXPECT_NEAR(p.density_kg_m3, 1.7 / (solids_m3 + 0.85e-3), 1e-9);
  EXPECT_NEAR(p.solids_volume_fraction, 0.2725, 5e-4);
  EXPECT_NEAR(p.viscosity_Pa_s, 1e-3 * std::pow(1 - p.solids_volume_fraction / 0.6, -1.5), 1e-15);
}

TEST(Drag, SchillerNaumannFollowsTheStandardDragCurve) {
  // The standard drag curve of a sphere (Clift, Grace and Weber 1978): C_d = 4.2 at Re = 10,
  // 1.09 at 100, 0.46 at 1000.
  EXPECT_NEAR(schiller_naumann_cd(10.0), 4.2, 0.1);
  EXPECT_NEAR(schiller_naumann_cd(100.0), 1.09, 0.03);
  EXPECT_NEAR(schiller_naumann_cd(999.0), 0.46, 0.03);
  EXPECT_EQ(schiller_naumann_cd(2000.0), 0.44);
}

TEST(Drag, EveryLawIsStokesAtVanishingReynoldsNumber) {
  const double mu = 1e-3, rho = 1000, r = 1e-3;
  const double stokes = 6 * pi * mu * r;
  EXPECT_DOUBLE_EQ(drag_coefficient_N_s_m(DragLaw::stokes, rho, mu, r, 1.0, 1.0), stokes);
  EXPECT_NEAR(drag_coefficient_N_s_m(DragLaw::schiller_naumann, rho, mu, r, 1e-12, 1.0) / stokes,
              1.0, 1e-5);
  // Dallavalle's C_d -> 23.04 / Re: Di Felice's single sphere at rest is 0.96 of Stokes.
  EXPECT_NEAR(drag_coefficient_N_s_m(DragLaw::di_felice, rho, mu, r, 1e-12, 1.0) / stokes, 0.96,
              1e-3);
  EXPECT_EQ(drag_coefficient_N_s_m(DragLaw::none, rho, mu, r, 1.0, 1.0), 0.0);
}

TEST(Drag, DiFeliceIsTheForceOfItsDefinition) {
  // F = 1/8 C_d rho pi d^2 eps^(2 - chi) U^2 with Re = eps d U rho / mu (Di Felice 1994).
  const double mu = 2e-3, rho = 1400, r = 7e-4, d = 2 * r;
  for (double eps : {1.0, 0.6, 0.4})
    for (double u : {1e-3, 0.05, 0.5, 3.0}) {
      const double re = eps * d * u * rho / mu;
      const double cd = std::pow(0.63 + 4.8 / std::sqrt(re), 2);
      const double chi = 3.7 - 0.65 * std::exp(-std::pow(1.5 - std::log10(re), 2) / 2);
      const double force = cd * rho * pi * d * d * std::pow(eps, 2 - chi) * u * u / 8;
      EXPECT_NEAR(drag_coefficient_N_s_m(DragLaw::di_felice, rho, mu, r, u, eps) * u / force, 1.0,
                  1e-12)
          << "eps " << eps << " u " << u;
    }
  // The voidage exponent is smallest (3.05) at Re = 10^1.5 and tends to 3.7 far from it.
  EXPECT_NEAR(di_felice_exponent(std::pow(10.0, 1.5)), 3.05, 1e-12);
  EXPECT_NEAR(di_felice_exponent(1e-6), 3.7, 1e-6);
}

TEST(Drag, GidaspowIsErgunsBedAndWenYusSuspension) {
  // Per unit volume beta_V (u - v): Ergun (1952) below eps = 0.8, Wen and Yu (1966) above
  // (Gidaspow 1994); a bead's share beta_V V / (1 - eps).
  const double mu = 2e-3, rho = 1400, r = 7e-4, d = 2 * r;
  const double volume = 4.0 / 3.0 * pi * r * r * r;
  for (double eps : {0.36, 0.5, 0.79})
    for (double u : {1e-3, 0.5}) {
      const double ergun =
          150 * (1 - eps) * (1 - eps) * mu / (eps * d * d) + 1.75 * (1 - eps) * rho * u / d;
      EXPECT_NEAR(drag_coefficient_N_s_m(DragLaw::gidaspow, rho, mu, r, u, eps) /
                      (ergun * volume / (1 - eps)),
                  1.0, 1e-12)
          << "eps " << eps << " u " << u;
    }
  for (double eps : {0.81, 0.95})
    for (double u : {1e-3, 0.5}) {
      const double re = eps * d * u * rho / mu;
      const double cd = 24 / re * (1 + 0.15 * std::pow(re, 0.687));
      const double wen_yu = 0.75 * cd * rho * eps * (1 - eps) * u * std::pow(eps, -2.65) / d;
      EXPECT_NEAR(drag_coefficient_N_s_m(DragLaw::gidaspow, rho, mu, r, u, eps) /
                      (wen_yu * volume / (1 - eps)),
                  1.0, 1e-12)
          << "eps " << eps << " u " << u;
    }
  // A lone bead at rest: Stokes.
  EXPECT_NEAR(
      drag_coefficient_N_s_m(DragLaw::gidaspow, rho, mu, r, 1e-12, 1.0 - 1e-9) / (6 * pi * mu * r),
      1.0, 1e-6);
}

TEST(Lubrication, SqueezeFilmBetweenItsCutOffs) {
  const Lubrication l{1e-3, 1e-4, 1e-6};
  const double r = 1e-3;
  EXPECT_DOUBLE_EQ(l.coefficient_N_s_m(r, 1e-5), 6 * pi * 1e-3 * r * r / 1e-5);
  EXPECT_DOUBLE_EQ(l.coefficient_N_s_m(r, 1e-7), l.coefficient_N_s_m(r, 1e-6));  // held
  EXPECT_EQ(l.coefficient_N_s_m(r, 1e-4), 0.0);                                  // beyond
}

TEST(Lubrication, ThePairFactorIsTheCoefficientOverTheSeparationSquared) {
  // F_i = -c (v . n) n = -(c / |r|^2) (v . r) r, for unequal spheres at gaps across both cut-offs.
  const Lubrication l{2e-3, 2e-4, 2e-6};
  const double ri = 2e-3, rj = 3e-3, reduced = ri * rj / (ri + rj);
  for (double gap : {1e-7, 2e-6, 5e-6, 4e-5, 1.9e-4}) {
    const double dist = ri + rj + gap;
    const double c = l.coefficient_N_s_m(reduced, dist - (ri + rj));  // (the gap as it rounds)
    EXPECT_NEAR(l.pair_factor_N_s_m3(ri, rj, dist) * dist * dist, c, 1e-14 * c) << gap;
  }
  EXPECT_EQ(l.pair_factor_N_s_m3(ri, rj, ri + rj + 2.01e-4), 0.0);
}

TEST(WetRestitution, StokesNumberAndLegendreCurve) {
  // St = m v / (6 pi mu R^2) = (2/9) rho_p v R / mu for a sphere on a wall (Joseph et al. 2001).
  const double rho = 7800, r = 3e-3, v = 0.5, mu = 0.01;
  const double m = rho * 4.0 / 3.0 * pi * r * r * r;
  EXPECT_NEAR(impact_stokes_number(m, v, mu, r), 2.0 / 9.0 * rho * v * r / mu, 1e-9);
  EXPECT_NEAR(wet_restitution_ratio(35.0), std::exp(-1.0), 1e-15);
  EXPECT_LT(wet_restitution_ratio(10.0), 0.031);
  EXPECT_GT(wet_restitution_ratio(1e4), 0.99);
}

}  // namespace
}  // namespace stirdem

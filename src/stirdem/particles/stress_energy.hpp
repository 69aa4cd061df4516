// SPDX-License-Identifier: MIT
#pragma once

namespace stirdem {

// Kwade's stress energy of the grinding media, SE_GM = d^3 rho v_t^2 (J): proportional to the
// kinetic energy of a bead at the stirrer's tip speed (Kwade, Blecher & Schwedes 1996; the
// exponent on v_t is 2, although the seed dissertation prints 3, docs/lab-mill.md).
inline double media_stress_energy_J(double diameter_m, double density_kg_m3, double tip_speed_m_s) {
  return diameter_m * diameter_m * diameter_m * density_kg_m3 * tip_speed_m_s * tip_speed_m_s;
}

}  // namespace stirdem

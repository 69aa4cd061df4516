// SPDX-License-Identifier: MIT
#pragma once

// Circular Couette flow between a cylinder of radius R1 turning at omega and one of radius R2 at
// rest (Landau & Lifshitz, Fluid Mechanics, sec. 18): the references of the fluid's tests.

#include "stirdem/core/constants.hpp"

namespace stirdem::test {

// The torque on a length L of the inner cylinder: 4 pi mu L omega R1^2 R2^2 / (R2^2 - R1^2).
inline double couette_torque_N_m(double viscosity_Pa_s, double omega_rad_s, double r1_m,
                                 double r2_m, double length_m) {
  return 4.0 * pi * viscosity_Pa_s * length_m * omega_rad_s * r1_m * r1_m * r2_m * r2_m /
         (r2_m * r2_m - r1_m * r1_m);
}

// u_theta = A r + B / r, A = -omega R1^2 / (R2^2 - R1^2), B = omega R1^2 R2^2 / (R2^2 - R1^2).
inline double couette_u_theta_m_s(double omega_rad_s, double r_m, double r1_m, double r2_m) {
  const double a = -omega_rad_s * r1_m * r1_m / (r2_m * r2_m - r1_m * r1_m);
  const double b = omega_rad_s * r1_m * r1_m * r2_m * r2_m / (r2_m * r2_m - r1_m * r1_m);
  return a * r_m + b / r_m;
}

}  // namespace stirdem::test

// SPDX-License-Identifier: MIT
#pragma once

// The wet-restitution closure: an impact in a viscous fluid rebounds less, by its Stokes number.
// A contact law's damping uses it (contact_kernel.hpp, ContactTable::with_wet_restitution); the
// slurry that sets it up is a coupling's (coupling/assumed_slurry.hpp).

#include <cmath>

#include "stirdem/core/constants.hpp"

namespace stirdem {

// The Stokes number of an impact, St = m* v / (6 pi mu R*^2) (Joseph et al. 2001; m* and R*
// the pair's effective mass and radius, a wall's R* the bead's radius).
inline double impact_stokes_number(double effective_mass_kg, double impact_speed_m_s,
                                   double viscosity_Pa_s, double effective_radius_m) {
  return effective_mass_kg * impact_speed_m_s /
         (6.0 * pi * viscosity_Pa_s * effective_radius_m * effective_radius_m);
}
// e_wet / e_dry = exp(-St_c / St) (Legendre, Zenit, Daniel and Guiraud 2006, St_c = 35 from the
// data of Joseph et al. 2001 and Gondret et al. 2002).
inline double wet_restitution_ratio(double stokes_number, double critical_stokes = 35.0) {
  return stokes_number > 0.0 ? std::exp(-critical_stokes / stokes_number) : 0.0;
}

}  // namespace stirdem

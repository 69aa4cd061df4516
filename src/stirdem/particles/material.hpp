// SPDX-License-Identifier: MIT
#pragma once

#include <string>

namespace stirdem {

// A material that particles (a species) or shapes (walls, stirrer) are made of.
// Elastic constants enter the Hertz-Mindlin law and the Rayleigh time step.
struct Material {
  std::string name;
  double density_kg_m3 = 0.0;
  double youngs_modulus_Pa = 0.0;
  double poisson_ratio = 0.0;
  // Archard's law, V = K F_n s / H: the hardness H and the dimensionless wear coefficient K
  // (0: not given).
  double hardness_Pa = 0.0;
  double archard_coefficient = 0.0;

  double shear_modulus_Pa() const { return youngs_modulus_Pa / (2.0 * (1.0 + poisson_ratio)); }
};

}  // namespace stirdem

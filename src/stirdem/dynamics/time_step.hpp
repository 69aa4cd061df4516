// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <vector>

#include "stirdem/contact/contact_model.hpp"
#include "stirdem/particles/material.hpp"

namespace stirdem {

// The smallest and largest particle radius of each material that particles are made of
// (materials without particles have count 0).
struct MaterialSizes {
  int count = 0;
  double min_radius_m = 0.0;
  double max_radius_m = 0.0;
};

// The shortest contact of a scene and the time step it allows.
struct TimeStepLimit {
  double shortest_contact_s = 0.0;
  double rayleigh_step_s = 0.0;  // Hertz only (0 for the linear law)
  double max_time_step_s = 0.0;  // the largest step that keeps min_steps_per_contact
  double recommended_s = 0.0;    // what the run uses when the case gives no step
  std::string limiting_pair;     // e.g. "glass-glass" or "glass-wall steel"
};

inline constexpr double min_steps_per_contact = 20.0;
// Hertz: fraction of the Rayleigh step used as the step (EDEM advises 20-40 %).
inline constexpr double rayleigh_fraction = 0.2;

// Rayleigh time step pi R sqrt(rho/G) / (0.1631 nu + 0.8766) (LIGGGHTS
// fix_check_timestep_gran.cpp).
double rayleigh_time_step_s(const Material& m, double radius_m);

// For every pair of particle materials and every particle material against every wall
// material: the linear law's t_c from k_n, m* and e, or the Hertz contact time at the largest
// expected impact speed. The step is t_c / 20 (Hertz: also at most 0.2 of the Rayleigh step).
TimeStepLimit time_step_limit(const std::vector<Material>& materials, const ContactTable& table,
                              const std::vector<MaterialSizes>& particle_sizes,
                              const std::vector<int>& wall_materials, double max_impact_speed_m_s);

}  // namespace stirdem

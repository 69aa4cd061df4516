// SPDX-License-Identifier: MIT
#pragma once

#include <optional>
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
  double recommended_s = 0.0;    // what the run uses when the case gives no time_step_s
  std::string limiting_pair;     // e.g. "glass-glass" or "glass-wall steel"
  // The largest step at which every pair's dashpots stay stable (dashpot_stability), and the
  // dashpot that sets it, e.g. "glass-glass tangential".
  double stable_time_step_s = 0.0;
  std::string stability_dashpot;
  // The stable step in steps per shortest contact.
  double stable_steps_per_contact() const {
    return stable_time_step_s > 0.0 ? shortest_contact_s / stable_time_step_s : 0.0;
  }
};

// The fewest steps per contact a case may ask for, and what it gets when it asks for none; and
// how far above the dashpots' stability limit a step must stay. docs/performance.md, "The step
// chosen by accuracy", measured the demo mill's answer from 8 to 40 steps per contact at
// e = 0.2 (limit 11.3): within its errors of 40 steps from 14 on, the tangential dashpot's loss
// too from 16 = 1.4 x the limit; unstable at 12 and below.
inline constexpr double min_steps_per_contact = 16.0;
inline constexpr double default_steps_per_contact = 16.0;
inline constexpr double stability_margin = 1.4;

// Hertz: fraction of the Rayleigh step used as the step (EDEM advises 20-40 %).
inline constexpr double rayleigh_fraction = 0.2;

// Two lines for `check`: the dashpots' stability limit and the step's margin over it, and the
// bias measured at the nearest step at or below this one's margin (docs/performance.md, "The
// step chosen by accuracy").
std::string describe_step_accuracy(const TimeStepLimit& limit, double steps_per_contact);

// Rayleigh time step pi R sqrt(rho/G) / (0.1631 nu + 0.8766) (LIGGGHTS
// fix_check_timestep_gran.cpp).
double rayleigh_time_step_s(const Material& m, double radius_m);

// For every pair of particle materials and every particle material against every wall
// material: the linear law's t_c from k_n, m* and e, or the Hertz contact time at the largest
// expected impact speed. The step is t_c / steps_per_contact, by default the default's or
// stability_margin times the dashpots' limit, whichever is more (Hertz: also at most 0.2 of
// the Rayleigh step). max_time_step_s keeps both bounds.
TimeStepLimit time_step_limit(const std::vector<Material>& materials, const ContactTable& table,
                              const std::vector<MaterialSizes>& particle_sizes,
                              const std::vector<int>& wall_materials, double max_impact_speed_m_s,
                              std::optional<double> steps_per_contact = std::nullopt);

}  // namespace stirdem

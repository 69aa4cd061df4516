// SPDX-License-Identifier: MIT
#include "stirdem/dynamics/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "stirdem/core/constants.hpp"

namespace stirdem {

double rayleigh_time_step_s(const Material& m, double radius_m) {
  return pi * radius_m * std::sqrt(m.density_kg_m3 / m.shear_modulus_Pa()) /
         (0.1631 * m.poisson_ratio + 0.8766);
}

namespace {
double sphere_mass_kg(const Material& m, double radius_m) {
  return m.density_kg_m3 * 4.0 / 3.0 * pi * radius_m * radius_m * radius_m;
}
}  // namespace

TimeStepLimit time_step_limit(const std::vector<Material>& materials, const ContactTable& table,
                              const std::vector<MaterialSizes>& particle_sizes,
                              const std::vector<int>& wall_materials, double max_impact_speed_m_s) {
  TimeStepLimit limit;
  limit.shortest_contact_s = std::numeric_limits<double>::infinity();
  double rayleigh = std::numeric_limits<double>::infinity();

  auto consider = [&](int a, int b, double m_eff, double r_eff, const std::string& name) {
    const ContactModel& model = table.get(a, b);
    const double t_c =
        model.law == NormalLaw::linear
            ? linear_contact_duration_s(model.normal_stiffness_N_m, m_eff, model.restitution)
            : hertz_contact_duration_s(model.youngs_star_Pa, r_eff, m_eff, max_impact_speed_m_s);
    if (t_c < limit.shortest_contact_s) {
      limit.shortest_contact_s = t_c;
      limit.limiting_pair = name;
    }
  };

  const int n = static_cast<int>(materials.size());
  for (int a = 0; a < n; ++a) {
    const MaterialSizes& sa = particle_sizes[static_cast<std::size_t>(a)];
    if (sa.count == 0) continue;
    const Material& ma = materials[static_cast<std::size_t>(a)];
    // The smallest particles give the shortest contacts (t_c grows with m* and R*).
    const double mass_a = sphere_mass_kg(ma, sa.min_radius_m);
    if (table.get(a, a).law == NormalLaw::hertz)
      rayleigh = std::min(rayleigh, rayleigh_time_step_s(ma, sa.min_radius_m));
    for (int b = a; b < n; ++b) {
      const MaterialSizes& sb = particle_sizes[static_cast<std::size_t>(b)];
      if (sb.count == 0 || (a == b && sa.count < 2)) continue;
      const double mass_b = sphere_mass_kg(materials[static_cast<std::size_t>(b)], sb.min_radius_m);
      consider(a, b, mass_a * mass_b / (mass_a + mass_b),
               sa.min_radius_m * sb.min_radius_m / (sa.min_radius_m + sb.min_radius_m),
               ma.name + "-" + materials[static_cast<std::size_t>(b)].name);
    }
    for (int w : wall_materials)
      consider(a, w, mass_a, sa.min_radius_m,
               ma.name + "-wall " + materials[static_cast<std::size_t>(w)].name);
  }
  if (!std::isfinite(limit.shortest_contact_s)) {
    limit = TimeStepLimit{};
    return limit;
  }
  limit.max_time_step_s = limit.shortest_contact_s / min_steps_per_contact;
  limit.recommended_s = limit.max_time_step_s;
  if (std::isfinite(rayleigh)) {
    limit.rayleigh_step_s = rayleigh;
    limit.recommended_s = std::min(limit.recommended_s, rayleigh_fraction * rayleigh);
  }
  return limit;
}

}  // namespace stirdem

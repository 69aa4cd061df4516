// SPDX-License-Identifier: MIT
#include "stirdem/contact/contact_model.hpp"

#include <algorithm>
#include <cmath>

#include "stirdem/core/constants.hpp"

namespace stirdem {

double damping_ratio_for_restitution(double restitution) {
  if (restitution <= 0.0) return 1.0;
  const double log_e = std::log(restitution);
  return -log_e / std::sqrt(pi * pi + log_e * log_e);
}

double effective_youngs_modulus_Pa(const Material& a, const Material& b) {
  return 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus_Pa +
                (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus_Pa);
}

double effective_shear_modulus_Pa(const Material& a, const Material& b) {
  return 1.0 / (2.0 * (2.0 - a.poisson_ratio) * (1.0 + a.poisson_ratio) / a.youngs_modulus_Pa +
                2.0 * (2.0 - b.poisson_ratio) * (1.0 + b.poisson_ratio) / b.youngs_modulus_Pa);
}

ContactModel resolve_contact(const ContactSpec& spec, const Material& a, const Material& b) {
  ContactModel m;
  m.law = spec.law;
  m.restitution = spec.restitution;
  m.sliding_friction = spec.sliding_friction;
  m.rolling = spec.rolling;
  m.rolling_friction = spec.rolling_friction;
  m.rolling_damping_ratio = spec.rolling_damping_ratio;
  m.limit_normal_force = spec.limit_normal_force;
  m.tangential_damping_ratio = spec.tangential_damping_ratio;
  const double zeta = damping_ratio_for_restitution(spec.restitution);
  if (spec.law == NormalLaw::linear) {
    m.normal_stiffness_N_m = spec.normal_stiffness_N_m;
    m.tangential_stiffness_N_m = spec.tangential_stiffness_N_m.value_or(
        spec.tangential_stiffness_ratio.value_or(2.0 / 7.0) * spec.normal_stiffness_N_m);
    m.normal_damping_factor = 2.0 * zeta;  // gamma_n = 2 zeta sqrt(m* k_n)
    m.tangential_damping = spec.tangential_damping.value_or(TangentialDamping::equal_normal);
  } else {
    m.youngs_star_Pa = effective_youngs_modulus_Pa(a, b);
    m.shear_star_Pa = effective_shear_modulus_Pa(a, b);
    m.mindlin = !spec.tangential_stiffness_ratio.has_value();
    m.tangential_stiffness_ratio = spec.tangential_stiffness_ratio.value_or(0.0);
    // gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*), beta = ln e / sqrt(ln^2 e + pi^2) = -zeta
    // (LIGGGHTS normal_model_hertz.h, EDEM Hertz-Mindlin).
    m.normal_damping_factor = 2.0 * std::sqrt(5.0 / 6.0) * zeta;
    m.tangential_damping = spec.tangential_damping.value_or(TangentialDamping::from_stiffness);
  }
  return m;
}

double linear_contact_duration_s(double stiffness_N_m, double effective_mass_kg,
                                 double restitution) {
  const double log_e = restitution > 0.0 ? std::log(restitution) : 0.0;
  if (restitution <= 0.0) return pi * std::sqrt(effective_mass_kg / stiffness_N_m);
  return std::sqrt(effective_mass_kg / stiffness_N_m) * std::sqrt(pi * pi + log_e * log_e);
}

double hertz_max_overlap_m(double youngs_star_Pa, double effective_radius_m,
                           double effective_mass_kg, double impact_speed_m_s) {
  // delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5) (Johnson 1985, Contact Mechanics,
  // section 11.4)
  return std::pow(15.0 * effective_mass_kg * impact_speed_m_s * impact_speed_m_s /
                      (16.0 * youngs_star_Pa * std::sqrt(effective_radius_m)),
                  0.4);
}

double hertz_contact_duration_s(double youngs_star_Pa, double effective_radius_m,
                                double effective_mass_kg, double impact_speed_m_s) {
  return 2.9432 *
         hertz_max_overlap_m(youngs_star_Pa, effective_radius_m, effective_mass_kg,
                             impact_speed_m_s) /
         impact_speed_m_s;
}

ContactTable build_contact_table(const std::vector<Material>& materials,
                                 const ContactSpec& default_spec,
                                 const std::vector<ContactOverride>& overrides) {
  const int n = static_cast<int>(materials.size());
  std::vector<ContactModel> models;
  models.reserve(static_cast<std::size_t>(n * n));
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      const ContactSpec* spec = &default_spec;
      for (const ContactOverride& o : overrides)
        if ((o.material_a == a && o.material_b == b) || (o.material_a == b && o.material_b == a))
          spec = &o.spec;
      models.push_back(resolve_contact(*spec, materials[static_cast<std::size_t>(a)],
                                       materials[static_cast<std::size_t>(b)]));
    }
  }
  return ContactTable(n, std::move(models));
}

ContactTable ContactTable::with_stiffness_times(double factor) const {
  ContactTable t = *this;
  for (ContactModel& m : t.models_) {
    m.normal_stiffness_N_m *= factor;
    m.tangential_stiffness_N_m *= factor;
    m.youngs_star_Pa *= factor;
    m.shear_star_Pa *= factor;
  }
  return t;
}

double ContactTable::duration_factor(double stiffness_factor) const {
  double least = std::pow(stiffness_factor, -0.5);
  for (const ContactModel& m : models_)
    if (m.law == NormalLaw::hertz) least = std::min(least, std::pow(stiffness_factor, -0.4));
  return least;
}

}  // namespace stirdem

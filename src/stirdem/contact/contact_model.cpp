// SPDX-License-Identifier: MIT
#include "stirdem/contact/contact_model.hpp"

#include <algorithm>
#include <cmath>

#include "stirdem/contact/contact_kernel.hpp"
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
    m.damping_factor_per_ratio = 2.0;  // gamma_n = 2 zeta sqrt(m* k_n)
    m.normal_damping_factor = m.damping_factor_per_ratio * zeta;
    m.tangential_damping = spec.tangential_damping.value_or(TangentialDamping::equal_normal);
  } else {
    m.youngs_star_Pa = effective_youngs_modulus_Pa(a, b);
    m.shear_star_Pa = effective_shear_modulus_Pa(a, b);
    m.mindlin = !spec.tangential_stiffness_ratio.has_value();
    m.tangential_stiffness_ratio = spec.tangential_stiffness_ratio.value_or(0.0);
    // gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*), beta = ln e / sqrt(ln^2 e + pi^2) = -zeta
    // (LIGGGHTS normal_model_hertz.h, EDEM Hertz-Mindlin).
    m.damping_factor_per_ratio = 2.0 * std::sqrt(5.0 / 6.0);
    m.normal_damping_factor = m.damping_factor_per_ratio * zeta;
    m.tangential_damping = spec.tangential_damping.value_or(TangentialDamping::from_stiffness);
  }
  m.liggghts_convention = spec.convention == ContactConvention::liggghts;
  m.damping_step_correction = m.liggghts_convention ? 0.0 : damping_step_correction(m);
  return m;
}

namespace {

template <NormalLaw Law>
double scheme_restitution_of(const ContactModel& model, double steps_per_contact, double phase) {
  ContactModel m = model;
  m.rolling = RollingModel::none;
  m.normal_stiffness_N_m = 1.0;
  m.youngs_star_Pa = 1.0;
  const double mass_kg = 1.0, radius_m = 1.0, speed_m_s = 1.0;
  const double duration_s = Law == NormalLaw::linear
                                ? linear_contact_duration_s(1.0, mass_kg, m.restitution)
                                : hertz_contact_duration_s(1.0, radius_m, mass_kg, speed_m_s);
  const double dt = duration_s / steps_per_contact;
  // The engine's sequence (velocity_verlet.cpp): the force at x_k from the drift velocity
  // v_{k-1/2} and the predicted v_{k-1/2} + a_{k-1} dt/2, then v_{k+1/2} = v_{k-1/2} + a_k dt.
  ContactState state;
  double overlap_m = (1.0 - phase) * speed_m_s * dt, velocity_m_s = -speed_m_s, force_N = 0.0;
  const long most_steps = static_cast<long>(100.0 * steps_per_contact) + 100;
  for (long k = 1; k < most_steps; ++k) {
    ContactGeometry g;
    g.normal = {0.0, 0.0, 1.0};
    g.overlap_m = overlap_m;
    g.lever_i_m = radius_m - 0.5 * overlap_m;
    g.effective_radius_m = radius_m;
    g.effective_mass_kg = mass_kg;
    g.relative_velocity_m_s = {0.0, 0.0, velocity_m_s};
    g.predicted_relative_velocity_m_s = {0.0, 0.0, velocity_m_s + 0.5 * dt * force_N / mass_kg};
    const double time_s = static_cast<double>(k) * dt;
    if (!(overlap_m > 0.0)) {
      ContactEvent event;
      const ContactOutcome out = finish_contact<Law>(m, g, state, dt, time_s, event);
      return (velocity_m_s + dt * out.force_on_i_N.z / mass_kg) / speed_m_s;
    }
    force_N = evaluate_contact<Law>(m, g, state, dt, time_s).force_on_i_N.z;
    velocity_m_s += dt * force_N / mass_kg;
    overlap_m -= velocity_m_s * dt;
  }
  return velocity_m_s / speed_m_s;
}

}  // namespace

double scheme_restitution(const ContactModel& model, double steps_per_contact, double phase) {
  return model.law == NormalLaw::linear
             ? scheme_restitution_of<NormalLaw::linear>(model, steps_per_contact, phase)
             : scheme_restitution_of<NormalLaw::hertz>(model, steps_per_contact, phase);
}

double scheme_restitution(const ContactModel& model, double steps_per_contact) {
  constexpr int phases = 16;
  double sum = 0.0;
  for (int p = 0; p < phases; ++p)
    sum += scheme_restitution(model, steps_per_contact, (p + 0.5) / phases);
  return sum / phases;
}

double damping_step_correction(const ContactModel& model, double steps_per_contact) {
  if (!(model.restitution > 0.0 && model.restitution < 1.0)) return 0.0;
  ContactModel m = model;
  m.damping_step_correction = 0.0;
  // The continuous law's rebound: the scheme at 1000 steps per contact.
  const double target = scheme_restitution(m, 1000.0, 0.5);
  double low = -2.0, high = 1.0;  // more correction, more damping, a lower e
  for (int iteration = 0; iteration < 40; ++iteration) {
    m.damping_step_correction = 0.5 * (low + high);
    (scheme_restitution(m, steps_per_contact) > target ? low : high) = m.damping_step_correction;
  }
  return 0.5 * (low + high);
}

DashpotStability dashpot_stability(const ContactModel& model, double effective_mass_kg,
                                   double effective_radius_m, double contact_duration_s,
                                   double impact_speed_m_s) {
  const double overlap_m = model.law == NormalLaw::linear
                               ? 0.0
                               : hertz_max_overlap_m(model.youngs_star_Pa, effective_radius_m,
                                                     effective_mass_kg, impact_speed_m_s);
  const detail::NormalSpring spring =
      model.law == NormalLaw::linear
          ? detail::normal_spring<NormalLaw::linear>(model, effective_radius_m, 0.0)
          : detail::normal_spring<NormalLaw::hertz>(model, effective_radius_m, overlap_m);
  const double k_t = model.law == NormalLaw::linear
                         ? detail::tangential_stiffness<NormalLaw::linear>(
                               model, spring, effective_radius_m, overlap_m)
                         : detail::tangential_stiffness<NormalLaw::hertz>(
                               model, spring, effective_radius_m, overlap_m);
  const double gamma_n =
      model.normal_damping_factor * std::sqrt(effective_mass_kg * spring.tangent_stiffness_N_m);
  const double gamma_t =
      detail::tangential_damping_coefficient(model, gamma_n, effective_mass_kg, k_t);
  const double bound = model.liggghts_convention ? 2.0 : 1.0;  // gamma dt / m
  const double contact_point_mass_kg = 2.0 / 7.0 * effective_mass_kg;
  return {contact_duration_s * gamma_n / (bound * effective_mass_kg),
          model.sliding_friction > 0.0  // else the slider holds no tangential force
              ? contact_duration_s * gamma_t / (bound * contact_point_mass_kg)
              : 0.0};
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

ContactTable ContactTable::with_step_correction_at(double steps_per_contact) const {
  ContactTable t = *this;
  for (ContactModel& m : t.models_)
    if (!m.liggghts_convention)
      m.damping_step_correction = damping_step_correction(m, steps_per_contact);
  return t;
}

ContactTable ContactTable::with_wet_restitution(double viscosity_Pa_s,
                                                double critical_stokes) const {
  ContactTable t = *this;
  for (ContactModel& m : t.models_) {
    m.wet_viscosity_Pa_s = viscosity_Pa_s;
    m.wet_critical_stokes = critical_stokes;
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

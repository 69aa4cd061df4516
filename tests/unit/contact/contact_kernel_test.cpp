// SPDX-License-Identifier: MIT
// Closed-form checks of the contact laws for a single evaluation.

#include <gtest/gtest.h>

#include <cmath>

#include "stirdem/contact/contact_kernel.hpp"
#include "stirdem/core/constants.hpp"

namespace stirdem {
namespace {

Material mat(double e_mod, double nu) {
  Material m;
  m.name = "m";
  m.density_kg_m3 = 1000;
  m.youngs_modulus_Pa = e_mod;
  m.poisson_ratio = nu;
  return m;
}

ContactGeometry at_rest(double overlap, double r_eff = 0.001, double m_eff = 1e-5) {
  ContactGeometry g;
  g.normal = {0, 0, 1};
  g.overlap_m = overlap;
  g.lever_i_m = 0.002;
  g.lever_j_m = 0.002;
  g.effective_radius_m = r_eff;
  g.effective_mass_kg = m_eff;
  return g;
}

TEST(ContactModel, EffectiveModuli) {
  const Material a = mat(200e9, 0.3), b = mat(70e9, 0.33);
  const double e_star = 1.0 / ((1 - 0.09) / 200e9 + (1 - 0.33 * 0.33) / 70e9);
  EXPECT_DOUBLE_EQ(effective_youngs_modulus_Pa(a, b), e_star);
  // 1/G* = (2 - nu_a)/G_a + (2 - nu_b)/G_b
  const double g_star =
      1.0 / ((2 - 0.3) / a.shear_modulus_Pa() + (2 - 0.33) / b.shear_modulus_Pa());
  EXPECT_NEAR(effective_shear_modulus_Pa(a, b) / g_star, 1.0, 1e-14);
}

TEST(ContactModel, DampingRatioFromRestitution) {
  EXPECT_DOUBLE_EQ(damping_ratio_for_restitution(1.0), 0.0);
  EXPECT_DOUBLE_EQ(damping_ratio_for_restitution(0.0), 1.0);
  // e = exp(-pi zeta / sqrt(1 - zeta^2)) inverts it.
  const double z = damping_ratio_for_restitution(0.2);
  EXPECT_NEAR(std::exp(-pi * z / std::sqrt(1 - z * z)), 0.2, 1e-14);
}

TEST(ContactKernel, LinearSpringAndDashpot) {
  ContactSpec spec;
  spec.normal_stiffness_N_m = 1e7;
  spec.restitution = 0.5;
  const ContactModel m = resolve_contact(spec, mat(1e9, 0.3), mat(1e9, 0.3));
  ContactGeometry g = at_rest(1e-6);
  g.relative_velocity_m_s = g.predicted_relative_velocity_m_s = {0, 0, -0.5};
  ContactState st;
  const ContactOutcome out = evaluate_contact<NormalLaw::linear>(m, g, st, 0.0, 0.0);
  const double gamma = 2 * damping_ratio_for_restitution(0.5) * std::sqrt(1e-5 * 1e7);
  EXPECT_NEAR(out.force_on_i_N.z, 1e7 * 1e-6 + gamma * 0.5, 1e-12);
  EXPECT_NEAR(out.stored_normal_J, 0.5 * 1e7 * 1e-12, 1e-20);
  EXPECT_TRUE(st.history.active);
  EXPECT_DOUBLE_EQ(st.event.impact_speed_m_s, 0.5);
}

TEST(ContactKernel, HertzForceAndEnergy) {
  ContactSpec spec;
  spec.law = NormalLaw::hertz;
  spec.restitution = 1.0;
  const Material a = mat(70e9, 0.3);
  const ContactModel m = resolve_contact(spec, a, a);
  const double delta = 2e-6, r_eff = 0.005;
  ContactState st;
  const ContactOutcome out =
      evaluate_contact<NormalLaw::hertz>(m, at_rest(delta, r_eff), st, 0.0, 0.0);
  const double e_star = 70e9 / (2 * (1 - 0.09));
  EXPECT_NEAR(out.force_on_i_N.z / (4.0 / 3.0 * e_star * std::sqrt(r_eff) * std::pow(delta, 1.5)),
              1.0, 1e-13);
  EXPECT_NEAR(out.stored_normal_J / (8.0 / 15.0 * e_star * std::sqrt(r_eff) * std::pow(delta, 2.5)),
              1.0, 1e-13);
}

TEST(ContactKernel, TangentialSpringSticksThenSlidesAtTheCoulombLimit) {
  ContactSpec spec;
  spec.normal_stiffness_N_m = 1e6;
  spec.tangential_stiffness_N_m = 2e5;
  spec.restitution = 1.0;
  spec.sliding_friction = 0.5;
  const ContactModel m = resolve_contact(spec, mat(1e9, 0.3), mat(1e9, 0.3));
  ContactGeometry g = at_rest(1e-5);  // F_n = 10 N, limit 5 N
  g.relative_velocity_m_s = g.predicted_relative_velocity_m_s = {1, 0, 0};
  ContactState st;
  const double dt = 1e-5;
  ContactOutcome out = evaluate_contact<NormalLaw::linear>(m, g, st, dt, dt);
  EXPECT_NEAR(out.tangential_force_N.x, -2e5 * 1e-5, 1e-12);  // stick: -k_t v_t dt
  EXPECT_DOUBLE_EQ(out.energy_J[Channel::sliding], 0.0);
  for (int k = 0; k < 10; ++k) out = evaluate_contact<NormalLaw::linear>(m, g, st, dt, dt);
  EXPECT_NEAR(out.tangential_force_N.x, -5.0, 1e-12);  // slides at mu F_n
  // Sliding at 5 N over v dt: the step loses F v dt.
  EXPECT_NEAR(out.energy_J[Channel::sliding], 5.0 * 1.0 * dt, 1e-12);
  EXPECT_NEAR(out.stored_tangential_J, 25.0 / (2 * 2e5), 1e-15);
}

TEST(ContactKernel, TangentialSpringIsRotatedOntoTheNewTangentPlaneKeepingItsLength) {
  ContactSpec spec;
  spec.normal_stiffness_N_m = 1e6;
  spec.tangential_stiffness_N_m = 1e5;
  spec.restitution = 1.0;
  spec.sliding_friction = 10.0;
  const ContactModel m = resolve_contact(spec, mat(1e9, 0.3), mat(1e9, 0.3));
  ContactGeometry g = at_rest(1e-5);
  ContactState st;
  st.history.active = true;
  st.history.overlap_m = 1e-5;
  st.history.tangential_spring_m = {1e-6, 0, 0};
  g.normal = normalized(Vec3{0.1, 0, 1});
  const ContactOutcome out = evaluate_contact<NormalLaw::linear>(m, g, st, 0.0, 0.0);
  EXPECT_NEAR(norm(st.history.tangential_spring_m), 1e-6, 1e-18);
  EXPECT_NEAR(dot(st.history.tangential_spring_m, g.normal), 0.0, 1e-20);
  EXPECT_NEAR(norm(out.tangential_force_N), 0.1, 1e-12);
}

TEST(ContactKernel, ConstantRollingTorqueOpposesRolling) {
  ContactSpec spec;
  spec.normal_stiffness_N_m = 1e6;
  spec.restitution = 1.0;
  spec.rolling = RollingModel::constant_torque;
  spec.rolling_friction = 0.1;
  const ContactModel m = resolve_contact(spec, mat(1e9, 0.3), mat(1e9, 0.3));
  ContactGeometry g = at_rest(1e-5, 0.002);
  g.relative_angular_velocity_rad_s = {0, 3, 0.7};  // the twist about n is not resisted
  ContactState st;
  RollingState rolling;
  const ContactOutcome out = evaluate_contact<NormalLaw::linear>(m, g, st, 0.0, 0.0, &rolling);
  EXPECT_NEAR(out.rolling_torque_on_i_N_m.y, -0.1 * 10.0 * 0.002, 1e-15);
  EXPECT_DOUBLE_EQ(out.rolling_torque_on_i_N_m.z, 0.0);
  EXPECT_EQ(rolling.elastic_N_m, out.rolling_torque_on_i_N_m);  // kept for the next step's work
}

}  // namespace
}  // namespace stirdem

// SPDX-License-Identifier: MIT
// Tangential physics: oblique impacts in gross sliding against the impulse-momentum result,
// and the sliding-to-rolling transition of a sphere on a plane (Chung & Ooi 2011, Granular
// Matter 13:643, test 4; the rigid-body impulse solution v_t' = v_t - mu (1 + e) v_n).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "stirdem/core/constants.hpp"
#include "support/scenes.hpp"

namespace stirdem {
namespace {

using test::material;

struct Rebound {
  Vec3 velocity, angular_velocity;
  double restitution;
};

Rebound oblique_on_plane(NormalLaw law, double e, double mu, double v_n, double v_t,
                         double steps_per_contact, bool limit_normal_force,
                         ContactConvention convention = ContactConvention::stirdem) {
  const Material bead = material("alumina", 4000, 380e9, 0.23);
  ContactSpec spec;
  spec.law = law;
  spec.restitution = e;
  spec.sliding_friction = mu;
  spec.normal_stiffness_N_m = 1e7;
  spec.limit_normal_force = limit_normal_force;
  spec.convention = convention;
  SceneSetup setup = test::setup_with({bead, test::rigid_wall()}, spec, {},
                                      {test::plane_shape({0, 0, 0}, {0, 0, 1}, 1)});
  const double radius = 0.0025;
  const double mass = 4000 * 4.0 / 3.0 * pi * std::pow(radius, 3);
  const ContactModel& model = setup.contacts.get(0, 1);
  const double t_c = law == NormalLaw::hertz
                         ? hertz_contact_duration_s(model.youngs_star_Pa, radius, mass, v_n)
                         : linear_contact_duration_s(1e7, mass, e);
  const double dt = t_c / steps_per_contact;
  Simulation sim(std::move(setup), test::settings(dt, {}, 0.1 * radius));
  sim.add_particle({{0, 0, radius + 0.5 * v_n * dt}, {v_t, 0, -v_n}, {}, radius, 0});
  const auto events = test::run_until_event(sim, static_cast<long>(20 * steps_per_contact));
  EXPECT_EQ(events.size(), 1u);
  const ParticleStore& p = sim.particles();
  return {p.velocity_m_s[0], p.angular_velocity_rad_s[0], p.velocity_m_s[0].z / v_n};
}

TEST(ObliqueImpact, GrossSlidingMatchesImpulseMomentum) {
  // Sphere on a plane: while it slides throughout, the tangential impulse is mu times the
  // normal impulse m (1 + e) v_n, so v_t' = v_t - mu (1 + e) v_n and
  // omega' = (5/2) mu (1 + e) v_n / R (sign from the contact point below the centre).
  // Gross sliding needs v_t / v_n > 3.5 mu (1 + e); here it is 4 times that.
  // The impulse argument needs F_n >= 0 throughout, so the normal force is limited to
  // non-negative values and the realised e (measured) enters.
  for (NormalLaw law : {NormalLaw::linear, NormalLaw::hertz}) {
    for (double e : {0.2, 0.5, 0.9}) {
      SCOPED_TRACE(std::string(law == NormalLaw::hertz ? "hertz" : "linear") +
                   " e=" + std::to_string(e));
      const double mu = 0.3, v_n = 1.0, radius = 0.0025;
      const double v_t = 4.0 * 3.5 * mu * (1 + e) * v_n;
      const Rebound r = oblique_on_plane(law, e, mu, v_n, v_t, 50, true);
      const double impulse_per_mass = mu * (1 + r.restitution) * v_n;
      EXPECT_NEAR((v_t - r.velocity.x) / impulse_per_mass, 1.0, 0.02);
      EXPECT_NEAR(r.angular_velocity.y * radius / (2.5 * impulse_per_mass), 1.0, 0.02);
      std::printf("[measured] oblique %s e=%.1f: dv_t %.5f, spin %.5f of impulse-momentum\n",
                  law == NormalLaw::hertz ? "hertz" : "linear", e,
                  (v_t - r.velocity.x) / impulse_per_mass,
                  r.angular_velocity.y * radius / (2.5 * impulse_per_mass));
    }
  }
}

TEST(ObliqueImpact, GrossSlidingWithInputRestitution) {
  // Without the limit the dashpot pulls at the end of the contact (F_n < 0), where friction
  // is off; at e = 0.9 that tail is 0.1 % of the impulse, so the input e gives the answer.
  for (NormalLaw law : {NormalLaw::linear, NormalLaw::hertz}) {
    SCOPED_TRACE(law == NormalLaw::hertz ? "hertz" : "linear");
    const double e = 0.9, mu = 0.3, v_n = 1.0, radius = 0.0025;
    const double v_t = 4.0 * 3.5 * mu * (1 + e) * v_n;
    const Rebound r = oblique_on_plane(law, e, mu, v_n, v_t, 50, false);
    const double impulse_per_mass = mu * (1 + e) * v_n;
    EXPECT_NEAR((v_t - r.velocity.x) / impulse_per_mass, 1.0, 0.02);
    EXPECT_NEAR(r.angular_velocity.y * radius / (2.5 * impulse_per_mass), 1.0, 0.02);
    EXPECT_NEAR(r.restitution / e, 1.0, 0.01);
  }
}

TEST(ObliqueImpact, LiggghtsConventionsLetTheDashpotPastTheCoulombLimit) {
  // LIGGGHTS caps only the tangential spring at mu |F_n| and adds the dashpot (here gamma_t =
  // gamma_n of e = 0.2) while the spring is under it: at v_t / v_n = 5, twice the gross-sliding
  // threshold, stirdem's own law slides throughout (impulse-momentum); LIGGGHTS's gives a
  // tangential impulse far above mu times the normal one.
  const double e = 0.2, mu = 0.4, v_n = 1.0, v_t = 5.0, radius = 0.0025;
  const Rebound own = oblique_on_plane(NormalLaw::linear, e, mu, v_n, v_t, 20, true);
  const double impulse_per_mass = mu * (1 + own.restitution) * v_n;
  EXPECT_NEAR((v_t - own.velocity.x) / impulse_per_mass, 1.0, 0.02);
  const Rebound lig =
      oblique_on_plane(NormalLaw::linear, e, mu, v_n, v_t, 20, true, ContactConvention::liggghts);
  const double lig_impulse = mu * (1 + lig.restitution) * v_n;
  EXPECT_GT((v_t - lig.velocity.x) / lig_impulse, 2.0);
  // Its spin as the impulse gives it (the lever arm R - delta/2): a force at the contact point.
  EXPECT_NEAR(lig.angular_velocity.y * radius / (2.5 * (v_t - lig.velocity.x)), 1.0, 1e-3);
  std::printf(
      "[measured] v_t/v_n = 5, linear e = 0.2: stirdem dv_t %.4f, LIGGGHTS's %.4f of "
      "mu (1 + e) v_n\n",
      (v_t - own.velocity.x) / impulse_per_mass, (v_t - lig.velocity.x) / lig_impulse);
}

TEST(SlidingToRolling, SphereRollsOffAtFiveSeventhsOfItsSpeed) {
  // A sphere launched sliding without spin: friction slows it and spins it up until the
  // contact point is at rest, at v = 5/7 v0 (I = 2/5 m R^2). Dissipation and rolling
  // resistance play no part; the result must not depend on the normal law.
  for (NormalLaw law : {NormalLaw::linear, NormalLaw::hertz}) {
    SCOPED_TRACE(law == NormalLaw::hertz ? "hertz" : "linear");
    const Material bead = material("steel", 7800, 2e11, 0.3);
    ContactSpec spec;
    spec.law = law;
    spec.restitution = 0.3;
    spec.sliding_friction = 0.4;
    spec.normal_stiffness_N_m = 1e6;
    const double radius = 0.005;
    const double g = 9.81;
    SceneSetup setup = test::setup_with({bead, test::rigid_wall()}, spec, {},
                                        {test::plane_shape({0, 0, 0}, {0, 0, 1}, 1)});
    const double mass = 7800 * 4.0 / 3.0 * pi * std::pow(radius, 3);
    const double dt =
        law == NormalLaw::linear ? linear_contact_duration_s(1e6, mass, 0.3) / 50 : 1e-6;
    Simulation sim(std::move(setup), test::settings(dt, {0, 0, -g}, 0.1 * radius));
    const double v0 = 1.0;
    // Start resting on the plane at the static overlap.
    const double overlap =
        law == NormalLaw::linear
            ? mass * g / 1e6
            : std::pow(mass * g /
                           (4.0 / 3.0 * effective_youngs_modulus_Pa(bead, test::rigid_wall()) *
                            std::sqrt(radius)),
                       2.0 / 3.0);
    sim.add_particle({{0, 0, radius - overlap}, {v0, 0, 0}, {}, radius, 0});
    // Sliding lasts 2 v0 / (7 mu g) = 0.073 s; run twice that.
    const double slide_time = 2 * v0 / (7 * 0.4 * g);
    const long steps = static_cast<long>(2 * slide_time / dt);
    for (long k = 0; k < steps; ++k) sim.step();
    const ParticleStore& p = sim.particles();
    EXPECT_NEAR(p.velocity_m_s[0].x / (5.0 / 7.0 * v0), 1.0, 0.01);
    std::printf("[measured] rolling off %s: v / (5/7 v0) = %.6f\n",
                law == NormalLaw::hertz ? "hertz" : "linear",
                p.velocity_m_s[0].x / (5.0 / 7.0 * v0));
    // Rolling without slip: v = omega R.
    EXPECT_NEAR(p.angular_velocity_rad_s[0].y * radius / p.velocity_m_s[0].x, 1.0, 0.01);
    // The energy lost, 1/2 m v0^2 (1 - 5/7) = m v0^2 / 7, is lost in the tangential contact:
    // by sliding, and by the dashpot that damps the spring once the sphere sticks.
    const EnergyLedger& l = sim.ledger();
    EXPECT_NEAR((l.channel_J[Channel::sliding] + l.channel_J[Channel::tangential_damping]) /
                    (mass * v0 * v0 / 7),
                1.0, 0.01);
    EXPECT_GT(l.channel_J[Channel::sliding] / (mass * v0 * v0 / 7), 0.8);
  }
}

TEST(RollingResistance, ConstantTorqueDeceleratesARollingSphereAtFiveSeventhsMuRG) {
  // Ai et al. (2011), model A: a sphere rolling on a plane under the constant torque
  // mu_r F_n R decelerates at (5/7) mu_r g (from m a = -F, I alpha = F R - mu_r m g R, v = w R).
  const Material steel = material("steel", 7800, 2e11, 0.3);
  ContactSpec spec;
  spec.restitution = 0.3;
  spec.sliding_friction = 0.5;
  spec.normal_stiffness_N_m = 1e6;
  spec.rolling = RollingModel::constant_torque;
  spec.rolling_friction = 0.02;
  const double radius = 0.005, g = 9.81, v0 = 0.5;
  const double mass = 7800 * 4.0 / 3.0 * pi * std::pow(radius, 3);
  Simulation sim(
      test::setup_with({steel, test::rigid_wall()}, spec, {},
                       {test::plane_shape({0, 0, 0}, {0, 0, 1}, 1)}),
      test::settings(linear_contact_duration_s(1e6, mass, 0.3) / 50, {0, 0, -g}, 0.1 * radius));
  sim.add_particle({{0, 0, radius - mass * g / 1e6}, {v0, 0, 0}, {0, v0 / radius, 0}, radius, 0});
  const double t = 1.0;  // stops after v0 / (5/7 mu_r g) = 3.6 s
  for (long k = 0; k < static_cast<long>(t / sim.settings().time_step_s); ++k) sim.step();
  const double expected = v0 - 5.0 / 7.0 * 0.02 * g * sim.time_s();
  EXPECT_NEAR(sim.particles().velocity_m_s[0].x / expected, 1.0, 0.01);
  std::printf("[measured] constant rolling torque: v / (v0 - 5/7 mu_r g t) = %.5f\n",
              sim.particles().velocity_m_s[0].x / expected);
}

TEST(TangentialDashpot, StableAboveItsLimitAndUnstableBelow) {
  // A sphere resting on a plane with a slip of 1 um/s at its contact point: the tangential
  // dashpot (gamma_t = gamma_n of e = 0.2) on the contact point's mass (2/7) m damps the slip
  // away above dashpot_stability's limit and amplifies it below, until the Coulomb cap
  // (Adams-Bashforth 2 on the predicted velocity: gamma dt / m < 1; the half-step velocity of
  // the LIGGGHTS convention: < 2).
  const Material bead = material("alumina", 4000, 380e9, 0.23);
  const double radius = 0.0025, g = 9.81, slip0 = 1e-6, e = 0.2;
  const double mass = 4000 * 4.0 / 3.0 * pi * std::pow(radius, 3);
  const double t_c = linear_contact_duration_s(1e7, mass, e);
  for (ContactConvention convention : {ContactConvention::stirdem, ContactConvention::liggghts}) {
    ContactSpec spec;
    spec.restitution = e;
    spec.sliding_friction = 0.4;
    spec.normal_stiffness_N_m = 1e7;
    spec.convention = convention;
    const SceneSetup setup = test::setup_with({bead, test::rigid_wall()}, spec, {},
                                              {test::plane_shape({0, 0, 0}, {0, 0, 1}, 1)});
    const DashpotStability limit =
        dashpot_stability(setup.contacts.get(0, 1), mass, radius, t_c, 1.0);
    const double log_e = std::log(e);
    const double analytic = 3.5 * 2.0 * damping_ratio_for_restitution(e) *
                            std::sqrt(pi * pi + log_e * log_e) /
                            (convention == ContactConvention::liggghts ? 2.0 : 1.0);
    EXPECT_NEAR(limit.tangential_steps / analytic, 1.0, 1e-12);
    EXPECT_LT(limit.normal_steps, limit.tangential_steps);
    for (double factor : {1.25, 0.8}) {
      const double dt = t_c / (factor * limit.tangential_steps);
      Simulation sim(SceneSetup(setup), test::settings(dt, {0, 0, -g}, 0.1 * radius));
      sim.add_particle({{0, 0, radius - mass * g / 1e7}, {slip0, 0, 0}, {}, radius, 0});
      double last_slip = 0.0;
      for (int k = 0; k < 400; ++k) {
        sim.step();
        const ParticleStore& p = sim.particles();
        last_slip =
            std::max(k < 350 ? 0.0 : last_slip,
                     std::abs(p.velocity_m_s[0].x - p.angular_velocity_rad_s[0].y * radius));
      }
      SCOPED_TRACE(std::string(convention == ContactConvention::liggghts ? "liggghts" : "stirdem") +
                   " at " + std::to_string(factor) + " x the limit");
      if (factor > 1.0)
        EXPECT_LT(last_slip, 1e-3 * slip0);
      else
        EXPECT_GT(last_slip, 10.0 * slip0);
      std::printf(
          "[measured] %s, %.2f x the tangential dashpot's limit (%.3g steps per contact): "
          "slip %.3g of the initial\n",
          convention == ContactConvention::liggghts ? "liggghts" : "stirdem", factor,
          factor * limit.tangential_steps, last_slip / slip0);
    }
  }
}

}  // namespace
}  // namespace stirdem

// SPDX-License-Identifier: MIT
// Chung & Ooi (2011) benchmarks 1-3 and the linear-law contact duration
// (Chung & Ooi 2011, Granular Matter 13:643, doi 10.1007/s10035-011-0277-0): one collision,
// measured by its contact event.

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

// Hertz's contact-time constant 2 * integral_0^1 dx / sqrt(1 - x^(5/2)), computed here by
// quadrature (substituting x = 1 - u^2 removes the end singularity) rather than typed in.
double hertz_time_constant() {
  const int n = 200000;
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const double u = (k + 0.5) / n;
    const double x = 1.0 - u * u;
    sum += 2.0 * u / std::sqrt(1.0 - std::pow(x, 2.5)) / n;
  }
  return 2.0 * sum;
}

struct Impact {
  double max_force_N, max_overlap_m, duration_s, restitution;
  double velocity_restitution;  // from the spheres' velocities after the impact
};

// Two equal spheres approaching each other at +-v (or one sphere on a plane when on_wall); the
// first touch `phase` (0..1) of a step before the force's time.
Impact collide(const Material& m, const Material& wall, double radius, double speed, bool on_wall,
               const ContactSpec& spec, double steps_per_contact, double phase = 0.5) {
  std::vector<Material> mats{m, wall};
  std::vector<Shape> shapes;
  if (on_wall) shapes.push_back(test::plane_shape({0, 0, 0}, {0, 0, 1}, 1));
  SceneSetup setup = test::setup_with(mats, spec, {}, shapes);
  const double mass = m.density_kg_m3 * 4.0 / 3.0 * pi * radius * radius * radius;
  const double m_eff = on_wall ? mass : mass / 2;
  const double r_eff = on_wall ? radius : radius / 2;
  const ContactModel& model = setup.contacts.get(0, on_wall ? 1 : 0);
  const double v_rel = on_wall ? speed : 2 * speed;
  const double t_c =
      spec.law == NormalLaw::hertz
          ? hertz_contact_duration_s(model.youngs_star_Pa, r_eff, m_eff, v_rel)
          : linear_contact_duration_s(model.normal_stiffness_N_m, m_eff, spec.restitution);
  const double dt = t_c / steps_per_contact;
  Simulation sim(std::move(setup), test::settings(dt, {}, 0.05 * radius));
  const double gap = phase * v_rel * dt;  // contact starts inside the first steps
  if (on_wall) {
    sim.add_particle({{0, 0, radius + gap}, {0, 0, -speed}, {}, radius, 0});
  } else {
    sim.add_particle({{0, 0, radius + gap / 2}, {0, 0, -speed}, {}, radius, 0});
    sim.add_particle({{0, 0, -radius - gap / 2}, {0, 0, speed}, {}, radius, 0});
  }
  const auto events = test::run_until_event(sim, static_cast<long>(10 * steps_per_contact));
  EXPECT_EQ(events.size(), 1u);
  if (events.empty()) return {};
  const ContactEvent& e = events.front();
  EXPECT_NEAR(e.impact_speed_m_s, v_rel, 1e-9 * v_rel);
  sim.step();
  const ParticleStore& p = sim.particles();
  const double separation_m_s =
      on_wall ? p.velocity_m_s[0].z : std::abs(p.velocity_m_s[0].z - p.velocity_m_s[1].z);
  return {e.max_normal_force_N, e.max_overlap_m, e.duration_s,
          e.rebound_speed_m_s / e.impact_speed_m_s, separation_m_s / v_rel};
}

ContactSpec hertz_elastic() {
  ContactSpec s;
  s.law = NormalLaw::hertz;
  s.restitution = 1.0;
  s.sliding_friction = 0.0;
  return s;
}

void expect_hertz(const Impact& got, const Material& m, const Material& wall, double radius,
                  double speed, bool on_wall) {
  const double mass = m.density_kg_m3 * 4.0 / 3.0 * pi * radius * radius * radius;
  const double m_eff = on_wall ? mass : mass / 2;
  const double r_eff = on_wall ? radius : radius / 2;
  const double v = on_wall ? speed : 2 * speed;
  const double e_star = effective_youngs_modulus_Pa(m, on_wall ? wall : m);
  // Hertz theory (Johnson 1985 section 11.4).
  const double overlap = std::pow(15.0 * m_eff * v * v / (16.0 * e_star * std::sqrt(r_eff)), 0.4);
  const double force = 4.0 / 3.0 * e_star * std::sqrt(r_eff) * std::pow(overlap, 1.5);
  const double duration = hertz_time_constant() * overlap / v;
  EXPECT_NEAR(got.max_overlap_m / overlap, 1.0, 0.02);
  EXPECT_NEAR(got.max_force_N / force, 1.0, 0.02);
  EXPECT_NEAR(got.duration_s / duration, 1.0, 0.02);
  EXPECT_NEAR(got.restitution, 1.0, 0.01);
  std::printf("[measured] %s: overlap %.5f, force %.5f, duration %.5f of Hertz; e %.6f\n",
              m.name.c_str(), got.max_overlap_m / overlap, got.max_force_N / force,
              got.duration_s / duration, got.restitution);
}

TEST(ChungOoi, Test1_TwoEqualSpheresNormalImpact) {
  // Glass (Kratos Materials1.json) and limestone, R = 10 mm, +-10 m/s.
  for (const Material& m :
       {material("glass", 2800, 48e9, 0.20), material("limestone", 2500, 20e9, 0.25)}) {
    SCOPED_TRACE(m.name);
    const Impact got = collide(m, test::rigid_wall(), 0.010, 10.0, false, hertz_elastic(), 40);
    expect_hertz(got, m, test::rigid_wall(), 0.010, 10.0, false);
  }
}

TEST(ChungOoi, Test2_SphereOnRigidPlane) {
  // Al alloy and Mg alloy, R = 0.1 m, 0.2 m/s.
  for (const Material& m :
       {material("al_alloy", 2700, 70e9, 0.33), material("mg_alloy", 1800, 40e9, 0.35)}) {
    SCOPED_TRACE(m.name);
    const Impact got = collide(m, test::rigid_wall(), 0.10, 0.2, true, hertz_elastic(), 40);
    expect_hertz(got, m, test::rigid_wall(), 0.10, 0.2, true);
  }
}

TEST(ChungOoi, Test3_RestitutionSweepBothLaws) {
  // Alumina and cast iron on a rigid plane, R = 2.5 mm, 3.9 m/s; rebound e = input e within
  // 1 % at 50 steps per contact (Kratos runs this test at about 120).
  for (const Material& m :
       {material("alumina", 4000, 380e9, 0.23), material("cast_iron", 7000, 100e9, 0.25)}) {
    for (NormalLaw law : {NormalLaw::hertz, NormalLaw::linear}) {
      for (double e : {0.2, 0.5, 0.9}) {
        SCOPED_TRACE(m.name + (law == NormalLaw::hertz ? " hertz e=" : " linear e=") +
                     std::to_string(e));
        ContactSpec spec;
        spec.law = law;
        spec.restitution = e;
        spec.sliding_friction = 0.0;
        spec.normal_stiffness_N_m = 1e7;
        const Impact got = collide(m, test::rigid_wall(), 0.0025, 3.9, true, spec, 50);
        EXPECT_NEAR(got.restitution / e, 1.0, 0.01);
        std::printf("[measured] %s %s e=%.1f: e_out/e = %.5f\n", m.name.c_str(),
                    law == NormalLaw::hertz ? "hertz" : "linear", e, got.restitution / e);
      }
    }
  }
}

TEST(Restitution, WithinHalfAPercentAtTwentyStepsPerContact) {
  // The production step: e in [0.1, 0.95], both laws, on a wall and between two beads, the
  // first touch anywhere in a step (the discrete scheme's correction, contact_model.hpp). Read
  // from the beads' velocities after the impact, and from the contact event.
  const Material m = material("alumina", 4000, 380e9, 0.23);
  for (NormalLaw law : {NormalLaw::linear, NormalLaw::hertz}) {
    for (double e : {0.1, 0.2, 0.3, 0.5, 0.7, 0.9, 0.95}) {
      double lowest = 2.0, highest = 0.0;
      for (bool on_wall : {true, false}) {
        for (double phase : {0.05, 0.2, 0.35, 0.5, 0.65, 0.8, 0.95}) {
          SCOPED_TRACE(std::string(law == NormalLaw::hertz ? "hertz" : "linear") +
                       " e=" + std::to_string(e) + (on_wall ? " wall" : " pair") +
                       " phase=" + std::to_string(phase));
          ContactSpec spec;
          spec.law = law;
          spec.restitution = e;
          spec.sliding_friction = 0.0;
          const Impact got = collide(m, test::rigid_wall(), 0.0025, 3.9, on_wall, spec, 20, phase);
          EXPECT_NEAR(got.velocity_restitution / e, 1.0, 0.005);
          EXPECT_NEAR(got.restitution / got.velocity_restitution, 1.0, 1e-9);
          lowest = std::min(lowest, got.velocity_restitution / e);
          highest = std::max(highest, got.velocity_restitution / e);
        }
      }
      std::printf("[measured] 20 steps/contact %s e=%.2f: e_out/e in [%.5f, %.5f]\n",
                  law == NormalLaw::hertz ? "hertz" : "linear", e, lowest, highest);
    }
  }
}

TEST(Restitution, TheSchemeWithoutItsDampingCorrectionReboundsLow) {
  // What the correction is for: the same impacts with a = 0 lose 1-4 % too much (the damped
  // oscillator's discrete decay).
  for (NormalLaw law : {NormalLaw::linear, NormalLaw::hertz}) {
    for (double e : {0.1, 0.2, 0.5}) {
      ContactSpec spec;
      spec.law = law;
      spec.restitution = e;
      ContactModel model =
          resolve_contact(spec, material("a", 4000, 380e9, 0.23), material("a", 4000, 380e9, 0.23));
      const double corrected = scheme_restitution(model, 20.0) / e;
      const double a = model.damping_step_correction;
      model.damping_step_correction = 0.0;
      const double uncorrected = scheme_restitution(model, 20.0) / e;
      EXPECT_NEAR(corrected, 1.0, 1e-4);
      EXPECT_LT(uncorrected, 0.995);
      EXPECT_GT(uncorrected, 0.95);
      model.damping_step_correction = a;
      for (double steps : {15.0, 30.0, 50.0, 100.0}) {
        // Made at 20 steps per contact; it carries to other steps through dt^2 S_n / m*.
        const double other = scheme_restitution(model, steps) / e;
        EXPECT_NEAR(other, 1.0, 0.005) << steps << " steps per contact";
        std::printf("[measured] %s e=%.1f at %.0f steps/contact: %.5f of e\n",
                    law == NormalLaw::hertz ? "hertz" : "linear", e, steps, other);
      }
      std::printf(
          "[measured] %s e=%.1f at 20 steps/contact: %.5f of e uncorrected, %.7f with a = %.4f\n",
          law == NormalLaw::hertz ? "hertz" : "linear", e, uncorrected, corrected, a);
    }
  }
}

TEST(LinearLaw, ContactDurationMatchesDampedOscillator) {
  // t_c = sqrt(m*/k_n) sqrt(pi^2 + ln^2 e), for bead-bead and bead-wall, at 20 steps/contact.
  const Material bead = material("bead", 4000, 1e9, 0.25);
  for (double e : {0.2, 0.6, 0.95}) {
    for (bool wall : {false, true}) {
      SCOPED_TRACE("e=" + std::to_string(e) + (wall ? " wall" : " pair"));
      ContactSpec spec;
      spec.restitution = e;
      spec.normal_stiffness_N_m = 1e7;
      spec.sliding_friction = 0.0;
      const double radius = 0.002;
      const Impact got = collide(bead, test::rigid_wall(), radius, 1.0, wall, spec, 20);
      const double mass = 4000 * 4.0 / 3.0 * pi * radius * radius * radius;
      const double m_eff = wall ? mass : mass / 2;
      const double expected =
          std::sqrt(m_eff / 1e7) * std::sqrt(pi * pi + std::log(e) * std::log(e));
      EXPECT_NEAR(got.duration_s / expected, 1.0, 0.01);
      std::printf("[measured] linear e=%.2f %s: duration / analytic = %.5f\n", e,
                  wall ? "wall" : "pair", got.duration_s / expected);
    }
  }
}

}  // namespace
}  // namespace stirdem

// SPDX-License-Identifier: MIT
#pragma once

// The contact force of one contact for one step, and its energy increments.
//
// Slot order (docs/theory/contact-laws.md): geometry -> normal -> damping -> friction limit ->
// tangential -> rolling -> energy. The same kernel serves bead-bead and bead-wall contacts (a wall
// has infinite mass: m* = m_i, R* = R_i, and its surface velocity enters the relative velocity).
//
// Conventions (docs/theory/contact-laws.md):
//  * Tangential history: the spring xi is rotated onto the current tangent plane and rescaled
//    to keep its length (LAMMPS, Luding 2008 eq. 17), then incremented by v_t dt.
//  * The Coulomb limit mu max(F_n, 0) caps the total tangential force, elastic + dashpot (as
//    LAMMPS does, Luding 2008 eq. 20; LIGGGHTS caps only the elastic part, which lets the
//    dashpot push |F_t| far above mu F_n at first touch). While sliding, the force is the
//    capped trial force, carried by the spring (xi = -F_t/k_t), with no dashpot part.
//  * Energies: the work of each force over a step is the trapezoid rule on the relative
//    displacement of the step, (F_prev + F_now)/2 . v_rel dt, with v_rel the velocity the
//    drift used; the sum over all forces is then exactly the kinetic-energy change of the
//    velocity-Verlet half steps. Sliding loss is what the tangential spring-slider lost:
//    -(work of the elastic tangential force) - (change of its stored energy at constant
//    stiffness). The change of stored energy caused by a stiffness that varies with overlap
//    (Mindlin, Hertz EPSD) is reported as `stiffness_work_J`, energy the model itself adds.

#include <algorithm>
#include <cmath>

#include "stirdem/contact/contact_model.hpp"
#include "stirdem/contact/contact_state.hpp"
#include "stirdem/contact/wet_restitution.hpp"
#include "stirdem/core/constants.hpp"
#include "stirdem/core/vec3.hpp"

namespace stirdem {

struct ContactGeometry {
  Vec3 normal;  // unit, from j (or the wall) toward i
  double overlap_m = 0.0;
  double lever_i_m = 0.0;  // centre of i to the contact point
  double lever_j_m = 0.0;  // centre of j to the contact point (0 for a wall)
  double effective_radius_m = 0.0;
  double effective_mass_kg = 0.0;
  double rolling_inertia_kg_m2 = 0.0;  // EPSD reduced rolling inertia
  // Velocities of i's contact point relative to j's. The drift velocity is the one the last
  // position update used (it moves the springs and measures the work); the dashpots use the
  // velocity predicted at the force's own time, v(t - dt/2) + a(t - dt) dt/2, so that the
  // damping does not lag half a step behind (a lag that shifts e by ~4 % at 20 steps/contact).
  Vec3 relative_velocity_m_s;
  Vec3 relative_angular_velocity_rad_s;
  Vec3 predicted_relative_velocity_m_s;
  Vec3 predicted_relative_angular_velocity_rad_s;
  // Only for a moving wall: its velocity at the contact point and its angular velocity, so
  // that the work it does on the particle is known.
  bool partner_moves = false;
  Vec3 partner_velocity_m_s;
  Vec3 partner_angular_velocity_rad_s;
};

struct ContactOutcome {
  Vec3 force_on_i_N;  // j gets the opposite
  Vec3 tangential_force_N;
  Vec3 rolling_torque_on_i_N_m;  // j gets the opposite
  ChannelEnergies energy_J;      // the step's increments, by channel
  double stored_normal_J = 0.0;
  double stored_tangential_J = 0.0;
  double stored_rolling_J = 0.0;
  double work_by_partner_J = 0.0;  // work of the contact force done by a moving wall
  bool started = false;
};

namespace detail {

// A spring with a history vector s (elastic force -k s) and a dashpot (-gamma rate) in
// parallel, behind a Coulomb-type slider: when the trial total |elastic + dashpot| exceeds the
// cap, the contact slides, the whole force is the capped trial force and the spring is set back
// to carry it (s = -F/k). So |F| never exceeds the cap, and while sliding all of the loss is the
// slider's. Serves the tangential spring (s = xi, rate = v_t) and the EPSD rolling spring
// (s = theta, rate = omega_r).
struct SpringSliderStep {
  Vec3 elastic;
  Vec3 damping;
  double damping_J = 0.0;  // dashpot loss of the step
  double slip_J = 0.0;     // slider loss of the step
  double stiffness_work_J = 0.0;
  double stored_J = 0.0;
};

[[gnu::always_inline]] inline SpringSliderStep spring_slider(
    Vec3& s, const Vec3& n, const Vec3& rate, const Vec3& damping_rate, double dt, double k_now,
    double k_prev, double cap, double gamma, const Vec3& prev_elastic, const Vec3& prev_damping,
    bool liggghts) {
  SpringSliderStep out;
  // Rotate onto the tangent plane, keeping the length (LIGGGHTS: projected, shortening it).
  const double len2 = norm2(s);
  if (liggghts) {
    s -= n * dot(s, n);
  } else if (len2 > 0.0) {
    const Vec3 projected = s - n * dot(s, n);
    const double p2 = norm2(projected);
    s = p2 > 0.0 ? projected * std::sqrt(len2 / p2) : Vec3{};
  }
  const double stored_before_J = 0.5 * k_now * len2;
  out.stiffness_work_J = 0.5 * (k_now - k_prev) * len2;
  s += rate * dt;
  const Vec3 trial_elastic = s * -k_now;
  const Vec3 trial_damping = damping_rate * -gamma;
  const Vec3 trial = liggghts ? trial_elastic : trial_elastic + trial_damping;
  const double trial_mag = norm(trial);
  if (trial_mag > cap) {
    const Vec3 capped = trial * (cap / trial_mag);
    if (k_now > 0.0) {
      out.elastic = capped;
      s = capped * (-1.0 / k_now);
    } else {
      out.damping = capped;
      s = Vec3{};
    }
  } else {
    out.elastic = trial_elastic;
    out.damping = trial_damping;
  }
  out.stored_J = k_now > 0.0 ? 0.5 * norm2(out.elastic) / k_now : 0.0;
  const double elastic_work_J = 0.5 * dt * dot(prev_elastic + out.elastic, rate);
  out.slip_J = -elastic_work_J - (out.stored_J - stored_before_J);
  out.damping_J = -0.5 * dt * dot(prev_damping + out.damping, rate);
  return out;
}

}  // namespace detail

namespace detail {

// Elastic normal force, its tangent stiffness S_n = dF/d(delta), its secant stiffness and the
// stored energy, for the overlap delta.
struct NormalSpring {
  double force_N;
  double tangent_stiffness_N_m;
  double secant_stiffness_N_m;
  double energy_J;
};

template <NormalLaw Law>
inline NormalSpring normal_spring(const ContactModel& m, double effective_radius_m,
                                  double overlap_m) {
  if constexpr (Law == NormalLaw::linear) {
    const double k = m.normal_stiffness_N_m;
    return {k * overlap_m, k, k, 0.5 * k * overlap_m * overlap_m};
  } else {
    // Hertz: F = (4/3) E* sqrt(R*) delta^(3/2), S_n = 2 E* a, a = sqrt(R* delta),
    // U = (8/15) E* sqrt(R*) delta^(5/2) (Johnson 1985, section 4.2).
    const double a = std::sqrt(effective_radius_m * std::max(overlap_m, 0.0));
    const double secant = 4.0 / 3.0 * m.youngs_star_Pa * a;
    const double force = secant * overlap_m;
    return {force, 2.0 * m.youngs_star_Pa * a, secant, 0.4 * force * overlap_m};
  }
}

template <NormalLaw Law>
inline double tangential_stiffness(const ContactModel& m, const NormalSpring& normal,
                                   double effective_radius_m, double overlap_m) {
  if constexpr (Law == NormalLaw::linear) {
    return m.tangential_stiffness_N_m;
  } else {
    if (!m.mindlin) return m.tangential_stiffness_ratio * normal.tangent_stiffness_N_m;
    // Mindlin no-slip: S_t = 8 G* a.
    return 8.0 * m.shear_star_Pa * std::sqrt(effective_radius_m * std::max(overlap_m, 0.0));
  }
}

// EPSD rolling stiffness k_r = 2.25 k_n mu_r^2 R*^2 (LIGGGHTS rolling_model_epsd.h).
inline double rolling_stiffness(const ContactModel& m, double secant_stiffness_N_m,
                                double effective_radius_m) {
  return 2.25 * secant_stiffness_N_m * m.rolling_friction * m.rolling_friction *
         effective_radius_m * effective_radius_m;
}

inline double tangential_damping_coefficient(const ContactModel& m, double gamma_n,
                                             double effective_mass_kg, double k_t) {
  switch (m.tangential_damping) {
    case TangentialDamping::from_stiffness:
      return m.normal_damping_factor * std::sqrt(effective_mass_kg * k_t);
    case TangentialDamping::equal_normal:
      return gamma_n;
    case TangentialDamping::ratio:
      break;
  }
  return m.tangential_damping_ratio * gamma_n;
}

inline Vec3 tangential_part(const Vec3& v, const Vec3& n) {
  return v - n * dot(v, n);
}

inline Vec3 previous_total_force(const ContactHistory& h, const Vec3& n) {
  return n * (h.normal_elastic_N + h.normal_damping_N) + h.tangential_elastic_N +
         h.tangential_damping_N;
}

inline double partner_work_J(const ContactGeometry& g, const Vec3& prev_force, const Vec3& force,
                             const Vec3& prev_torque, const Vec3& torque, double dt) {
  return 0.5 * dt *
         (dot(prev_force + force, g.partner_velocity_m_s) +
          dot(prev_torque + torque, g.partner_angular_velocity_rad_s));
}

// The slots, each a stateless function of the model's parameters, the geometry and the last
// step's history; evaluate_contact composes them in the fixed order
// normal -> damping -> friction limit -> tangential -> rolling.
namespace slot {

// Normal damping: the dashpot gamma_n = (damping factor) sqrt(m* S_n) on the predicted normal
// velocity (Tsuji et al. 1992 with S_n the tangent stiffness), optionally clamped so that the
// total normal force does not pull. The force's coefficient carries the discrete scheme's
// correction (1 + a dt^2 S_n / m*) (contact_model.hpp); `gamma`, without it, is what the
// tangential dashpot may take over.
struct NormalDashpot {
  double gamma;
  double force_N;
};
// The damping factor of a contact that began at the normal speed `impact_speed_m_s`: the
// model's, or, under the wet-restitution closure, that of the restitution e_dry (e_wet /
// e_dry)(St), St = m* v / (6 pi mu R*^2) (Joseph et al. 2001, Legendre et al. 2006); a contact
// that began at rest is critically damped.
[[gnu::always_inline]] inline double damping_factor(const ContactModel& m, const ContactGeometry& g,
                                                    double impact_speed_m_s) {
  if (m.wet_viscosity_Pa_s == 0.0) return m.normal_damping_factor;
  const double st = impact_stokes_number(g.effective_mass_kg, impact_speed_m_s,
                                         m.wet_viscosity_Pa_s, g.effective_radius_m);
  return m.damping_factor_per_ratio *
         damping_ratio_for_restitution(m.restitution *
                                       wet_restitution_ratio(st, m.wet_critical_stokes));
}
// The dry dashpot's share of a wet one's loss (the rest is the slurry's: Channel::lubrication).
inline void split_wet_damping(const ContactModel& m, double factor, ChannelEnergies& energy_J) {
  if (m.wet_viscosity_Pa_s == 0.0 || !(factor > 0.0)) return;
  const double dry_J = energy_J[Channel::normal_damping] * (m.normal_damping_factor / factor);
  energy_J[Channel::lubrication] += energy_J[Channel::normal_damping] - dry_J;
  energy_J[Channel::normal_damping] = dry_J;
}
[[gnu::always_inline]] inline double corrected_gamma(const ContactModel& m,
                                                     const ContactGeometry& g, double gamma,
                                                     double tangent_stiffness_N_m, double dt) {
  return gamma *
         (1.0 + m.damping_step_correction * dt * dt * tangent_stiffness_N_m / g.effective_mass_kg);
}
// (`factor`: damping_factor; the tangential dashpot takes the dry gamma.)
[[gnu::always_inline]] inline NormalDashpot normal_dashpot(const ContactModel& m,
                                                           const ContactGeometry& g,
                                                           const NormalSpring& spring, double dt,
                                                           double factor) {
  const double root = std::sqrt(g.effective_mass_kg * spring.tangent_stiffness_N_m);
  const double gamma = m.normal_damping_factor * root;
  const Vec3& v =
      m.liggghts_convention ? g.relative_velocity_m_s : g.predicted_relative_velocity_m_s;
  double force =
      -corrected_gamma(m, g, factor * root, spring.tangent_stiffness_N_m, dt) * dot(v, g.normal);
  if (m.limit_normal_force && spring.force_N + force < 0.0) force = -spring.force_N;
  return {gamma, force};
}

// The first and the last step of a contact. Velocity Verlet applies each force for the whole
// step around its time, but a contact begins and ends inside a step, and its dashpot force
// jumps there (the linear law's by gamma_n v). So the impulse those two steps give is the law's
// own over the time actually in contact, the overlap taken linear in time: for a force
// C delta^p over the time T in which delta grows from 0 at the speed u, C (u T)^p T / (p + 1).
struct NormalImpulse {
  double elastic_N_s;
  double damping_N_s;
};
template <NormalLaw Law>
inline NormalImpulse normal_impulse(const ContactModel& m, const ContactGeometry& g,
                                    double overlap_speed_m_s, double normal_velocity_m_s,
                                    double covered_s, double dt, double factor) {
  constexpr double spring_exponent = Law == NormalLaw::linear ? 1.0 : 1.5;
  constexpr double dashpot_exponent = Law == NormalLaw::linear ? 0.0 : 0.25;  // sqrt(S_n)
  const NormalSpring peak =
      normal_spring<Law>(m, g.effective_radius_m, overlap_speed_m_s * covered_s);
  const double gamma =
      corrected_gamma(m, g, factor * std::sqrt(g.effective_mass_kg * peak.tangent_stiffness_N_m),
                      peak.tangent_stiffness_N_m, dt);
  NormalImpulse out{peak.force_N * covered_s / (spring_exponent + 1.0),
                    -gamma * normal_velocity_m_s * covered_s / (dashpot_exponent + 1.0)};
  if (m.limit_normal_force && out.elastic_N_s + out.damping_N_s < 0.0)
    out.damping_N_s = -out.elastic_N_s;
  return out;
}

// Friction limit: Coulomb, mu max(F_n, 0), on the whole tangential force (Luding 2008 eq. 20);
// LIGGGHTS: mu |F_n| (tangential_model_history.h).
[[gnu::always_inline]] inline double friction_limit_N(const ContactModel& m,
                                                      double normal_force_N) {
  return m.sliding_friction *
         (m.liggghts_convention ? std::abs(normal_force_N) : std::max(normal_force_N, 0.0));
}

// Tangential: the Cundall-Strack spring and its dashpot behind the friction limit.
template <NormalLaw Law>
[[gnu::always_inline]] inline SpringSliderStep tangential(
    const ContactModel& m, const ContactGeometry& g, ContactHistory& h, const NormalSpring& spring,
    const NormalSpring& prev_spring, bool started, double gamma_n, double cap_N, double dt) {
  const Vec3& n = g.normal;
  const double r_eff = g.effective_radius_m;
  const Vec3 v_t = tangential_part(g.relative_velocity_m_s, n);
  const Vec3 v_t_damping =
      m.liggghts_convention ? v_t : tangential_part(g.predicted_relative_velocity_m_s, n);
  const double k_t = tangential_stiffness<Law>(m, spring, r_eff, g.overlap_m);
  const double k_t_prev =
      started ? k_t : tangential_stiffness<Law>(m, prev_spring, r_eff, h.overlap_m);
  const double gamma_t = tangential_damping_coefficient(m, gamma_n, g.effective_mass_kg, k_t);
  return spring_slider(h.tangential_spring_m, n, v_t, v_t_damping, dt, k_t, k_t_prev, cap_N,
                       gamma_t, h.tangential_elastic_N, h.tangential_damping_N,
                       m.liggghts_convention);
}

// Rolling resistance: its torque on i split into the elastic (or constant) and the dashpot
// part, the step's loss, stiffness work and stored energy.
struct RollingStep {
  Vec3 elastic;
  Vec3 damping;
  double loss_J = 0.0;
  double stiffness_work_J = 0.0;
  double stored_J = 0.0;
};
inline RollingStep rolling(const ContactModel& m, const ContactGeometry& g, RollingState* r,
                           const NormalSpring& spring, const NormalSpring& prev_spring, double dt) {
  RollingStep out;
  const Vec3& n = g.normal;
  const double r_eff = g.effective_radius_m;
  const Vec3 w_r = tangential_part(g.relative_angular_velocity_rad_s, n);
  if (m.rolling == RollingModel::constant_torque) {
    // M_r = -mu_r F_n,el R* w_r/|w_r| (Ai et al. 2011 model A; LIGGGHTS rolling_model_cdt.h).
    const double w = norm(w_r);
    if (w > 0.0) out.elastic = w_r * (-m.rolling_friction * spring.force_N * r_eff / w);
    out.loss_J = -0.5 * dt * dot(r->elastic_N_m + out.elastic, w_r);
    return out;
  }
  const double k_r = rolling_stiffness(m, spring.secant_stiffness_N_m, r_eff);
  const double k_r_prev = rolling_stiffness(m, prev_spring.secant_stiffness_N_m, r_eff);
  const double c_r = m.rolling_damping_ratio * 2.0 * std::sqrt(g.rolling_inertia_kg_m2 * k_r);
  const double moment_cap = m.rolling_friction * r_eff * spring.force_N;
  const SpringSliderStep step = spring_slider(
      r->spring_rad, n, w_r, tangential_part(g.predicted_relative_angular_velocity_rad_s, n), dt,
      k_r, k_r_prev, moment_cap, c_r, r->elastic_N_m, r->damping_N_m, m.liggghts_convention);
  out.elastic = step.elastic;
  out.damping = step.damping;
  out.loss_J = step.damping_J + step.slip_J;
  out.stiffness_work_J = step.stiffness_work_J;
  out.stored_J = step.stored_J;
  return out;
}

}  // namespace slot

}  // namespace detail

// Evaluates a touching contact (overlap > 0) for the step that ends at time_s, after a drift of
// dt (0 for the first force evaluation of a run), and updates its history and event totals.
// `rolling` is the contact's rolling history; it may be null only where m.rolling is none.
template <NormalLaw Law>
[[gnu::always_inline]] inline ContactOutcome evaluate_contact(const ContactModel& m,
                                                              const ContactGeometry& g,
                                                              ContactState& st, double dt,
                                                              double time_s,
                                                              RollingState* rolling = nullptr) {
  using namespace detail;
  ContactOutcome out;
  ContactHistory& h = st.history;
  EventTotals& ev = st.event;
  const Vec3& n = g.normal;
  const double delta = g.overlap_m;

  if (!h.active) {
    st = ContactState{};
    if (rolling != nullptr) *rolling = RollingState{};
    h.active = true;
    out.started = true;
  }
  const Vec3 prev_force = previous_total_force(h, n);
  const Vec3 prev_rolling_torque =
      rolling != nullptr ? rolling->elastic_N_m + rolling->damping_N_m : Vec3{};
  const double v_n = dot(g.relative_velocity_m_s, n);  // < 0 while approaching

  // normal -> damping
  const NormalSpring spring = normal_spring<Law>(m, g.effective_radius_m, delta);
  const double factor = slot::damping_factor(m, g, out.started ? -v_n : ev.impact_speed_m_s);
  slot::NormalDashpot dashpot = slot::normal_dashpot(m, g, spring, dt, factor);
  double elastic_force = spring.force_N;
  if (out.started && v_n < 0.0 && delta < -v_n * dt && !m.liggghts_convention) {
    // The contact began delta / |v_n| ago: this step's impulse covers that and the half step
    // ahead.
    const double covered_s = delta / -v_n + 0.5 * dt;
    const slot::NormalImpulse first = slot::normal_impulse<Law>(
        m, g, -v_n, dot(g.predicted_relative_velocity_m_s, n), covered_s, dt, factor);
    elastic_force = first.elastic_N_s / dt;
    dashpot.force_N = first.damping_N_s / dt;
  }
  const double normal_force = elastic_force + dashpot.force_N;
  out.energy_J[Channel::normal_damping] = -0.5 * dt * (h.normal_damping_N + dashpot.force_N) * v_n;
  slot::split_wet_damping(m, factor, out.energy_J);
  out.stored_normal_J = spring.energy_J;

  // -> friction limit -> tangential
  const double cap = slot::friction_limit_N(m, normal_force);
  const NormalSpring prev_spring =
      out.started ? spring : normal_spring<Law>(m, g.effective_radius_m, h.overlap_m);
  const SpringSliderStep tangential =
      slot::tangential<Law>(m, g, h, spring, prev_spring, out.started, dashpot.gamma, cap, dt);
  out.tangential_force_N = tangential.elastic + tangential.damping;
  out.energy_J[Channel::tangential_damping] = tangential.damping_J;
  out.energy_J[Channel::sliding] = tangential.slip_J;
  out.energy_J[Channel::stiffness_work] = tangential.stiffness_work_J;
  out.stored_tangential_J = tangential.stored_J;

  // -> rolling
  const slot::RollingStep roll = m.rolling == RollingModel::none
                                     ? slot::RollingStep{}
                                     : slot::rolling(m, g, rolling, spring, prev_spring, dt);
  out.energy_J[Channel::rolling] = roll.loss_J;
  if (m.rolling == RollingModel::epsd) {
    out.energy_J[Channel::stiffness_work] += roll.stiffness_work_J;
    out.stored_rolling_J = roll.stored_J;
  }
  out.rolling_torque_on_i_N_m = roll.elastic + roll.damping;
  out.force_on_i_N = n * normal_force + out.tangential_force_N;
  if (g.partner_moves)
    out.work_by_partner_J = partner_work_J(g, prev_force, out.force_on_i_N, prev_rolling_torque,
                                           out.rolling_torque_on_i_N_m, dt);

  // Event totals. The first touch is placed inside the last drift by the approach speed.
  if (out.started) {
    ev.impact_speed_m_s = -v_n;
    ev.start_time_s = v_n < 0.0 ? time_s - std::min(delta / -v_n, dt) : time_s;
  }
  const double prev_elastic_N = out.started ? 0.0 : prev_spring.force_N;  // the law's, not
                                                                          // the first impulse's
  ev.strain_energy_J += 0.5 * (prev_elastic_N + spring.force_N) * (delta - h.overlap_m);
  ev.max_strain_energy_J = std::max(ev.max_strain_energy_J, ev.strain_energy_J);
  ev.max_overlap_m = std::max(ev.max_overlap_m, delta);
  ev.max_normal_force_N = std::max(ev.max_normal_force_N, normal_force);
  ev.energy_J += out.energy_J;

  h.normal_elastic_N = elastic_force;
  h.normal_damping_N = dashpot.force_N;
  h.tangential_elastic_N = tangential.elastic;
  h.tangential_damping_N = tangential.damping;
  if (rolling != nullptr) {
    rolling->elastic_N_m = roll.elastic;
    rolling->damping_N_m = roll.damping;
  }
  h.overlap_m = delta;
  return out;
}

// The impulse the last touching step owed (or gave too much): its force acted for the whole
// step around t_k, the contact lasted from t_k - dt/2 to t_k + sigma, sigma = delta_k / v_k with
// v_k the separation speed at t_k (the drift's, less this contact's own last half kick). Given
// at the step that finds the contact ended; none for a contact of one step, whose first
// impulse already covered it.
namespace detail {
template <NormalLaw Law>
inline slot::NormalImpulse last_step_remainder(const ContactModel& m, const ContactGeometry& g,
                                               const ContactState& st, double dt, double time_s) {
  const ContactHistory& h = st.history;
  const double v_n = dot(g.relative_velocity_m_s, g.normal);
  if (!(dt > 0.0) || st.event.start_time_s >= time_s - 2.0 * dt || m.liggghts_convention) return {};
  double v_k = v_n - 0.5 * dt * (h.normal_elastic_N + h.normal_damping_N) / g.effective_mass_kg;
  if (!(v_k > 0.0)) v_k = v_n;
  if (!(v_k > 0.0)) return {};
  const double covered_s = std::min(h.overlap_m / v_k, dt) + 0.5 * dt;
  const slot::NormalImpulse exact = slot::normal_impulse<Law>(
      m, g, v_k, v_k, covered_s, dt, slot::damping_factor(m, g, st.event.impact_speed_m_s));
  return {exact.elastic_N_s - h.normal_elastic_N * dt, exact.damping_N_s - h.normal_damping_N * dt};
}
}  // namespace detail

// Ends an active contact whose overlap became <= 0 during the drift of dt that ended at
// time_s: the forces of the last touching step do their last half step of work, the energy
// left in the tangential and rolling springs is lost, and the event is filled in. The state is
// cleared.
template <NormalLaw Law>
inline ContactOutcome finish_contact(const ContactModel& m, const ContactGeometry& g,
                                     ContactState& st, double dt, double time_s,
                                     ContactEvent& event, RollingState* rolling = nullptr) {
  using namespace detail;
  ContactOutcome out;
  const ContactHistory& h = st.history;
  const Vec3& n = g.normal;
  const double v_n = dot(g.relative_velocity_m_s, n);
  const Vec3 v_t = tangential_part(g.relative_velocity_m_s, n);
  const Vec3 w_r = tangential_part(g.relative_angular_velocity_rad_s, n);

  out.energy_J[Channel::normal_damping] = -0.5 * dt * h.normal_damping_N * v_n;
  const slot::NormalImpulse last = last_step_remainder<Law>(m, g, st, dt, time_s);
  out.force_on_i_N = n * ((last.elastic_N_s + last.damping_N_s) / dt);
  out.energy_J[Channel::normal_damping] -= last.damping_N_s * v_n;
  slot::split_wet_damping(m, slot::damping_factor(m, g, st.event.impact_speed_m_s), out.energy_J);
  out.energy_J[Channel::tangential_damping] = -0.5 * dt * dot(h.tangential_damping_N, v_t);
  const NormalSpring prev_spring = normal_spring<Law>(m, g.effective_radius_m, h.overlap_m);
  const double k_t_prev =
      tangential_stiffness<Law>(m, prev_spring, g.effective_radius_m, h.overlap_m);
  const double tangential_stored_J =
      k_t_prev > 0.0 ? 0.5 * norm2(h.tangential_elastic_N) / k_t_prev : 0.0;
  out.energy_J[Channel::sliding] =
      -0.5 * dt * dot(h.tangential_elastic_N, v_t) + tangential_stored_J;
  const Vec3 prev_rolling_torque =
      rolling != nullptr ? rolling->elastic_N_m + rolling->damping_N_m : Vec3{};
  out.energy_J[Channel::rolling] = -0.5 * dt * dot(prev_rolling_torque, w_r);
  if (m.rolling == RollingModel::epsd) {
    const double k_r_prev =
        rolling_stiffness(m, prev_spring.secant_stiffness_N_m, g.effective_radius_m);
    if (k_r_prev > 0.0)
      out.energy_J[Channel::rolling] += 0.5 * norm2(rolling->elastic_N_m) / k_r_prev;
  }
  if (g.partner_moves)
    out.work_by_partner_J =
        partner_work_J(g, previous_total_force(h, n), Vec3{}, prev_rolling_torque, Vec3{}, dt) +
        dt * dot(out.force_on_i_N, g.partner_velocity_m_s);

  fill_open_event(st, time_s, event);
  const double separation_time_s = v_n > 0.0 ? time_s - std::min(-g.overlap_m / v_n, dt) : time_s;
  event.duration_s = separation_time_s - st.event.start_time_s;
  event.rebound_speed_m_s = v_n + dt * dot(out.force_on_i_N, n) / g.effective_mass_kg;
  event.energy_J += out.energy_J;
  event.ended_by_separation = true;
  st = ContactState{};
  if (rolling != nullptr) *rolling = RollingState{};
  return out;
}

}  // namespace stirdem

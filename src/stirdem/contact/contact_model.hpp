// SPDX-License-Identifier: MIT
#pragma once

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "stirdem/particles/material.hpp"

namespace stirdem {

enum class NormalLaw { linear, hertz };
// How the tangential dashpot coefficient is found:
//  from_stiffness: gamma_t = (the normal damping factor) * sqrt(m* k_t)   (EDEM, LIGGGHTS hertz)
//  equal_normal:   gamma_t = gamma_n                                      (LIGGGHTS hooke)
//  ratio:          gamma_t = ratio * gamma_n                              (LAMMPS x_gamma,t; 0 =
//  none)
enum class TangentialDamping { from_stiffness, equal_normal, ratio };
enum class RollingModel { none, constant_torque, epsd };
// Whose conventions the law follows where codes differ (docs/validation.md):
//  stirdem:  the Coulomb limit mu max(F_n, 0) caps the whole tangential force; dashpots on the
//            velocity predicted at the force's time; the discrete scheme's restitution corrected.
//  liggghts: LIGGGHTS 3.8's: the limit mu |F_n| caps the spring only and the tangential dashpot
//            is added while sticking (which can exceed the limit many times); the history
//            projected onto the tangent plane without rescaling; dashpots on the half-step
//            velocity; no correction of the scheme. For matching published LIGGGHTS results.
enum class ContactConvention { stirdem, liggghts };

// What a case file says about the contact of one pair of materials.
struct ContactSpec {
  NormalLaw law = NormalLaw::linear;
  double normal_stiffness_N_m = 1e7;               // linear law only
  std::optional<double> tangential_stiffness_N_m;  // linear law: given directly, or ...
  // ... as k_t / k_n (linear; default 2/7, which gives the tangential and normal oscillations
  // of a sphere the same period, Schaefer, Dippel & Wolf 1996). For Hertz, unset means Mindlin
  // k_t = 8 G* a; set means k_t = ratio * S_n.
  std::optional<double> tangential_stiffness_ratio;
  double restitution = 0.5;
  double sliding_friction = 0.5;
  std::optional<TangentialDamping> tangential_damping;  // default: equal_normal (linear),
                                                        // from_stiffness (Hertz)
  double tangential_damping_ratio = 1.0;
  RollingModel rolling = RollingModel::none;
  double rolling_friction = 0.0;
  double rolling_damping_ratio = 0.3;  // EPSD: fraction of critical rolling damping
  bool limit_normal_force = false;     // clamp F_n >= 0 (no attraction at the end of a contact)
  ContactConvention convention = ContactConvention::stirdem;
};

// The contact law of one pair of materials, with everything that does not depend on the two
// particles' sizes worked out.
struct ContactModel {
  NormalLaw law = NormalLaw::linear;
  double normal_stiffness_N_m = 0.0;      // linear
  double tangential_stiffness_N_m = 0.0;  // linear
  double youngs_star_Pa = 0.0;            // Hertz: E*
  double shear_star_Pa = 0.0;             // Hertz: G*
  bool mindlin = true;                    // Hertz: k_t = 8 G* a, else ratio * S_n
  double tangential_stiffness_ratio = 0.0;
  // gamma_n = normal_damping_factor * sqrt(m* S_n), S_n the normal tangent stiffness.
  double normal_damping_factor = 0.0;
  // a in the normal dashpot's factor (1 + a dt^2 S_n / m*): what makes the scheme's own impact
  // rebound with the given e at the case's steps per contact (damping_step_correction below;
  // 20 until the case's step is chosen).
  double damping_step_correction = 0.0;
  TangentialDamping tangential_damping = TangentialDamping::equal_normal;
  double tangential_damping_ratio = 1.0;
  double restitution = 0.0;
  double sliding_friction = 0.0;
  RollingModel rolling = RollingModel::none;
  double rolling_friction = 0.0;
  double rolling_damping_ratio = 0.0;
  bool limit_normal_force = false;
  bool liggghts_convention = false;  // ContactConvention::liggghts
  // A slurry's wet-restitution closure: each contact's normal dashpot made for the restitution
  // e_dry (e_wet / e_dry)(St) of its impact (contact_kernel.hpp); a viscosity of 0: dry.
  double wet_viscosity_Pa_s = 0.0;
  double wet_critical_stokes = 35.0;
  // normal_damping_factor / zeta: 2 (linear), 2 sqrt(5/6) (Hertz).
  double damping_factor_per_ratio = 2.0;
};

// Damping ratio zeta of a linear spring-dashpot that rebounds with restitution e:
// zeta = -ln e / sqrt(pi^2 + ln^2 e) (exact for F_n allowed to go negative;
// docs/theory/contact-laws.md).
double damping_ratio_for_restitution(double restitution);

ContactModel resolve_contact(const ContactSpec& spec, const Material& a, const Material& b);

// The normal restitution the engine's own scheme gives a head-on impact on a wall at rest:
// velocity Verlet with the kernel of contact_kernel.hpp, `steps_per_contact` steps in the
// contact's duration (linear: damped, Hertz: elastic), the first touch at `phase` (0..1) of a
// step. Dimensionless: m* = 1 kg, R* = 1 m, 1 m/s, the model's stiffness set to 1.
double scheme_restitution(const ContactModel& model, double steps_per_contact, double phase);
// The mean over 16 phases of the first touch.
double scheme_restitution(const ContactModel& model, double steps_per_contact);
// The correction a for which the scheme's impact at `steps_per_contact`, averaged over where in
// a step it begins, rebounds as the continuous law does (with e itself unless
// limit_normal_force). Found by bisection on the one-dimensional impact.
double damping_step_correction(const ContactModel& model, double steps_per_contact = 20.0);

// The fewest steps per contact duration t_c that keep a contact's dashpots stable. A dashpot
// gamma on the velocity predicted from the last step's acceleration, v + a dt / 2, steps as
// two-step Adams-Bashforth, stable while gamma dt / m < 1 (on the half-step velocity of the
// LIGGGHTS convention, forward Euler: < 2). The normal one acts on m*; the tangential one on
// the contact point, which two solid spheres free to roll move as the mass (2/7) m*
// (1/m* + R^2/I per sphere, I = 2/5 m R^2). Hertz: at the overlap of an impact at
// `impact_speed_m_s`.
struct DashpotStability {
  double normal_steps = 0.0;
  double tangential_steps = 0.0;
  double steps() const { return std::max(normal_steps, tangential_steps); }
};
DashpotStability dashpot_stability(const ContactModel& model, double effective_mass_kg,
                                   double effective_radius_m, double contact_duration_s,
                                   double impact_speed_m_s);

// Effective moduli (LIGGGHTS global_properties.cpp; Mindlin's combination for G*).
double effective_youngs_modulus_Pa(const Material& a, const Material& b);
double effective_shear_modulus_Pa(const Material& a, const Material& b);

// Contact durations, used by the time-step rule and the verification tests.
// Linear: t_c = sqrt(m*/k_n) sqrt(pi^2 + ln^2 e) (damped oscillator, docs/theory/contact-laws.md).
double linear_contact_duration_s(double stiffness_N_m, double effective_mass_kg,
                                 double restitution);
// Hertz, elastic: t_c = 2.9432 delta_max / v (Johnson 1985, Contact Mechanics, section 11.4).
double hertz_contact_duration_s(double youngs_star_Pa, double effective_radius_m,
                                double effective_mass_kg, double impact_speed_m_s);
double hertz_max_overlap_m(double youngs_star_Pa, double effective_radius_m,
                           double effective_mass_kg, double impact_speed_m_s);

// The contact models of every pair of materials (symmetric).
class ContactTable {
 public:
  ContactTable() = default;
  ContactTable(int material_count, std::vector<ContactModel> models)
      : count_(material_count), models_(std::move(models)) {}
  const ContactModel& get(int a, int b) const { return models_[a * count_ + b]; }
  int material_count() const { return count_; }
  // The same contacts with every stiffness (linear k_n, k_t; Hertz E*, G*) times `factor`; the
  // restitution, so the damping factor, stays (a soft preparation).
  ContactTable with_stiffness_times(double factor) const;
  // Every pair's scheme correction made at the case's steps per contact (of its shortest
  // contact; a longer one has more steps, and the correction's dt^2 scales with them).
  ContactTable with_step_correction_at(double steps_per_contact) const;
  // Every pair's impacts damped as in a fluid of this viscosity (the wet-restitution closure).
  ContactTable with_wet_restitution(double viscosity_Pa_s, double critical_stokes) const;
  // How much longer every contact lasts at `factor` times the stiffness: linear t_c ~ k^-1/2,
  // Hertz t_c ~ E*^-2/5 (Johnson 1985, 11.4); the least over the pairs.
  double duration_factor(double stiffness_factor) const;

 private:
  int count_ = 0;
  std::vector<ContactModel> models_;
};

// A pair of materials whose contact differs from the default.
struct ContactOverride {
  int material_a = 0;
  int material_b = 0;
  ContactSpec spec;
};

ContactTable build_contact_table(const std::vector<Material>& materials,
                                 const ContactSpec& default_spec,
                                 const std::vector<ContactOverride>& overrides = {});

}  // namespace stirdem

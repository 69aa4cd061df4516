// SPDX-License-Identifier: MIT
#pragma once

// The slurry as the beads feel it: a fluid of given density and viscosity that fills the space
// between them, one-way coupled (its velocity is assumed, not solved). Its closures, each from
// its source: the slurry's properties from its recipe, the drag on a bead, the squeeze film
// between approaching surfaces and the torque on a spinning bead. The engine applies them
// (body_forces.hpp, the contact pass); docs/theory/slurry.md says what they assume.

#include <cmath>
#include <cstdint>
#include <memory>

#include "stirdem/contact/wet_restitution.hpp"  // (the wet-restitution closure, a contact law's)
#include "stirdem/core/constants.hpp"
#include "stirdem/core/vec3.hpp"
#include "stirdem/dynamics/swirl_table.hpp"

namespace stirdem {

// --- The slurry's properties -------------------------------------------------------------

// Krieger & Dougherty (1959): mu / mu_liquid = (1 - phi/phi_max)^(-[eta] phi_max).
inline double krieger_dougherty_relative_viscosity(double solids_fraction, double max_packing,
                                                   double intrinsic_viscosity = 2.5) {
  return std::pow(1.0 - solids_fraction / max_packing, -intrinsic_viscosity * max_packing);
}
// Einstein (1906): mu / mu_liquid = 1 + 2.5 phi, the dilute limit of the above.
inline double einstein_relative_viscosity(double solids_fraction) {
  return 1.0 + 2.5 * solids_fraction;
}

// A slurry mixed from solids and a liquid (water): its volume, density by mixture, solids
// volume fraction and (Krieger-Dougherty) viscosity.
struct SlurryRecipe {
  double solids_mass_kg = 0.0;
  double solids_density_kg_m3 = 0.0;
  double liquid_mass_kg = 0.0;
  double liquid_density_kg_m3 = 998.2;  // water at 20 C
  double liquid_viscosity_Pa_s = 1.002e-3;
  double max_packing = 0.6;
  double intrinsic_viscosity = 2.5;
};
struct SlurryProperties {
  double volume_m3 = 0.0;
  double density_kg_m3 = 0.0;
  double solids_volume_fraction = 0.0;
  double viscosity_Pa_s = 0.0;
};
SlurryProperties mix_slurry(const SlurryRecipe& r);

// --- Drag on a bead ----------------------------------------------------------------------

enum class DragLaw : std::uint8_t { none, stokes, schiller_naumann, di_felice, gidaspow };

// Particle Reynolds number rho_f d |u - v| / mu (Di Felice: times the voidage).
inline double particle_reynolds(double density_kg_m3, double viscosity_Pa_s, double diameter_m,
                                double relative_speed_m_s) {
  return density_kg_m3 * diameter_m * relative_speed_m_s / viscosity_Pa_s;
}
// Schiller & Naumann (1933): C_d = 24/Re (1 + 0.15 Re^0.687) below Re = 1000, 0.44 above.
inline double schiller_naumann_cd(double re) {
  return re < 1000.0 ? 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687)) : 0.44;
}
// Dallavalle (1948), the single-sphere law of Di Felice (1994): C_d = (0.63 + 4.8/sqrt(Re))^2.
inline double dallavalle_cd(double re) {
  const double a = 0.63 + 4.8 / std::sqrt(re);
  return a * a;
}
// Di Felice (1994): the exponent of the voidage function eps^(-chi).
inline double di_felice_exponent(double re) {
  const double l = 1.5 - std::log10(re);
  return 3.7 - 0.65 * std::exp(-0.5 * l * l);
}

// The drag on a bead of radius R moving at `relative_speed` through the fluid, as the
// coefficient beta of F = beta (u - v) (N s/m), at the local voidage (Di Felice only).
// F = 1/2 rho_f C_d pi R^2 |u - v| (u - v), times eps^(2 - chi) for Di Felice (the voidage
// function applied to the drag at the superficial velocity, as Di Felice 1994 and CFDEM's
// DiFeliceDrag); Gidaspow (Ergun's dense-bed law below a voidage of 0.8, Wen & Yu's above),
// at the local voidage.
double drag_coefficient_N_s_m(DragLaw law, double density_kg_m3, double viscosity_Pa_s,
                              double radius_m, double relative_speed_m_s, double voidage);

// The torque on a bead spinning at omega relative to the fluid's rotation, as the coefficient
// of T = c (Omega_fluid - omega): c = 8 pi mu R^3 (Stokes flow; Lamb 1932, Happel & Brenner).
inline double rotational_drag_coefficient_N_m_s(double viscosity_Pa_s, double radius_m) {
  return 8.0 * pi * viscosity_Pa_s * radius_m * radius_m * radius_m;
}

// --- Lubrication -------------------------------------------------------------------------

// The squeeze film between two surfaces of effective radius R* (R1 R2/(R1 + R2); a bead's R
// against a flat wall) approaching at v_n across the gap h, below the outer cut-off: the
// Reynolds lubrication force F = 6 pi mu R*^2 v_n / h (Brenner 1961, Cox 1974), the gap held
// at the inner cut-off (the surfaces' roughness) below it. As the coefficient c of
// F = -c v_n along the normal (N s/m); 0 beyond the outer cut-off.
struct Lubrication {
  double viscosity_Pa_s = 0.0;
  double outer_gap_m = 0.0;  // no film force beyond this gap
  double inner_gap_m = 0.0;  // the gap the force is held at below it
  bool tangential = false;   // the shear of the film too (tangential_coefficient_N_s_m)

  double coefficient_N_s_m(double effective_radius_m, double gap_m) const {
    if (!(gap_m < outer_gap_m)) return 0.0;
    const double h = gap_m > inner_gap_m ? gap_m : inner_gap_m;
    return 6.0 * pi * viscosity_Pa_s * effective_radius_m * effective_radius_m / h;
  }
  // The same force between spheres of radii R_i and R_j, their centres r apart (from j to i,
  // |r| = dist), as the factor s of F_i = -s (v . r) r with v the relative velocity of i:
  // c / |r|^2 with R*^2 = (R_i R_j)^2 / (R_i + R_j)^2, in one division (the films' pair loop).
  double pair_factor_N_s_m3(double radius_i_m, double radius_j_m, double dist_m) const {
    const double touch = radius_i_m + radius_j_m;
    const double gap_m = dist_m - touch;
    if (!(gap_m < outer_gap_m)) return 0.0;
    const double h = gap_m > inner_gap_m ? gap_m : inner_gap_m;
    const double rr = radius_i_m * radius_j_m;
    return 6.0 * pi * viscosity_Pa_s * rr * rr / (touch * touch * h * dist_m * dist_m);
  }
  // The film's resistance to the surfaces' sliding past each other, the leading term of a
  // sphere's translation along a wall: 6 pi mu R* (8/15) ln(R*/h) (Goldman, Cox and Brenner
  // 1967), against the surfaces' relative velocity at the gap (spin included), as DEM codes
  // take it for a pair with R* (Marshall 2011). Zero where the log is not positive.
  double tangential_coefficient_N_s_m(double effective_radius_m, double gap_m) const {
    if (!tangential || !(gap_m < outer_gap_m)) return 0.0;
    const double h = gap_m > inner_gap_m ? gap_m : inner_gap_m;
    const double log_term = std::log(effective_radius_m / h);
    return log_term > 0.0 ? 6.0 * pi * viscosity_Pa_s * effective_radius_m * 8.0 / 15.0 * log_term
                          : 0.0;
  }
};

// The film across `gap_m` along the unit normal toward particle i, at the surfaces' relative
// velocity predicted at the force's time (i's surface against its partner's, at the gap):
// the squeeze force along the normal and, with tangential films, the shear force across it,
// on i at the gap; what they dissipate in the step (held for dt against that velocity).
struct FilmOutcome {
  Vec3 force_on_i_N;
  double dissipated_J = 0.0;
};
[[gnu::always_inline]] inline FilmOutcome film_force(const Lubrication& films,
                                                     double effective_radius_m, double gap_m,
                                                     const Vec3& normal,
                                                     const Vec3& relative_velocity_m_s, double dt) {
  const double c = films.coefficient_N_s_m(effective_radius_m, gap_m);
  const double vn = dot(relative_velocity_m_s, normal);
  FilmOutcome out{normal * (-c * vn), c * vn * vn * dt};
  if (films.tangential) {
    const double ct = films.tangential_coefficient_N_s_m(effective_radius_m, gap_m);
    const Vec3 vt = relative_velocity_m_s - normal * vn;
    out.force_on_i_N -= vt * ct;
    out.dissipated_J += ct * norm2(vt) * dt;
  }
  return out;
}

// --- The assumed fluid motion ------------------------------------------------------------

// The fluid's velocity: at rest, turning as a solid body about an axis at a fraction of a
// shape group's angular speed (the stirrer's, in a mill), or swirling about it as a table
// u_theta(r, z) says (a CFD result at the group's speed reference_speed_rad_s, in the sense the
// group turns; scaled with the group's speed as it changes, so at rest while it stands).
// Or solved (`solved`): the fluid's velocity and pressure a coupled solver gives at each bead
// (coupling/solved_slurry.hpp), its grid set by SolvedFlow.
struct FluidFlow {
  enum class Kind : std::uint8_t { rest, solid_body, table, solved } kind = Kind::rest;
  int group = -1;                           // whose angular speed (solid_body, table)
  double speed_fraction = 0.0;              // of that speed (solid_body; 1 for a table)
  Vec3 axis_point_m;                        // z of a table is measured along the axis from here
  Vec3 axis{0.0, 0.0, 1.0};                 // unit
  std::shared_ptr<const SwirlTable> swirl;  // (table)
  double reference_speed_rad_s = 0.0;       // (table)
};

// The grid and coupling of a solved flow (flow = "solved"): the chamber's annulus about the
// stirrer's axis (the z axis) from the shaft's surface to the wall, filled from the bottom to the
// slurry's level, the cells and the smoothing kernel's half-width, and the DEM steps per fluid
// step.
struct SolvedFlow {
  double r_inner_m = 0.0;
  double r_outer_m = 0.0;
  double fill_height_m = 0.0;   // the free surface, a free-slip lid
  double bottom_z_m = 0.0;      // the chamber's bottom
  double shaft_from_z_m = 0.0;  // the shaft's end: the grid's inner wall turns above it
  int cells_r = 0;
  int cells_theta = 0;
  int cells_z = 0;
  double kernel_width_m = 0.0;
  int coupling_steps = 0;            // DEM steps per fluid step, at the case's step
  double coupling_interval_s = 0.0;  // the same in time (a preparation's longer steps take fewer)
};

// What a run's slurry is and which of its forces act. Absent (`present` false), the run is dry
// and bit for bit as without this.
struct SlurrySettings {
  bool present = false;
  double density_kg_m3 = 0.0;
  double viscosity_Pa_s = 0.0;
  DragLaw drag = DragLaw::di_felice;
  bool rotational_drag = false;
  FluidFlow flow;
  double voidage_cell_m = 0.0;  // edge of the cubic cells the voidage is averaged over
  int drag_refresh_steps = 1;   // steps between updates of each bead's drag coefficient
  Lubrication lubrication;      // off while its outer gap is 0
  SolvedFlow solved;            // (flow.kind solved)
  // The wet-restitution closure instead of the films (its damping is the contact models':
  // ContactTable::with_wet_restitution), at this critical Stokes number; 0: not it.
  double wet_critical_stokes = 0.0;
  bool lubricates() const { return present && lubrication.outer_gap_m > 0.0; }
};

}  // namespace stirdem

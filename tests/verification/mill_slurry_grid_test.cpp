// SPDX-License-Identifier: MIT
// The solved slurry on the grid a mill case picks: examples/10's lab pin mill (a 26 mm shaft
// in a 180 mm chamber, four 17 mm pins 120 mm through the axis), its slurry alone (no beads),
// on the grid solved_flow_grid gives it (cells of 1.5 of the largest bead's 6 mm: 9 x 36 x 13
// from the shaft to the wall and up to the slurry's level 0.1191 m). Taylor-Couette first,
// the shaft alone; then the stirrer's power on that grid and on one twice as fine, to show
// the grid's error.
//
// The regime. At 404 rpm the real slurry (1453 kg/m3, 2.48 mPa s) is turbulent round the pins
// (Re_tip = rho u_tip d / mu ~ 2.5e4) and far above the shaft's Couette instability: no grid
// of this size converges such a flow. The grid's error is measured where a grid can converge
// one: a laminar flow, steady in the stirrer's frame. Dynamic similarity lets either the
// speed or the viscosity go: the tests keep the density and (for the mill) the case's speed,
// so that the stirrer turns as in the case, and take the viscosity (or the speed) for the
// Reynolds number.
//
// The cost, which shapes the second test. From rest the flow settles on viscous times
// ((R2 - R1)^2 / nu for the gap); the fluid's step is the viscous limit of the first ring's
// r dtheta (3.0 mm on the case's grid, 1.3 mm on the fine one: 4.9 times the steps), the
// number of steps to settle the same at any Reynolds number below the advective limit's. A
// step costs about n^1.5 in the cells (docs/performance.md: 2.2 ms on 4096 cells, 14.1 ms on
// 13824), some 2.3 ms on the case's 4212 and 45-55 ms on the fine 33696. The case's grid
// settles from rest in 2304 steps (~8 s); the fine one would need ~11,000 (~10 min). So the
// fine grid starts from the case grid's settled flow, prolonged onto it, and runs half a
// turn (576 steps, ~30 s): what differs between the grids is mostly near the pins, which
// settles on their spacing's viscous time (~0.01 (R2 - R1)^2 / nu, against the half turn's
// 0.027); the slow swirl below the pins, which the power feels least, stays much as the
// case's grid had it. The fine grid's power over its two quarter turns shows how far it
// still moved.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "stirdem/core/constants.hpp"
#include "stirdem/core/vec3.hpp"
#include "stirdem/fluid/annulus_flow.hpp"
#include "stirdem/fluid/annulus_grid.hpp"
#include "stirdem/fluid/solid_cover.hpp"
#include "stirdem/fluid/turning_cover.hpp"
#include "stirdem/geometry/shape.hpp"
#include "stirdem/geometry/stirred_mill.hpp"
#include "support/couette.hpp"

namespace stirdem {
namespace {

// examples/10_lab_mill_wet/case.toml and what solved_flow_grid makes of it.
constexpr double r_inner_m = 0.013;  // the shaft's surface
constexpr double r_outer_m = 0.090;  // the chamber's wall
constexpr double level_m = 0.1191;   // the slurry's and the beads' volume in the annulus
constexpr int case_nr = 9, case_ntheta = 36, case_nz = 13;
constexpr double slurry_density_kg_m3 = 1453.0;
constexpr double slurry_viscosity_Pa_s = 2.48e-3;
constexpr double case_speed_rad_s = 404.0 * 2.0 * pi / 60.0;
constexpr double pin_diameter_m = 0.017;
constexpr double tip_radius_m = 0.060;  // half the pin's 120 mm through the axis

// The case's grid, or one `refinement` times as fine in each direction.
AnnulusGrid case_grid(int refinement) {
  return AnnulusGrid({r_inner_m, r_outer_m, level_m, refinement * case_nr, refinement * case_ntheta,
                      refinement * case_nz});
}

// Couette flow in this chamber (tests/support/couette.hpp).
double couette_torque_N_m(double viscosity_Pa_s, double omega_rad_s, double length_m) {
  return test::couette_torque_N_m(viscosity_Pa_s, omega_rad_s, r_inner_m, r_outer_m, length_m);
}
double couette_u_theta_m_s(double omega_rad_s, double r_m) {
  return test::couette_u_theta_m_s(omega_rad_s, r_m, r_inner_m, r_outer_m);
}

// The case's grid holds the shaft as its turning inner wall, whatever resolution it has in
// theta and z: the torque must be the analytical one there too. The shaft's Reynolds number
// omega R1 (R2 - R1) / nu is 20 (the real slurry at 0.33 rpm): below the onset of Taylor
// vortices (about 70 for R1/R2 = 0.5 and higher for thinner shafts, here 0.14; Esser &
// Grossmann, Phys. Fluids 8, 1814, 1996), so the Couette flow is the stable one. Both ends
// slip, so that the flow is the two-dimensional one over the slurry's whole height.
TEST(TaylorCouette, OnTheCaseGridTheShaftsTorqueIsTheAnalyticalOne) {
  AnnulusFlowSpec spec;
  spec.density_kg_m3 = slurry_density_kg_m3;
  spec.viscosity_Pa_s = slurry_viscosity_Pa_s;
  spec.bottom = EndWall::free_slip;
  spec.top = EndWall::free_slip;
  AnnulusFlow flow(case_grid(1), spec);
  const double nu_m2_s = spec.viscosity_Pa_s / spec.density_kg_m3;
  const double gap_m = r_outer_m - r_inner_m;
  const double omega_rad_s = 20.0 * nu_m2_s / (r_inner_m * gap_m);
  flow.set_inner_speed(omega_rad_s);

  // From rest, the slowest mode dies as exp(-pi^2 nu t / (R2 - R1)^2) or faster: half the
  // diffusion time leaves it below 1 %, three quarters of it below 3 %. (About 2500 steps.)
  const double end_s = 0.6 * gap_m * gap_m / nu_m2_s;
  double torque_at_three_quarters = 0.0;
  while (flow.time_s() < end_s) {
    const double dt = std::min(flow.stable_time_step_s(), end_s - flow.time_s() + 1e-12);
    flow.step(dt);
    if (torque_at_three_quarters == 0.0 && flow.time_s() > 0.75 * end_s) {
      torque_at_three_quarters = flow.inner_wall_torque_N_m();
    }
  }
  const double expected = couette_torque_N_m(spec.viscosity_Pa_s, omega_rad_s, level_m);
  const double inner = flow.inner_wall_torque_N_m();
  const double outer = flow.outer_wall_torque_N_m();
  const double r_mid = 0.5 * (r_inner_m + r_outer_m);
  const double u_mid = flow.u_theta_at(r_mid, 0.5 * level_m);
  const double u_mid_expected = couette_u_theta_m_s(omega_rad_s, r_mid);
  std::printf(
      "[measured] case grid %d x %d x %d, omega %.4e rad/s: Couette torque %.6e N m, shaft "
      "%.6e (%+.2e), outer wall %.6e (%+.2e); u_theta(r_mid) %.6e of %.6e m/s (%+.2e); "
      "divergence %.2e 1/s\n",
      case_nr, case_ntheta, case_nz, omega_rad_s, expected, inner, inner / expected - 1.0, outer,
      outer / inner - 1.0, u_mid, u_mid_expected, u_mid / u_mid_expected - 1.0,
      flow.max_divergence_1_s());

  EXPECT_NEAR(inner / torque_at_three_quarters, 1.0, 2e-3);  // settled
  EXPECT_NEAR(inner / expected, 1.0, 0.02);
  EXPECT_NEAR(outer / inner, 1.0, 0.02);
  EXPECT_NEAR(u_mid / u_mid_expected, 1.0, 0.02);
  // Divergence-free to round-off, against the flow's strain rate omega R1 / (R2 - R1).
  EXPECT_LT(flow.max_divergence_1_s(), 1e-10 * omega_rad_s * r_inner_m / gap_m);
}

// The lab mill of examples/10 (its [mill] and [stirrer] tables).
StirredMill lab_mill() {
  StirredMill m;
  m.chamber_diameter_m = 0.180;
  m.chamber_height_m = 0.224;
  m.lid = true;
  m.stirrer = StirrerKind::pins;
  m.shaft_diameter_m = 2.0 * r_inner_m;
  m.shaft_length_m = 0.186;
  m.pin_count = 4;
  m.pin_diameter_m = pin_diameter_m;
  m.pin_length_m = 2.0 * tip_radius_m;
  m.first_pin_from_top_m = 0.08325;
  m.pin_spacing_m = 0.0245;
  m.pin_phase_rad = 0.5 * pi;
  m.speed_rpm = 404.0;
  return m;
}

// The stirrer's parts the fluid sees besides the shaft, chosen and queried as SolvedSlurry's
// constructor does (the shapes that move and sweep, in the world, whose z is the grid's for a
// vertical chamber with its floor at 0): the four pins as build_stirred_mill makes them
// (flat-ended cylinders), at the stirrer's angle 0. The upper pin is above the slurry and the
// second crosses its level: the cover sees them cut at the grid's top.
struct StirrerParts {
  SignedDistance at_zero_m;
  int count = 0;
};
StirrerParts lab_stirrer_parts() {
  // (The shapes keep a pointer to their group: the geometry outlives them.)
  static const MillGeometry geometry = build_stirred_mill(lab_mill());
  std::vector<PlacedShape> parts;
  for (const Shape& s : geometry.shapes) {
    if (s.group < 0) continue;
    const PlacedShape placed(s, &geometry.groups[static_cast<std::size_t>(s.group)]);
    if (placed.moves() && placed.sweep_radius_m() > 0.0) parts.push_back(placed);
  }
  const int count = static_cast<int>(parts.size());
  return {[parts = std::move(parts)](const Vec3& x) {
            double d = std::numeric_limits<double>::infinity();
            for (const PlacedShape& p : parts) d = std::min(d, p.query(x).distance_m);
            return d;
          },
          count};
}

// The works and losses since the start (J), as SolvedSlurry::couple sums them, and the
// kinetic energy and time when taken.
struct Works {
  double time_s = 0.0;
  double shaft_J = 0.0;       // the shaft's viscous torque x its turn (trapezoid over a step)
  double cover_J = 0.0;       // the pins' push x their velocity
  double viscous_J = 0.0;     // the grid's viscous dissipation (trapezoid over a step)
  double cover_loss_J = 0.0;  // at the covered faces: their work less the kinetic energy it gave
  double kinetic_J = 0.0;

  Works operator-(const Works& o) const {
    return {time_s - o.time_s,       shaft_J - o.shaft_J,           cover_J - o.cover_J,
            viscous_J - o.viscous_J, cover_loss_J - o.cover_loss_J, kinetic_J - o.kinetic_J};
  }
  double power_W() const { return (shaft_J + cover_J) / time_s; }
};

// The slurry alone in the lab mill on one grid, stirred as SolvedSlurry::couple stirs it: the
// shaft the grid's inner wall at omega, the pins' cover sampled once and turned to the
// stirrer's angle before each step, the penalisation's relaxation time the step's; the
// bottom no-slip, the free surface free-slip (SolvedSlurry's ends). One fixed step, a whole
// fraction of a quarter turn (see the test).
class StirredSlurry {
 public:
  StirredSlurry(const AnnulusGrid& grid, double viscosity_Pa_s, double omega_rad_s,
                double start_angle_rad)
      : flow_(grid, {slurry_density_kg_m3, viscosity_Pa_s, EndWall::no_slip, EndWall::free_slip}),
        cover_(grid, lab_stirrer_parts().at_zero_m),
        omega_rad_s_(omega_rad_s),
        start_angle_rad_(start_angle_rad) {
    flow_.set_inner_speed(omega_rad_s);
    // A tenth under the stable step of the flow at rest: the developed flow's advection takes
    // a few per cent more of the limit (checked as it runs, against the limit itself).
    steps_per_quarter_turn_ =
        static_cast<int>(std::ceil(0.5 * pi / omega_rad_s / (0.9 * flow_.stable_time_step_s())));
    step_s_ = 0.5 * pi / omega_rad_s / steps_per_quarter_turn_;
    restart();
  }

  AnnulusFlow& flow() { return flow_; }
  const AnnulusFlow& flow() const { return flow_; }
  int steps_per_quarter_turn() const { return steps_per_quarter_turn_; }
  double step_s() const { return step_s_; }
  // The largest step over the stable limit seen (every 16 steps).
  double worst_step_ratio() const { return worst_step_ratio_; }

  // After the velocity was set from outside: the torque and dissipation the next step's
  // trapezoids start from.
  void restart() {
    torque_N_m_ = flow_.inner_wall_torque_N_m();
    viscous_W_ = flow_.viscous_dissipation_W();
  }

  void advance_quarter_turns(int quarter_turns) {
    for (int n = 0; n < quarter_turns * steps_per_quarter_turn_; ++n) step();
  }

  Works works() const {
    Works w = totals_;
    w.kinetic_J = flow_.kinetic_energy_J();
    return w;
  }

 private:
  void step() {
    const double h = step_s_;
    // (The angle from the step count, not summed: whole quarter turns stay whole cells.)
    const double angle = start_angle_rad_ + omega_rad_s_ * h * static_cast<double>(steps_);
    set_penalisation(cover_.at(angle, omega_rad_s_), penalisation_time_s(h), flow_);
    flow_.step(h);
    const double torque = flow_.inner_wall_torque_N_m();
    const double viscous = flow_.viscous_dissipation_W();
    totals_.shaft_J += 0.5 * (torque_N_m_ + torque) * omega_rad_s_ * h;
    totals_.viscous_J += 0.5 * (viscous_W_ + viscous) * h;
    torque_N_m_ = torque;
    viscous_W_ = viscous;
    const std::vector<double>& push = flow_.penal_momentum_kg_m_s();
    const std::vector<double>& target = flow_.penal_target_m_s();
    double cover_J = 0.0;
    for (std::size_t f = 0; f < push.size(); ++f) cover_J += push[f] * target[f];
    totals_.cover_J += cover_J;
    // (What the covered faces dissipate: the bodies' work less the kinetic energy the
    // penalisation's implicit update gave the fluid, as SolvedSlurry books it.)
    totals_.cover_loss_J += cover_J - flow_.penal_kinetic_J();
    totals_.time_s += h;
    ++steps_;
    if (steps_ % 16 == 0)
      worst_step_ratio_ = std::max(worst_step_ratio_, h / flow_.stable_time_step_s(1.0));
  }

  AnnulusFlow flow_;
  TurningCover cover_;
  double omega_rad_s_ = 0.0;
  double start_angle_rad_ = 0.0;
  int steps_per_quarter_turn_ = 0;
  double step_s_ = 0.0;
  long long steps_ = 0;
  double torque_N_m_ = 0.0, viscous_W_ = 0.0;
  double worst_step_ratio_ = 0.0;
  Works totals_;
};

// The largest difference between a flow and an earlier one turned by `cells` cells along
// theta (face by face, m/s).
double turned_difference_m_s(const AnnulusGrid& g, const std::vector<double>& earlier,
                             const std::vector<double>& later, int cells) {
  double most = 0.0;
  for (int f = 0; f < g.face_count(); ++f) {
    const FaceIndex x = g.face_index(f);
    const int turned = x.kind == FaceKind::r       ? g.r_face(x.i, x.j + cells, x.k)
                       : x.kind == FaceKind::theta ? g.theta_face(x.i, x.j + cells, x.k)
                                                   : g.z_face(x.i, x.j + cells, x.k);
    most = std::max(most, std::abs(later[turned] - earlier[f]));
  }
  return most;
}

// A coarse flow onto a finer grid: each face's component of the coarse velocity at its centre
// (trilinear, the walls' values at the walls), then made divergence-free.
void prolong(const AnnulusFlow& coarse, AnnulusFlow& fine) {
  const AnnulusGrid& g = fine.grid();
  std::vector<double>& u = fine.velocity_m_s();
  for (int f = 0; f < g.face_count(); ++f) {
    u[f] = g.is_wall_face(f)
               ? 0.0
               : dot(coarse.velocity_at(to_cartesian(g.face_centre(f))), face_direction(g, f));
  }
  fine.project();
}

// The stirrer's power on the fluid, P = T_shaft omega + sum over the covered faces of
// push . u_body / h (SolvedSlurry's fluid_stirring), on the case's grid and on one twice as
// fine.
//
// The flow: the case's speed (404 rpm, tip speed 2.54 m/s), the viscosity raised (3.1 Pa s,
// 1260 times the slurry's) to a tip Reynolds number rho u_tip d / mu of 20: the shaft's
// omega R1 (R2 - R1) / nu is then 20 and a pin's, on the fluid's slip past it, under 20, so
// that the flow is laminar and steady in the stirrer's frame (a cylinder sheds vortices from
// about 47). Started from rest on the case's grid, 9 turns: 0.49 (R2 - R1)^2 / nu, some 7
// times the slowest viscous mode's time (the swirl below the pins, between the floor, the
// walls and the pins' region, ~0.07 (R2 - R1)^2 / nu).
//
// The step: one for the run, a whole fraction of a quarter turn. A quarter turn is then 9
// whole cells of the periodic grid (18 of the fine), after which the cover is its pattern
// moved by whole cells: a window of whole quarter turns averages the cover's cell-to-cell
// blend exactly, and a flow settled in the stirrer's frame is the one of a quarter turn
// earlier moved by those cells, to round-off, while a cover that stood still would leave a
// flow steady in the chamber's frame instead.
//
// The grid's error (Richardson): on grids h and h/2, P_h - P = C h^p gives the coarse's error
// (P_h - P_h/2) / (1 - 2^-p) and the fine's (P_h - P_h/2) / (2^p - 1). p = 1: the pins are
// 2 cells across on the case's grid, and their surface is first order (the covered fraction
// smoothed over a cell, and the penalisation's Brinkman layer sqrt(nu tau), tau the fluid's
// step, so in the viscous limit in proportion to the cell: 1.1 mm of the pin's 8.5 mm radius
// on the case's grid); not the second-order interior, nor the shaft's exact Couette fluxes.
TEST(MillSlurryGrid, TheStirrersPowerOnTheCaseGridAndOnOneTwiceAsFine) {
  const double omega = case_speed_rad_s;
  const double tip_speed_m_s = omega * tip_radius_m;
  const double viscosity_Pa_s = slurry_density_kg_m3 * tip_speed_m_s * pin_diameter_m / 20.0;
  const double nu_m2_s = viscosity_Pa_s / slurry_density_kg_m3;
  const double gap_m = r_outer_m - r_inner_m;
  const double viscous_time_s = gap_m * gap_m / nu_m2_s;
  ASSERT_EQ(lab_stirrer_parts().count, 4);  // the pins; the shaft is the grid's wall

  // The case's grid, from rest: 36 quarter turns; the power over quarter turns 20-28 and
  // 28-36 (two turns each), and the flow a quarter turn before the end.
  constexpr int quarter_turns = 36, window = 8;
  StirredSlurry coarse(case_grid(1), viscosity_Pa_s, omega, 0.0);
  coarse.advance_quarter_turns(quarter_turns - 2 * window);
  const Works c0 = coarse.works();
  coarse.advance_quarter_turns(window);
  const Works c1 = coarse.works();
  coarse.advance_quarter_turns(window - 1);
  const std::vector<double> coarse_before = coarse.flow().velocity_m_s();
  coarse.advance_quarter_turns(1);
  const Works c2 = coarse.works();
  const Works earlier = c1 - c0, last = c2 - c1;
  const double coarse_turned_m_s = turned_difference_m_s(
      coarse.flow().grid(), coarse_before, coarse.flow().velocity_m_s(), case_ntheta / 4);

  // The fine grid, from the case grid's last flow at the stirrer's angle then (9 turns): a
  // quarter turn to take on its own pins, the next one measured.
  StirredSlurry fine(case_grid(2), viscosity_Pa_s, omega, quarter_turns * 0.5 * pi);
  prolong(coarse.flow(), fine.flow());
  fine.restart();
  const Works f0 = fine.works();
  fine.advance_quarter_turns(1);
  const Works f1 = fine.works();
  const std::vector<double> fine_before = fine.flow().velocity_m_s();
  fine.advance_quarter_turns(1);
  const Works f2 = fine.works();
  const Works fine_first = f1 - f0, fine_last = f2 - f1;
  const double fine_turned_m_s = turned_difference_m_s(
      fine.flow().grid(), fine_before, fine.flow().velocity_m_s(), 2 * case_ntheta / 4);

  const double p_coarse = last.power_W(), p_fine = fine_last.power_W();
  const double difference = p_coarse / p_fine - 1.0;
  const double couette_W = couette_torque_N_m(viscosity_Pa_s, omega, level_m) * omega;
  std::printf(
      "[measured] mill slurry: mu %.4g Pa s, Re_tip 20, viscous time %.4g s; steps %.4e s "
      "(case grid, %d a quarter turn) and %.4e s (fine, %d), at most %.3f and %.3f of the "
      "stable limit\n",
      viscosity_Pa_s, viscous_time_s, coarse.step_s(), coarse.steps_per_quarter_turn(),
      fine.step_s(), fine.steps_per_quarter_turn(), coarse.worst_step_ratio(),
      fine.worst_step_ratio());
  std::printf(
      "[measured] case grid %d x %d x %d at %.3f viscous times: power %.6e W (shaft %.4e, pins "
      "%.4e; the two turns before %.6e, %+.2e); turned a quarter turn, the flow differs by "
      "%.2e of the tip speed\n",
      case_nr, case_ntheta, case_nz, c2.time_s / viscous_time_s, p_coarse,
      last.shaft_J / last.time_s, last.cover_J / last.time_s, earlier.power_W(),
      earlier.power_W() / p_coarse - 1.0, coarse_turned_m_s / tip_speed_m_s);
  std::printf(
      "[measured] fine grid %d x %d x %d: power %.6e W (shaft %.4e, pins %.4e; its first "
      "quarter turn %.6e, %+.2e); turned, the flow differs by %.2e of the tip speed\n",
      2 * case_nr, 2 * case_ntheta, 2 * case_nz, p_fine, fine_last.shaft_J / fine_last.time_s,
      fine_last.cover_J / fine_last.time_s, fine_first.power_W(),
      fine_first.power_W() / p_fine - 1.0, fine_turned_m_s / tip_speed_m_s);
  std::printf(
      "[measured] grid error (p = 1): case grid / fine - 1 = %+.3e; the case grid's error "
      "%+.3e, the fine's %+.3e, extrapolated power %.6e W; the shaft alone (Couette, ends "
      "slipping) %.4e W\n",
      difference, 2.0 * (p_coarse - p_fine) / p_fine, (p_coarse - p_fine) / p_fine,
      2.0 * p_fine - p_coarse, couette_W);

  // The work balance on the case's grid over the last two turns, as SolvedSlurry's ledger
  // books it: what the shaft and the pins put in = the viscous dissipation + the covered
  // faces' + the kinetic energy's change.
  const double in_J = last.shaft_J + last.cover_J;
  const double out_J = last.viscous_J + last.cover_loss_J + last.kinetic_J;
  std::printf(
      "[measured] balance over two turns: in %.6e J (shaft %.4e, pins %.4e), viscous %.6e, "
      "covered faces %.4e, kinetic change %+.3e: residual %+.3e of in\n",
      in_J, last.shaft_J, last.cover_J, last.viscous_J, last.cover_loss_J, last.kinetic_J,
      (in_J - out_J) / in_J);

  for (const Works* w : {&last, &fine_last}) {
    EXPECT_TRUE(std::isfinite(w->power_W()));
    EXPECT_GT(w->shaft_J, 0.0);  // the shaft drives the fluid
    EXPECT_GT(w->cover_J, 0.0);  // ... and so do the pins
  }
  EXPECT_LT(coarse.worst_step_ratio(), 1.0);
  EXPECT_LT(fine.worst_step_ratio(), 1.0);
  // Settled: the last two turns' power that of the two before, and the flow that of a quarter
  // turn before turned with the stirrer (a cover that did not turn would leave it differing
  // by a good part of the tip speed).
  EXPECT_NEAR(earlier.power_W() / p_coarse, 1.0, 0.01);
  EXPECT_LT(coarse_turned_m_s, 0.01 * tip_speed_m_s);
  // Of all divergence-free flows with the same boundary velocities the Stokes flow dissipates
  // the least (Helmholtz 1868; Batchelor, An Introduction to Fluid Dynamics, sec. 4.9): the
  // mill's flow meets the Couette flow's (shaft, wall, ends slipping) and more (the floor, the
  // pins), so its dissipation, the power in a steady state, is at least the Couette power.
  EXPECT_GT(p_coarse, couette_W);
  EXPECT_GT(p_fine, couette_W);
  // The grid's error: a first-order error at pins 2 cells across (the cover's smoothing over
  // a cell, a Brinkman layer of a seventh of the pin's radius) moves a drag that depends on
  // the pin's radius about logarithmically by some per cent to 10 % from one grid to the
  // other; what scales with the cell or the step (a sum per step missing its 1/h, the steps
  // 4.5 times apart; a cover turned by the wrong number of cells; a face's volume of the wrong
  // kind) moves it by far more than 20 %. Errors alike on both grids (the pins' push not
  // booked, a cover that stands) are the checks above's.
  EXPECT_NEAR(p_fine / p_coarse, 1.0, 0.2);
  EXPECT_NEAR((in_J - out_J) / in_J, 0.0, 0.02);
}

}  // namespace
}  // namespace stirdem

// SPDX-License-Identifier: MIT
// The fluid solver on the grid a mill case would use (a 13 mm shaft in a 90 mm chamber, 12
// cells across the gap, 48 around). Couette flow: the shaft turns, the ends slip freely, and
// from rest the flow settles to u_theta = A r + B / r, whose torque is known in closed form;
// the outer wall must take the same torque. Decay: a random divergence-free flow left to
// itself loses exactly the energy its viscous dissipation accounts for.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "stirdem/core/constants.hpp"
#include "stirdem/fluid/annulus_flow.hpp"
#include "support/couette.hpp"

namespace stirdem {
namespace {

constexpr double r_inner_m = 0.013;
constexpr double r_outer_m = 0.090;
constexpr double length_m = 0.1;

AnnulusGrid mill_grid(int nz) {
  return AnnulusGrid({r_inner_m, r_outer_m, length_m, 12, 48, nz});
}

// Couette flow in this chamber (tests/support/couette.hpp).
double couette_torque_N_m(double viscosity_Pa_s, double omega_rad_s) {
  return test::couette_torque_N_m(viscosity_Pa_s, omega_rad_s, r_inner_m, r_outer_m, length_m);
}
double couette_u_theta_m_s(double omega_rad_s, double r_m) {
  return test::couette_u_theta_m_s(omega_rad_s, r_m, r_inner_m, r_outer_m);
}

TEST(TaylorCouette, TheShaftsTorqueIsTheAnalyticalOne) {
  AnnulusFlowSpec spec;
  spec.density_kg_m3 = 1000.0;
  spec.viscosity_Pa_s = 1.0;
  spec.bottom = EndWall::free_slip;
  spec.top = EndWall::free_slip;
  AnnulusFlow flow(mill_grid(4), spec);
  const double nu_m2_s = spec.viscosity_Pa_s / spec.density_kg_m3;
  // The shaft's Reynolds number omega R1 (R2 - R1) / nu is 10: far below the onset of Taylor
  // vortices (about 70 for R1/R2 = 0.5 and higher for thinner shafts; Esser & Grossmann,
  // Phys. Fluids 8, 1814, 1996), so the Couette flow is the stable one.
  const double omega_rad_s = 10.0;
  flow.set_inner_speed(omega_rad_s);

  // From rest, the slowest mode dies as exp(-pi^2 nu t / (R2 - R1)^2) or faster: half the
  // diffusion time leaves it below 1 %, three quarters of it below 3 %.
  const double gap_m = r_outer_m - r_inner_m;
  const double end_s = 0.6 * gap_m * gap_m / nu_m2_s;
  double torque_at_three_quarters = 0.0;
  while (flow.time_s() < end_s) {
    const double dt = std::min(flow.stable_time_step_s(), end_s - flow.time_s() + 1e-12);
    flow.step(dt);
    if (torque_at_three_quarters == 0.0 && flow.time_s() > 0.75 * end_s) {
      torque_at_three_quarters = flow.inner_wall_torque_N_m();
    }
  }
  const double expected = couette_torque_N_m(spec.viscosity_Pa_s, omega_rad_s);
  const double inner = flow.inner_wall_torque_N_m();
  const double outer = flow.outer_wall_torque_N_m();
  const double r_mid = 0.5 * (r_inner_m + r_outer_m);
  const double u_mid = flow.u_theta_at(r_mid, 0.5 * length_m);
  const double u_mid_expected = couette_u_theta_m_s(omega_rad_s, r_mid);
  std::printf(
      "[measured] Couette torque %.6e N m, shaft %.6e (%+.2e), outer wall %.6e (%+.2e); "
      "u_theta(r_mid) %.6e of %.6e m/s (%+.2e); divergence %.2e 1/s\n",
      expected, inner, inner / expected - 1.0, outer, outer / inner - 1.0, u_mid, u_mid_expected,
      u_mid / u_mid_expected - 1.0, flow.max_divergence_1_s());

  EXPECT_NEAR(inner / torque_at_three_quarters, 1.0, 2e-3);  // settled
  EXPECT_NEAR(inner / expected, 1.0, 0.02);
  EXPECT_NEAR(outer / inner, 1.0, 0.02);
  EXPECT_NEAR(u_mid / u_mid_expected, 1.0, 0.02);
  // Divergence-free to round-off, against the flow's strain rate omega R1 / (R2 - R1).
  EXPECT_LT(flow.max_divergence_1_s(), 1e-10 * omega_rad_s * r_inner_m / gap_m);
}

TEST(TaylorCouette, ARandomFlowLosesTheEnergyItsViscosityDissipates) {
  AnnulusFlowSpec spec;
  spec.density_kg_m3 = 1000.0;
  spec.viscosity_Pa_s = 1.0;
  spec.bottom = EndWall::no_slip;
  spec.top = EndWall::free_slip;
  AnnulusFlow flow(mill_grid(8), spec);
  // Small enough that advection is a minor player (a cell Reynolds number of 0.01).
  const double speed_m_s = 1e-3;
  std::mt19937 random(42);
  std::uniform_real_distribution<double> uniform(-speed_m_s, speed_m_s);
  for (double& u : flow.velocity_m_s()) u = uniform(random);
  flow.project();
  ASSERT_LT(flow.max_divergence_1_s(), 1e-10 * speed_m_s / flow.grid().dr_m());

  const double start_J = flow.kinetic_energy_J();
  double dissipated_J = 0.0;
  double dissipation_W = flow.viscous_dissipation_W();
  bool monotonic = true;
  const double dt = 0.25 * flow.stable_time_step_s();
  for (int n = 0; n < 400; ++n) {
    const double before_J = flow.kinetic_energy_J();
    flow.step(dt);
    const double next_W = flow.viscous_dissipation_W();
    dissipated_J += 0.5 * dt * (dissipation_W + next_W);
    dissipation_W = next_W;
    monotonic = monotonic && flow.kinetic_energy_J() < before_J;
  }
  const double lost_J = start_J - flow.kinetic_energy_J();
  std::printf("[measured] decay: start %.6e, lost %.6e, dissipated %.6e (%.3e)\n", start_J, lost_J,
              dissipated_J, dissipated_J / lost_J - 1.0);
  EXPECT_TRUE(monotonic);
  EXPECT_GT(lost_J, 0.5 * start_J);  // most of it gone: a real test of the bookkeeping
  EXPECT_NEAR(dissipated_J / lost_J, 1.0, 0.02);
  EXPECT_LT(flow.max_divergence_1_s(), 1e-10 * speed_m_s / flow.grid().dr_m());
}

// The angular momentum about the axis, sum of rho V r u_theta over the theta-faces.
double angular_momentum_kg_m2_s(const AnnulusFlow& flow) {
  const AnnulusGrid& g = flow.grid();
  double sum = 0.0;
  for (int f = 0; f < g.face_count(); ++f) {
    const FaceIndex x = g.face_index(f);
    if (x.kind == FaceKind::theta) {
      sum += g.face_volume_m3(f) * g.r_centre_m(x.i) * flow.velocity_m_s()[f];
    }
  }
  return flow.spec().density_kg_m3 * sum;
}

TEST(TaylorCouette, WithoutViscosityAFlowKeepsItsEnergyAndAngularMomentum) {
  AnnulusFlowSpec spec;
  spec.density_kg_m3 = 1000.0;
  spec.viscosity_Pa_s = 0.0;
  spec.bottom = EndWall::no_slip;
  spec.top = EndWall::free_slip;
  AnnulusFlow flow(mill_grid(8), spec);
  const double speed_m_s = 1.0;
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(-speed_m_s, speed_m_s);
  for (double& u : flow.velocity_m_s()) u = uniform(random);
  flow.project();
  const double start_J = flow.kinetic_energy_J();
  const double start_L = angular_momentum_kg_m2_s(flow);
  // Long enough for the flow to cross the gap; the scheme's only loss of energy is the
  // Runge-Kutta scheme's, of third order in the step.
  const double dt = 0.25 * flow.stable_time_step_s();
  const double end_s = (r_outer_m - r_inner_m) / speed_m_s;
  while (flow.time_s() < end_s) flow.step(dt);
  const double change_J = flow.kinetic_energy_J() - start_J;
  const double change_L = angular_momentum_kg_m2_s(flow) - start_L;
  const double scale_L = spec.density_kg_m3 * flow.grid().volume_m3() * r_outer_m * speed_m_s;
  std::printf("[measured] inviscid: energy change %.3e, angular momentum change %.3e\n",
              change_J / start_J, change_L / scale_L);
  EXPECT_LT(std::abs(change_J), 1e-4 * start_J);
  EXPECT_LT(std::abs(change_L), 1e-12 * scale_L);
}

}  // namespace
}  // namespace stirdem

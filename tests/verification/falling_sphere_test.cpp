// SPDX-License-Identifier: MIT
// A sphere driven through the solved fluid, coupled to it as SolvedSlurry couples its beads but
// moved here by hand (no DEM engine): it reaches the terminal slip of Di Felice's drag, and the
// angular momentum it loses through the drag turns up in the fluid.
//
// The set-up. A 3 mm glass-like sphere (2500 kg/m^3) in a viscous slurry (0.05 Pa s) at rest,
// pushed by its weight less its buoyancy, (rho_p - rho_f) V g, but along e_theta: the annulus
// is periodic in theta, so only the cylinders' viscous stresses can take angular momentum from
// the fluid (along z the closed ends would take it through the pressure), and the angular
// momentum about the axis is what the coupling keeps exactly (BeadField spreads an azimuthal
// force as its torque). The fluid itself feels no such weight: a weight along a periodic
// direction has no hydrostatic balance. The sphere runs on a circle at mid-gap and mid-height,
// held on it as a bead on a wire would be: the constraint takes the radial and axial forces
// (the centripetal one too) and exerts no torque about the axis.
//
// The voidage is left at 1. The sphere is alone: its own volume smeared over the kernel would
// make it see a voidage of about 0.96, and Di Felice's law would hinder it by some 10 % as if
// it were in a crowd, an artefact of unresolved CFD-DEM. And with a uniform voidage the
// pressure exerts no torque on the fluid (its gradient sums to zero round each ring), so that
// what the fluid gains is the drag's alone; with a non-uniform one model A hands the pressure's
// push on the solids' volume to the beads, not modelled here.
//
// The exchange, as SolvedSlurry::couple makes it, every 5 ms: (1) the sphere's drag impulse
// since the last coupling spread as its reaction, less what the fluid's implicit drag gave it
// over that interval, becomes a source over the next one, and the implicit drag's rate on each
// face is K_f = B_f / m_f toward the sphere's velocity; (2) the fluid is stepped over the
// interval; (3) its velocity at the sphere is sampled for the sphere's steps in the interval,
// explicit, 0.1 ms each against the sphere's relaxation time m / beta of 15 ms. One departure:
// the sphere's impulse is summed in its own cylindrical components and put back at the
// coupling's place, so that its torque is the one the sphere felt along its path. A Cartesian
// sum spread at the coupling's place, as in SolvedSlurry, is off in angular impulse by about
// half the interval's turn times r F_r (and its square times r F_theta), and the checks below
// could not be exact.
//
// What is exact, and what is not:
// - the exchange: what the fluid's drag terms gave it (the implicit drag's momentum as
//   AnnulusFlow reports it, and the sources) is minus the sphere's drag impulse, but for the
//   last interval's, which the next coupling would settle: to round-off;
// - with the grid's viscosity off: the fluid's angular momentum, measured from its velocity,
//   plus the sphere's is the driving impulse plus that last interval's mismatch, to round-off
//   (central advection keeps angular momentum exactly, the pressure exerts no torque);
// - with it on, the cylinders take some: their torques are known only at the ends of the
//   fluid's steps (the Runge-Kutta stages between are the flow's), so their impulse is summed
//   by the trapezoid rule, and the balance holds to its error.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "stirdem/core/constants.hpp"
#include "stirdem/core/vec3.hpp"
#include "stirdem/dynamics/slurry.hpp"
#include "stirdem/fluid/annulus_flow.hpp"
#include "stirdem/fluid/bead_field.hpp"
#include "stirdem/fluid/drag_exchange.hpp"

namespace stirdem {
namespace {

constexpr double fluid_density_kg_m3 = 1000.0;
constexpr double viscosity_Pa_s = 0.05;
constexpr double sphere_radius_m = 1.5e-3;
constexpr double sphere_density_kg_m3 = 2500.0;
constexpr double orbit_radius_m = 0.04;  // mid-gap
constexpr double orbit_height_m = 0.02;  // mid-height
constexpr double start_angle_rad = 0.3;  // on no face
constexpr double kernel_width_m = 6e-3;  // two diameters, about a cell
constexpr double coupling_interval_s = 5e-3;
constexpr int sphere_steps = 50;  // per interval

// Cells of about 5 mm; the ends free-slip.
AnnulusGrid sphere_grid() {
  return AnnulusGrid({0.02, 0.06, 0.04, 8, 48, 8});
}

double sphere_volume_m3() {
  return 4.0 / 3.0 * pi * sphere_radius_m * sphere_radius_m * sphere_radius_m;
}
double sphere_mass_kg() {
  return sphere_density_kg_m3 * sphere_volume_m3();
}
// The weight less the buoyancy (Archimedes).
double driving_force_N() {
  return (sphere_density_kg_m3 - fluid_density_kg_m3) * sphere_volume_m3() * standard_gravity_m_s2;
}

// Di Felice's drag at voidage 1 is Dallavalle's (1948), C_d = (0.63 + 4.8 / sqrt(Re))^2, Re =
// rho d u / mu. Against the driving force, 1/2 rho C_d pi R^2 u^2 = F, i.e. sqrt(C_d) u =
// 0.63 u + 4.8 sqrt(mu u / (rho d)) = sqrt(2 F / (rho pi R^2)): a quadratic in sqrt(u).
double terminal_slip_m_s() {
  const double d = 2.0 * sphere_radius_m;
  const double a = 0.63;
  const double b = 4.8 * std::sqrt(viscosity_Pa_s / (fluid_density_kg_m3 * d));
  const double c = std::sqrt(2.0 * driving_force_N() /
                             (fluid_density_kg_m3 * pi * sphere_radius_m * sphere_radius_m));
  const double root = (-b + std::sqrt(b * b + 4.0 * a * c)) / (2.0 * a);
  return root * root;
}

// The fluid's angular momentum about the axis: sum of r m_f u_theta over the theta-faces.
double fluid_angular_momentum_kg_m2_s(const AnnulusFlow& flow) {
  const AnnulusGrid& g = flow.grid();
  double sum = 0.0;
  for (int f = 0; f < g.face_count(); ++f) {
    const FaceIndex x = g.face_index(f);
    if (x.kind == FaceKind::theta)
      sum += g.r_centre_m(x.i) * flow.face_mass_kg(f) * flow.velocity_m_s()[f];
  }
  return sum;
}

// The torque the walls exert on the fluid: the shaft's supply less what the fluid exerts on
// the outer wall and the ends.
double walls_torque_on_fluid_N_m(const AnnulusFlow& flow) {
  return flow.inner_wall_torque_N_m() - flow.outer_wall_torque_N_m() - flow.end_walls_torque_N_m();
}

struct Fall {
  double slip_m_s = 0.0;             // v - u_theta at the end
  double slip_earlier_m_s = 0.0;     // ... at three quarters of the run
  double speed_m_s = 0.0;            // the sphere's
  double fluid_at_sphere_m_s = 0.0;  // u_theta sampled there at the last coupling
  double cross_flow_m_s = 0.0;       // |(u_r, u_z)| there
  // Angular momenta and impulses about the axis (kg m^2/s).
  double sphere = 0.0;         // m r v
  double fluid = 0.0;          // from its velocity
  double driving = 0.0;        // r F t
  double walls = 0.0;          // the cylinders' and ends', by the trapezoid rule
  double drag = 0.0;           // the sphere's drag, all of it
  double pending_drag = 0.0;   // ... of the last interval
  double received = 0.0;       // what the fluid's drag terms gave it: implicit drag and sources
  double last_implicit = 0.0;  // ... the last interval's implicit drag
};

Fall fall(double grid_viscosity_Pa_s, double duration_s) {
  const AnnulusGrid grid = sphere_grid();
  AnnulusFlowSpec spec;
  spec.density_kg_m3 = fluid_density_kg_m3;
  spec.viscosity_Pa_s = grid_viscosity_Pa_s;
  spec.bottom = EndWall::free_slip;
  spec.top = EndWall::free_slip;
  AnnulusFlow flow(grid, spec);
  BeadField field(grid, kernel_width_m);
  const int faces = grid.face_count();
  const double mass_kg = sphere_mass_kg(), drive_N = driving_force_N(), r = orbit_radius_m;
  const double dt_s = coupling_interval_s / sphere_steps;
  const int couplings = static_cast<int>(std::lround(duration_s / coupling_interval_s));

  // The sphere on its circle: its angle and azimuthal speed, its last drag coefficient (at rest
  // to begin with), its drag impulse since the last coupling in its own e_r, e_theta, e_z.
  double angle_rad = start_angle_rad, v_m_s = 0.0;
  double beta_N_s_m = drag_coefficient_N_s_m(DragLaw::di_felice, fluid_density_kg_m3,
                                             viscosity_Pa_s, sphere_radius_m, 0.0, 1.0);
  double j_r = 0.0, j_theta = 0.0, j_z = 0.0;
  double u_r = 0.0, u_theta = 0.0, u_z = 0.0;  // the fluid at the sphere, last sampled
  std::vector<double> implicit_N_s(static_cast<std::size_t>(faces), 0.0);
  std::vector<double> correction_N_s(implicit_N_s.size());
  Fall out;
  double torque_N_m = walls_torque_on_fluid_N_m(flow);
  for (int c = 0; c < couplings; ++c) {
    // 1. The sphere onto the grid where it is now.
    const Vec3 e_r{std::cos(angle_rad), std::sin(angle_rad), 0.0};
    const Vec3 e_theta{-e_r.y, e_r.x, 0.0}, e_z{0.0, 0.0, 1.0};
    const std::array<Vec3, 1> position{to_cartesian({r, angle_rad, orbit_height_m})};
    const std::array<double, 1> radius{sphere_radius_m};
    const std::array<Vec3, 1> velocity{e_theta * v_m_s};
    field.build(position, radius, velocity);
    std::fill(correction_N_s.begin(), correction_N_s.end(), 0.0);
    if (c > 0) {
      const std::array<Vec3, 1> impulse{e_r * j_r + e_theta * j_theta + e_z * j_z};
      field.add_reaction_forces_N(impulse, correction_N_s);
    }
    for (std::size_t f = 0; f < correction_N_s.size(); ++f) correction_N_s[f] -= implicit_N_s[f];
    // The drag's rate and target per face, and the correction as a source, as the coupling
    // sets them.
    const std::array<double, 1> beta{beta_N_s_m};
    set_implicit_drag(field, position, velocity, beta, flow);
    set_exchange_source(correction_N_s, coupling_interval_s, flow);

    // 2. The fluid over the interval, in stable steps.
    const int substeps =
        std::max(1, static_cast<int>(std::ceil(coupling_interval_s / flow.stable_time_step_s())));
    const double h_s = coupling_interval_s / substeps;
    std::fill(implicit_N_s.begin(), implicit_N_s.end(), 0.0);
    for (int s = 0; s < substeps; ++s) {
      flow.step(h_s);
      const double after_N_m = walls_torque_on_fluid_N_m(flow);
      out.walls += 0.5 * h_s * (torque_N_m + after_N_m);
      torque_N_m = after_N_m;
      const std::vector<double>& drag = flow.drag_momentum_kg_m_s();
      for (int f = 0; f < faces; ++f) {
        const std::size_t q = static_cast<std::size_t>(f);
        implicit_N_s[q] += drag[q];
        const FaceIndex x = grid.face_index(f);
        if (x.kind != FaceKind::theta) continue;
        out.received +=
            grid.r_centre_m(x.i) * (drag[q] + flow.source_m_s2()[f] * flow.face_mass_kg(f) * h_s);
      }
    }

    // 3. The fluid at the sphere, for the interval's steps.
    std::array<Vec3, 1> fluid_m_s{};
    field.fluid_velocity_at_beads(flow.velocity_m_s(), fluid_m_s);
    u_r = dot(fluid_m_s[0], e_r);
    u_theta = dot(fluid_m_s[0], e_theta);
    u_z = dot(fluid_m_s[0], e_z);

    // 4. The sphere over the interval: its drag at the last sample, the coefficient renewed at
    // each step's slip.
    j_r = j_theta = j_z = 0.0;
    for (int n = 0; n < sphere_steps; ++n) {
      const double slip_theta = u_theta - v_m_s;
      const double speed = std::sqrt(u_r * u_r + slip_theta * slip_theta + u_z * u_z);
      beta_N_s_m = drag_coefficient_N_s_m(DragLaw::di_felice, fluid_density_kg_m3, viscosity_Pa_s,
                                          sphere_radius_m, speed, 1.0);
      const double f_theta = beta_N_s_m * slip_theta;
      j_r += beta_N_s_m * u_r * dt_s;
      j_theta += f_theta * dt_s;
      j_z += beta_N_s_m * u_z * dt_s;
      out.drag += r * f_theta * dt_s;
      v_m_s += dt_s * (drive_N + f_theta) / mass_kg;
      angle_rad += dt_s * v_m_s / r;
    }
    if (c + 1 == (3 * couplings) / 4) out.slip_earlier_m_s = v_m_s - u_theta;
  }
  out.slip_m_s = v_m_s - u_theta;
  out.speed_m_s = v_m_s;
  out.fluid_at_sphere_m_s = u_theta;
  out.cross_flow_m_s = std::hypot(u_r, u_z);
  out.sphere = mass_kg * r * v_m_s;
  out.fluid = fluid_angular_momentum_kg_m2_s(flow);
  out.driving = r * drive_N * couplings * sphere_steps * dt_s;
  out.pending_drag = r * j_theta;
  for (int f = 0; f < faces; ++f) {
    const FaceIndex x = grid.face_index(f);
    if (x.kind == FaceKind::theta) {
      out.last_implicit += grid.r_centre_m(x.i) * implicit_N_s[static_cast<std::size_t>(f)];
    }
  }
  return out;
}

TEST(FallingSphere, ItsSlipReachesDiFelicesTerminalSpeedAndTheFluidTakesItsDrag) {
  // 1 s: the sphere relaxes in 15 ms, and the fluid about it settles as the sphere moves a few
  // kernel widths on (a tenth of a second at 0.1 m/s); two thirds of a lap at most, so that it
  // does not come round to its own wake.
  const Fall run = fall(viscosity_Pa_s, 1.0);
  const double terminal_m_s = terminal_slip_m_s();
  const double balance =
      run.fluid + run.sphere - run.driving - run.walls - (run.last_implicit + run.pending_drag);
  const double exchange = run.received - run.last_implicit + (run.drag - run.pending_drag);
  std::printf(
      "[measured] falling sphere: slip %.6e m/s of Di Felice's %.6e (%+.2e; at 3/4 %+.2e), "
      "sphere %.4e m/s, fluid there %.4e m/s, across %.2e m/s; angular momentum: driving %.6e, "
      "sphere %.6e, fluid %.6e, walls %.6e, in flight %.3e, balance %.2e of the driving; "
      "exchange %.2e of the drag\n",
      run.slip_m_s, terminal_m_s, run.slip_m_s / terminal_m_s - 1.0,
      run.slip_earlier_m_s / terminal_m_s - 1.0, run.speed_m_s, run.fluid_at_sphere_m_s,
      run.cross_flow_m_s, run.driving, run.sphere, run.fluid, run.walls,
      run.last_implicit + run.pending_drag, balance / run.driving, exchange / run.drag);

  // (a) The terminal slip (Re 5.4), settled.
  EXPECT_NEAR(run.slip_m_s / terminal_m_s, 1.0, 0.01);
  EXPECT_NEAR(run.slip_m_s / run.slip_earlier_m_s, 1.0, 0.005);
  // The fluid is dragged along, not pushed back (a reaction of the wrong sign would), and
  // stays slower than the sphere.
  EXPECT_GT(run.fluid_at_sphere_m_s, 0.0);
  EXPECT_LT(run.fluid_at_sphere_m_s, run.speed_m_s);
  // (b) The exchange, exact: the fluid got minus the sphere's drag, the last interval's aside.
  EXPECT_LT(std::abs(exchange), 1e-9 * std::abs(run.drag));
  // The balance with the walls' impulse by the trapezoid rule: its error, not a leak (a lost
  // correction or implicit drag counted twice is of the order of the driving impulse).
  EXPECT_LT(std::abs(balance), 1e-3 * run.driving);
  EXPECT_LT(run.walls, 0.0);  // the cylinders brake the ring
}

TEST(FallingSphere, WithoutTheGridsViscosityFluidAndSphereKeepTheDrivingImpulse) {
  // The drag's viscosity stays (it is the closure's), the grid's goes: no wall takes any torque,
  // and the fluid's angular momentum measured from its velocity must be what the sphere lost.
  const Fall run = fall(0.0, 0.25);
  const double balance =
      run.fluid + run.sphere - run.driving - (run.last_implicit + run.pending_drag);
  std::printf(
      "[measured] inviscid grid: angular momentum driving %.6e, sphere %.6e, fluid %.6e, in "
      "flight %.3e, balance %.2e of the sphere's\n",
      run.driving, run.sphere, run.fluid, run.last_implicit + run.pending_drag,
      balance / run.sphere);
  EXPECT_GT(run.fluid, 0.5 * run.sphere);  // a real share of the impulse went into the fluid
  EXPECT_LT(std::abs(balance), 1e-9 * run.sphere);
  EXPECT_EQ(run.walls, 0.0);
}

}  // namespace
}  // namespace stirdem

// SPDX-License-Identifier: MIT
#pragma once

#include <memory>
#include <vector>

#include "stirdem/core/vec3.hpp"
#include "stirdem/fluid/annulus_grid.hpp"

namespace stirdem {

// The bottom and the top: no slip (a wall at rest) or free slip (no shear: the slurry's free
// surface, or a lid where the flow next to it is of no interest).
enum class EndWall { no_slip, free_slip };

struct AnnulusFlowSpec {
  double density_kg_m3 = 1000.0;
  double viscosity_Pa_s = 1e-3;
  EndWall bottom = EndWall::no_slip;
  EndWall top = EndWall::free_slip;
};

// Incompressible Navier-Stokes of a Newtonian fluid in the annulus of an AnnulusGrid, in the
// cylindrical components of the inertial (not rotating) frame (Batchelor, An Introduction to
// Fluid Dynamics, app. 2):
//   Du_r/Dt - u_theta^2/r   = -(1/rho) dp/dr          + (1/rho) (div 2 mu S)_r
//   Du_theta/Dt + u_r u_theta/r = -(1/(rho r)) dp/dtheta + (1/rho) (div 2 mu S)_theta
//   Du_z/Dt                 = -(1/rho) dp/dz          + (1/rho) (div 2 mu S)_z,
// the first the centrifugal, the second the Coriolis term; div 2 mu S = mu lap u for a
// divergence-free u, with the cylindrical terms -u_r/r^2 - (2/r^2) du_theta/dtheta and
// -u_theta/r^2 + (2/r^2) du_r/dtheta.
//
// The scheme:
// - Advection: second-order central, in flux form on each face's control volume, the
//   theta-component as angular momentum r u_theta, the centrifugal term matched to it: the
//   discrete advection keeps both the kinetic energy and the angular momentum about the axis
//   exactly (only the time integration's own error remains), so the torque goes from wall
//   to wall unaltered. Central because an upwind bias dissipates energy that on a grid this
//   coarse would be indistinguishable from the viscosity's; the slurry's beads damp the
//   grid-scale motion through the drag.
// - Viscosity: the discrete force is minus the gradient of half the discrete dissipation
//   Phi = sum 2 mu S:S dV (strain rates at cell centres and edges), so that the viscous
//   terms can only dissipate and viscous_dissipation_W() is exactly what they take. In r the
//   angular-momentum flux r^3 d(u_theta/r)/dr across each face is taken from the exact
//   one-dimensional profile between the nodes (Patankar, Numerical Heat Transfer and Fluid
//   Flow, ch. 4): exact for Couette flow, which a uniform grid of a few cells across a
//   thin shaft otherwise misses by far. Explicit, because the fluid's step is the DEM's
//   coupling interval or the advective limit, well under the viscous one for a water-like
//   slurry, and the test runs faster without a linear solve per step.
// - Time: Shu & Osher's three-stage SSP Runge-Kutta, each stage a projection step
//   (Chorin 1968; Kim & Moin 1985): predictor, then the pressure Poisson equation, then the
//   velocity correction. Three stages because two leave central advection unstable.
// - Pressure: the constant Laplacian assembled once and factored once with
//   Eigen::SimplicialLDLT, one cell's value pinned for the pure-Neumann problem (the mean of
//   the right-hand side taken out first). Measured on the 12 x 48 x 24 grid: a solve with the
//   factors is several times faster than a ConjugateGradient with IncompleteCholesky
//   warm-started from the last solution, which also stops at its tolerance rather than at
//   round-off; the factorisation costs about as much as a few dozen steps and is paid once.
// - Penalisation (Brinkman) on each face, implicit: u = (u* + dt k u_s) / (1 + dt k) in each
//   stage; a body acceleration per face, explicit. Both zero by default.
//
// Units: SI. Velocities are per face, in the grid's flat face numbering; wall faces stay zero.
class AnnulusFlow {
 public:
  AnnulusFlow(const AnnulusGrid& grid, const AnnulusFlowSpec& spec);
  ~AnnulusFlow();
  AnnulusFlow(const AnnulusFlow&) = delete;
  AnnulusFlow& operator=(const AnnulusFlow&) = delete;

  const AnnulusGrid& grid() const { return grid_; }
  const AnnulusFlowSpec& spec() const { return spec_; }

  // The shaft (the inner cylinder) turns at omega about +z; no slip: u_theta = omega r_inner.
  void set_inner_speed(double omega_rad_s) { inner_speed_rad_s_ = omega_rad_s; }
  double inner_speed_rad_s() const { return inner_speed_rad_s_; }

  // Advances by one step (no larger than stable_time_step_s()).
  void step(double time_step_s);
  // Makes the current velocity divergence-free (after the caller set it, e.g. a start).
  void project();
  double time_s() const { return time_s_; }

  // The largest stable step times `safety`: the advective CFL and the viscous limit of the
  // Runge-Kutta scheme, combined as 1 / (1/dt_adv + 1/dt_visc).
  double stable_time_step_s(double safety = 0.8) const;

  // Per face (flat numbering): the velocity component, m/s; the pressure per cell, Pa.
  const std::vector<double>& velocity_m_s() const { return velocity_m_s_; }
  std::vector<double>& velocity_m_s() { return velocity_m_s_; }
  const std::vector<double>& pressure_Pa() const { return pressure_Pa_; }
  // Per face: the penalisation coefficient k (>= 0) and its target velocity component, and
  // an explicit body acceleration; the caller fills them.
  std::vector<double>& penal_1_s() { return penal_1_s_; }
  const std::vector<double>& penal_1_s() const { return penal_1_s_; }
  std::vector<double>& penal_target_m_s() { return penal_target_m_s_; }
  const std::vector<double>& penal_target_m_s() const { return penal_target_m_s_; }
  std::vector<double>& source_m_s2() { return source_m_s2_; }
  const std::vector<double>& source_m_s2() const { return source_m_s2_; }

  // The viscous torques about +z: the one the shaft must supply (positive when a shaft
  // turning at a positive speed drives the fluid), and the ones the fluid exerts on the outer
  // wall and on the ends (positive when it drags them along a flow that turns that way).
  double inner_wall_torque_N_m() const;
  double outer_wall_torque_N_m() const;
  double end_walls_torque_N_m() const;
  double kinetic_energy_J() const;
  double viscous_dissipation_W() const;  // integral of 2 mu S:S, the walls' shear included
  double max_divergence_1_s() const;

  // The velocity at a point in Cartesian coordinates (the axis the z axis), in Cartesian
  // components: each staggered component interpolated trilinearly, the walls' values at the
  // walls; points outside the chamber are clamped into it.
  Vec3 velocity_at(const Vec3& x_m) const;
  // The mean of u_theta over theta at radius r and height z.
  double u_theta_at(double r_m, double z_m) const;

 private:
  struct PressureSolver;
  struct StrainRows;

  std::vector<double> acceleration(const std::vector<double>& u) const;
  void viscous_acceleration(const std::vector<double>& u, std::vector<double>& a) const;
  void advective_acceleration(const std::vector<double>& u, std::vector<double>& a) const;
  // u <- weight_old u_old + weight_new (u_stage + dt a, penalised), then projected.
  void stage(const std::vector<double>& u_old, double weight_old, const std::vector<double>& a,
             double dt, std::vector<double>& u_stage);
  void project(std::vector<double>& u, double dt_effective_s);
  std::vector<double> divergence_1_s(const std::vector<double>& u) const;
  double wall_torque(int tag) const;
  double component_at(FaceKind kind, double r_m, double theta_rad, double z_m) const;

  AnnulusGrid grid_;
  AnnulusFlowSpec spec_;
  double inner_speed_rad_s_ = 0.0;
  double time_s_ = 0.0;
  std::vector<double> velocity_m_s_;
  std::vector<double> pressure_Pa_;
  std::vector<double> penal_1_s_;
  std::vector<double> penal_target_m_s_;
  std::vector<double> source_m_s2_;
  std::vector<double> face_volume_m3_;
  std::vector<int> active_faces_;  // not on a wall
  std::unique_ptr<StrainRows> strains_;
  std::unique_ptr<PressureSolver> pressure_;
  double viscous_rate_bound_1_s_ = 0.0;  // Gershgorin bound on the viscous operator
};

}  // namespace stirdem

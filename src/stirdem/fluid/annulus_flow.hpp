// SPDX-License-Identifier: MIT
#pragma once

#include <memory>
#include <span>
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
  // The shaft's surface (the inner wall) from this height up; below it (a shaft that ends above
  // the floor) the inner boundary takes no shear (free slip, at rest), as the fluid on the axis
  // below the shaft's end would not.
  double shaft_from_z_m = 0.0;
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
// The beads' volume (unresolved CFD-DEM): the locally averaged equations of Anderson & Jackson
// (1967) in the form "model A" (Gidaspow 1994; set II of Zhou, Kuang, Chu & Yu 2010, J. Fluid
// Mech. 661, 482), for the fluid's interstitial velocity u at the fluid fraction eps:
//   d eps/dt + div(eps u) = 0,
//   rho (du/dt + u . grad u) = -grad p + div tau + f / eps,
// f the beads' reaction per unit volume (the caller's source, per unit fluid mass here), the
// pressure gradient's share on the beads (buoyancy, V grad p) theirs: model A because it
// holds for an accelerating, non-uniform flow such as a stirred bed, where model B (all of
// grad p on the fluid) does not (Zhou et al. 2010). The continuity enters the projection:
// div(eps_f grad phi) = div(eps_f u*) + d eps/dt, eps_f the mean of a face's cells; its
// operator changes with the voidage and is factored again (analysed once) when it is set.
// The viscous term is taken as div tau of the interstitial velocity (the eps grad tau terms of
// div(eps tau)/eps dropped, as in most unresolved codes). The mass on a face is rho eps_f V_f,
// in the kinetic energy and in the penalisation's momentum.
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

  // The fluid's volume fraction per cell (1: no beads), from `interval_s` after the last one set
  // (its rate of change enters the continuity; interval 0: taken as steady).
  void set_voidage(std::span<const double> cell_voidage, double interval_s);
  const std::vector<double>& cell_voidage() const { return cell_voidage_; }
  const std::vector<double>& face_voidage() const { return face_voidage_; }
  // The fluid's mass on a face's control volume, rho eps_f V_f.
  double face_mass_kg(int face) const {
    return spec_.density_kg_m3 * face_voidage_[face] * face_volume_m3_[face];
  }

  // Advances by one step (no larger than stable_time_step_s()).
  void step(double time_step_s);
  // The momentum the penalisation gave each face in the last step (along its component, kg m/s,
  // with the Runge-Kutta weights of the stages): the bodies' push on the fluid, minus their
  // reaction.
  const std::vector<double>& penal_momentum_kg_m_s() const { return penal_momentum_kg_m_s_; }
  // ... and the kinetic energy its implicit update gave the fluid in the last step (J, the same
  // weights; a push dp changing a face from w to v gives dp (v + w) / 2): the bodies' work
  // push . u_s less this is what the penalisation dissipated.
  double penal_kinetic_J() const { return penal_kinetic_J_; }
  // ... and the beads' drag gave (the same way).
  const std::vector<double>& drag_momentum_kg_m_s() const { return drag_momentum_kg_m_s_; }
  // The pressure's gradient per face (along its component, Pa/m; zero on the walls), as it
  // stands after the last step.
  std::vector<double> pressure_gradient_Pa_m() const;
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
  // Per face: a second implicit relaxation, the beads' drag (rate K = sum beta / (rho eps V),
  // towards the beads' mean velocity), kept apart from the bodies' penalisation so that each
  // one's momentum is known; applied in the same implicit update.
  std::vector<double>& drag_1_s() { return drag_1_s_; }
  std::vector<double>& drag_target_m_s() { return drag_target_m_s_; }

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
             double dt, double weight_in_step, std::vector<double>& u_stage);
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
  std::vector<double> cell_voidage_, face_voidage_, voidage_rate_1_s_;
  std::vector<double> penal_momentum_kg_m_s_, drag_momentum_kg_m_s_;
  std::vector<double> drag_1_s_, drag_target_m_s_;
  std::vector<int> active_faces_;  // not on a wall
  std::unique_ptr<StrainRows> strains_;
  std::unique_ptr<PressureSolver> pressure_;
  double viscous_rate_bound_1_s_ = 0.0;  // Gershgorin bound on the viscous operator
  double penal_kinetic_J_ = 0.0;
};

}  // namespace stirdem

// SPDX-License-Identifier: MIT
#pragma once

// Velocity Verlet for translation and rotation (spheres: scalar inertia): the half kick and
// drift that open a step, and the closing half kick fused with the next step's opening one.

#include <cstddef>

#include "stirdem/core/vec3.hpp"
#include "stirdem/dynamics/body_forces.hpp"

namespace stirdem {

// The half kick and drift that open a step, for one particle. Both the plain pass and the one
// fused into the last step's kick use it, so that they agree bit for bit.
struct Drifted {
  Vec3 velocity_m_s, angular_velocity_rad_s, position_m;
};
inline Drifted kick_and_drift(const Vec3& x, const Vec3& v, const Vec3& w, const Vec3& force,
                              const Vec3& torque, double inv_mass, double inv_inertia, double dt) {
  Drifted d;
  d.velocity_m_s = v + force * (0.5 * dt * inv_mass);
  d.angular_velocity_rad_s = w + torque * (0.5 * dt * inv_inertia);
  d.position_m = x + d.velocity_m_s * dt;
  return d;
}

// The arrays of the fused pass (restrict: nothing is reloaded for fear of the stores).
struct KickArrays {
  Vec3* __restrict velocity;
  Vec3* __restrict angular_velocity;
  const Vec3* __restrict position;
  const Vec3* __restrict force;
  const Vec3* __restrict torque;
  const double* __restrict mass;
  const double* __restrict inertia;
  const double* __restrict inv_mass;
  const double* __restrict inv_inertia;
  const Vec3* __restrict position_at_build;
  Vec3* __restrict next_position;
  Vec3* __restrict next_velocity;
  Vec3* __restrict next_angular_velocity;
  Vec3* __restrict last_force;
  Vec3* __restrict last_torque;
  const double* __restrict radius;  // (for the forces that depend on it: a fluid's)
};
struct KickSums {
  double translational_J = 0.0, rotational_J = 0.0, gravitational_J = 0.0;
  bool moved_far = false;
};

// The fused pass over particles [lo, hi) once their forces are final: the closing half kick
// with the new forces and the energies; then, with `drift_next`, the next step's half kick and
// drift (kick_and_drift) into the next_* arrays, the displacement test against half the skin,
// and gravity set into the arrays of the last forces (read no more: the contacts that read them
// are done). A coupling with forces of its own has a kick of its own (coupling/).
KickSums kick_particles(std::size_t lo, std::size_t hi, double dt, bool drift_next,
                        const Gravity& gravity, double half_skin2, const KickArrays& a);

}  // namespace stirdem

// SPDX-License-Identifier: MIT
#pragma once

// Velocity Verlet for translation and rotation (spheres: scalar inertia): the half kick and
// drift that open a step, and the closing half kick fused with the next step's opening one.

#include <cstddef>

#include "stirdem/core/vec3.hpp"
#include "stirdem/dynamics/body_forces.hpp"
#include "stirdem/dynamics/slurry_body.hpp"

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

// A particle as the squeeze films read it (its position, radius and velocity predicted at the
// force's time, v + F dt/2m), in one cache line: the films' pairs are several times a bead's
// contacts, and each reads its partner's three from one line instead of three arrays.
struct alignas(64) FilmPoint {
  Vec3 position_m;
  double radius_m = 0.0;
  Vec3 velocity_m_s;
};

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
  // With a slurry: the radii and each bead's drag coefficient.
  const double* __restrict radius = nullptr;
  double* __restrict drag_coefficient = nullptr;
  // With squeeze films: the particles as the next pass's films read them, made here from the
  // next step's drift and half kick; the angular velocities too for tangential films.
  FilmPoint* __restrict film_point = nullptr;
  Vec3* __restrict film_angular_velocity = nullptr;
};
struct KickSums {
  double translational_J = 0.0, rotational_J = 0.0, gravitational_J = 0.0;
  bool moved_far = false;
  FluidSums fluid;       // the slurry's, of this step's closing half kick
  FluidSums fluid_next;  // ... of the next step's opening one
};

// The fused pass over particles [lo, hi) once their forces are final: the closing half kick
// with the new forces and the energies; then, with `drift_next`, the next step's half kick and
// drift (kick_and_drift) into the next_* arrays, the displacement test against half the skin,
// and the body forces set into the arrays of the last forces (read no more: the contacts that
// read them are done). With `slurry`, the body forces are the slurry's (SlurryBody: `closing`
// the one that set the forces being closed, `next` the one for the next step's).
struct SlurryKick {
  const SlurryBody* closing;
  const SlurryBody* next;
};
KickSums kick_particles(std::size_t lo, std::size_t hi, double dt, bool drift_next,
                        const BodyForces& body, double half_skin2, KickArrays a,
                        const SlurryKick* slurry = nullptr);

}  // namespace stirdem

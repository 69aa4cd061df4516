// SPDX-License-Identifier: MIT
#include "stirdem/dynamics/velocity_verlet.hpp"

namespace stirdem {

namespace {

KickSums dry_kick(std::size_t lo, std::size_t hi, double dt, bool drift_next, const Gravity& body,
                  double half_skin2, KickArrays a) {
  Vec3* __restrict velocity = a.velocity;
  Vec3* __restrict angular_velocity = a.angular_velocity;
  const Vec3* __restrict position = a.position;
  const Vec3* __restrict force = a.force;
  const Vec3* __restrict torque = a.torque;
  const double* __restrict mass = a.mass;
  const double* __restrict inertia = a.inertia;
  const double* __restrict inv_mass = a.inv_mass;
  const double* __restrict inv_inertia = a.inv_inertia;
  const Vec3* __restrict position_at_build = a.position_at_build;
  Vec3* __restrict next_position = a.next_position;
  Vec3* __restrict next_velocity = a.next_velocity;
  Vec3* __restrict next_angular_velocity = a.next_angular_velocity;
  Vec3* __restrict last_force = a.last_force;
  Vec3* __restrict last_torque = a.last_torque;
  const Gravity gravity = body;
  const double half_dt = 0.5 * dt;
  double translational = 0.0, rotational = 0.0, gravitational = 0.0;
  bool far = false;
  for (std::size_t i = lo; i < hi; ++i) {
    const Vec3 v = velocity[i] + force[i] * (half_dt * inv_mass[i]);
    const Vec3 w = angular_velocity[i] + torque[i] * (half_dt * inv_inertia[i]);
    velocity[i] = v;
    angular_velocity[i] = w;
    translational += 0.5 * mass[i] * norm2(v);
    rotational += 0.5 * inertia[i] * norm2(w);
    gravitational += gravity.potential_J(mass[i], position[i]);
    if (drift_next) {
      const Drifted d =
          kick_and_drift(position[i], v, w, force[i], torque[i], inv_mass[i], inv_inertia[i], dt);
      next_velocity[i] = d.velocity_m_s;
      next_angular_velocity[i] = d.angular_velocity_rad_s;
      next_position[i] = d.position_m;
      far = far || norm2(d.position_m - position_at_build[i]) > half_skin2;
      last_force[i] = gravity.force_N(mass[i]);
      last_torque[i] = Vec3{};
    }
  }
  return {translational, rotational, gravitational, far};
}

}  // namespace

KickSums kick_particles(std::size_t lo, std::size_t hi, double dt, bool drift_next,
                        const Gravity& gravity, double half_skin2, const KickArrays& a) {
  return dry_kick(lo, hi, dt, drift_next, gravity, half_skin2, a);
}

}  // namespace stirdem

// SPDX-License-Identifier: MIT
#pragma once

// The forces that act on every particle apart from its contacts, in a dry run: gravity, applied
// where the integrator sets a particle's forces before its contacts add theirs. A slurry's
// (buoyancy, drag, rotational drag) take its place in a wet run: slurry_body.hpp.

#include "stirdem/core/vec3.hpp"

namespace stirdem {

struct Gravity {
  Vec3 acceleration_m_s2{0.0, 0.0, -9.81};

  Vec3 force_N(double mass_kg) const { return acceleration_m_s2 * mass_kg; }
  // Its potential energy, -m g . x (zero at the origin).
  double potential_J(double mass_kg, const Vec3& position_m) const {
    return -(mass_kg * dot(acceleration_m_s2, position_m));
  }
};

struct BodyForces {
  Gravity gravity;

  // The force and torque on a particle before its contacts (N, N m).
  void set(double mass_kg, Vec3& force_N, Vec3& torque_N_m) const {
    force_N = gravity.force_N(mass_kg);
    torque_N_m = Vec3{};
  }
};

}  // namespace stirdem

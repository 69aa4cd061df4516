// SPDX-License-Identifier: MIT
#pragma once

// Gravity, the dry run's body force (coupling/gravity_only.hpp sets it into each particle's
// forces before its contacts add theirs). A slurry's forces (buoyancy, drag, rotational drag)
// take its place in a wet run: slurry_body.hpp, coupling/assumed_slurry.hpp.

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

}  // namespace stirdem

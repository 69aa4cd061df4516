// SPDX-License-Identifier: MIT
#pragma once

// What the particles meet and how the engine steps: plain values, made by the case readers (and
// the pin-mill builder) and handed to the engine.

#include <vector>

#include "stirdem/contact/contact_model.hpp"
#include "stirdem/core/vec3.hpp"
#include "stirdem/dynamics/slurry.hpp"
#include "stirdem/geometry/shape.hpp"
#include "stirdem/particles/material.hpp"

namespace stirdem {

struct SimulationSettings {
  double time_step_s = 0.0;
  Vec3 gravity_m_s2{0.0, 0.0, -9.81};
  double neighbor_skin_m = 0.0;  // Verlet skin; rebuild when a particle moved half of it
  int threads = 1;
  SlurrySettings slurry;  // dry unless present
};

// The load on a shape group at the current step: the torque about its axis that drives it
// against the particles (N m), and the power it puts in (W).
struct GroupLoad {
  double torque_N_m = 0.0;
  double power_W = 0.0;
};

// Everything the contacts and walls are made of; fixed for a run. Each shape is a surface with
// a name, counted on its own in the ledger (power and dissipation per surface).
struct SceneSetup {
  std::vector<Material> materials;
  ContactTable contacts;
  std::vector<ShapeGroup> groups;
  std::vector<Shape> shapes;
};

}  // namespace stirdem

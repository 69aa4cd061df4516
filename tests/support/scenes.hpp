// SPDX-License-Identifier: MIT
#pragma once

// Small builders for test scenes: materials of the Chung & Ooi (2011) benchmarks and a
// simulation with one contact spec for every pair.

#include <vector>

#include "stirdem/contact/contact_model.hpp"
#include "stirdem/dynamics/slurry.hpp"
#include "stirdem/dynamics/time_step.hpp"
#include "stirdem/engine/simulation.hpp"

namespace stirdem::test {

inline Material material(const char* name, double rho, double e_mod, double nu) {
  Material m;
  m.name = name;
  m.density_kg_m3 = rho;
  m.youngs_modulus_Pa = e_mod;
  m.poisson_ratio = nu;
  return m;
}

// A wall material stiff enough to be rigid (Kratos uses 1e20 Pa for the Chung-Ooi walls).
inline Material rigid_wall() {
  return material("rigid", 7800.0, 1e20, 0.3);
}

inline SceneSetup setup_with(std::vector<Material> materials, const ContactSpec& spec,
                             std::vector<ShapeGroup> groups = {}, std::vector<Shape> shapes = {}) {
  SceneSetup s;
  s.contacts = build_contact_table(materials, spec);
  s.materials = std::move(materials);
  s.groups = std::move(groups);
  s.shapes = std::move(shapes);
  return s;
}

inline Shape plane_shape(Vec3 point, Vec3 normal, int material, int group = -1) {
  return Shape{"plane", Plane{point, normalized(normal)}, material, group};
}

inline SimulationSettings settings(double dt, Vec3 gravity = {}, double skin = 1e-3,
                                   int threads = 1) {
  SimulationSettings s;
  s.time_step_s = dt;
  s.gravity_m_s2 = gravity;
  s.neighbor_skin_m = skin;
  s.threads = threads;
  return s;
}

// Runs until the first contact event ends (or max_steps pass); returns the events seen.
inline std::vector<ContactEvent> run_until_event(Simulation& sim, long max_steps) {
  std::vector<ContactEvent> events;
  for (long k = 0; k < max_steps && events.empty(); ++k) {
    sim.step();
    for (const ContactEvent& e : sim.step_events()) events.push_back(e);
  }
  return events;
}

}  // namespace stirdem::test

#include <random>

namespace stirdem::test {

// Six inward-facing planes bounding [0, size]^3.
inline std::vector<Shape> box_walls(double size, int material, int group = -1) {
  return {plane_shape({0, 0, 0}, {0, 0, 1}, material, group),
          plane_shape({0, 0, size}, {0, 0, -1}, material, group),
          plane_shape({0, 0, 0}, {1, 0, 0}, material, group),
          plane_shape({size, 0, 0}, {-1, 0, 0}, material, group),
          plane_shape({0, 0, 0}, {0, 1, 0}, material, group),
          plane_shape({0, size, 0}, {0, -1, 0}, material, group)};
}

// Up to `count` non-overlapping spheres with radii in [r_min, r_max] placed at random in the
// box [lo, hi], with random velocities of magnitude up to `speed`.
inline std::vector<ParticleInit> random_gas(int count, double r_min, double r_max, Vec3 lo, Vec3 hi,
                                            double speed, unsigned seed, int material = 0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<ParticleInit> out;
  for (int tries = 0; static_cast<int>(out.size()) < count && tries < 200 * count; ++tries) {
    const double r = r_min + (r_max - r_min) * u(rng);
    const Vec3 x{lo.x + r + (hi.x - lo.x - 2 * r) * u(rng),
                 lo.y + r + (hi.y - lo.y - 2 * r) * u(rng),
                 lo.z + r + (hi.z - lo.z - 2 * r) * u(rng)};
    bool free = true;
    for (const ParticleInit& o : out)
      if (norm(o.position_m - x) < o.radius_m + r) {
        free = false;
        break;
      }
    if (!free) continue;
    const Vec3 v{speed * (2 * u(rng) - 1), speed * (2 * u(rng) - 1), speed * (2 * u(rng) - 1)};
    out.push_back({x, v, {}, r, material});
  }
  return out;
}

// A 45 mm box of `count` beads (1-1.5 mm) stirred by a paddle turning at 30 rad/s about the
// vertical axis, under gravity: the engine's many-contact test scene.
// A slurry's flow of the kind about the axis through the point, following group 0.
inline FluidFlow flow_about(FluidFlow::Kind kind, double speed_fraction, Vec3 axis_point_m,
                            Vec3 axis) {
  FluidFlow f;
  f.kind = kind;
  f.group = 0;
  f.speed_fraction = speed_fraction;
  f.axis_point_m = axis_point_m;
  f.axis = axis;
  return f;
}

inline Simulation stirred_box(int count, const ContactSpec& spec, int threads) {
  const Material bead = material("bead", 4000, 5e8, 0.25);
  const double size = 0.045;
  std::vector<Shape> shapes = box_walls(size, 1);
  shapes.push_back(
      Shape{"blade", Capsule{{0.0075, size / 2, 0.005}, {0.0375, size / 2, 0.005}, 0.002}, 1, 0});
  Simulation sim(
      setup_with({bead, bead}, spec,
                 {ShapeGroup{"paddle", {size / 2, size / 2, 0}, {0, 0, 1}, 30.0}}, shapes),
      settings(1e-5, {0, 0, -9.81}, 5e-4, threads));
  for (const ParticleInit& p :
       random_gas(count, 0.001, 0.0015, {0, 0, 0}, {size, size, size}, 0.5, 5))
    sim.add_particle(p);
  return sim;
}

}  // namespace stirdem::test

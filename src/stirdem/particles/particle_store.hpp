// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "stirdem/core/byte_stream.hpp"
#include "stirdem/core/vec3.hpp"

namespace stirdem {

// Everything needed to create one sphere.
struct ParticleInit {
  Vec3 position_m;
  Vec3 velocity_m_s;
  Vec3 angular_velocity_rad_s;
  double radius_m = 0.0;
  int material = 0;
};

// The one owner of the particles, as a structure of arrays. Indices change when the store is
// re-sorted (by neighbour cell); `id` is stable for the life of a particle.
class ParticleStore {
 public:
  std::size_t size() const { return id.size(); }

  // Adds a solid sphere of the given density; returns its stable id.
  std::uint32_t add(const ParticleInit& init, double density_kg_m3);

  // Takes out the particle at index i (the ones after it move down by one; ids stay).
  void remove(std::size_t i);
  // Applies a permutation: new index k holds what was at order[k].
  void permute(std::span<const std::uint32_t> order);
  // Every array, in this order, and the next id (a checkpoint).
  void save(ByteWriter& out) const;
  void load(ByteReader& in);

  std::vector<Vec3> position_m;
  std::vector<Vec3> velocity_m_s;
  std::vector<Vec3> angular_velocity_rad_s;
  std::vector<Vec3> force_N;
  std::vector<Vec3> torque_N_m;
  std::vector<double> radius_m;
  std::vector<double> mass_kg;
  std::vector<double> inv_mass_1_kg;
  std::vector<double> inertia_kg_m2;  // moment of inertia about any axis through the centre
  std::vector<double> inv_inertia_1_kg_m2;
  std::vector<std::int32_t> material;
  std::vector<std::uint32_t> id;

 private:
  std::uint32_t next_id_ = 0;
};

}  // namespace stirdem

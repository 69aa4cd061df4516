// SPDX-License-Identifier: MIT
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "stirdem/core/vec3.hpp"

namespace stirdem {

// Triangles over a list of points: a shape drawn (surface_mesh.hpp), a mesh read from a file.
struct SurfaceMesh {
  std::vector<Vec3> points_m;
  // Counter-clockwise seen from the side the particles live on.
  std::vector<std::array<std::uint32_t, 3>> triangles;

  double area_m2() const;
  // Adds another mesh's points and triangles (a group's shapes drawn as one).
  void append(const SurfaceMesh& more);
  // Adds the triangle a b c, turned so that its normal points along `out`.
  void add_facing(std::uint32_t a, std::uint32_t b, std::uint32_t c, const Vec3& out);
};

}  // namespace stirdem

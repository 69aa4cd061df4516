// SPDX-License-Identifier: MIT
#pragma once

// Triangle meshes for tests.

#include <cstdint>

#include "stirdem/geometry/triangles.hpp"

namespace stirdem::test {

// The box [lo, hi] in twelve triangles, facing out.
inline SurfaceMesh box_mesh(const Vec3& lo, const Vec3& hi) {
  SurfaceMesh m;
  for (int k = 0; k < 8; ++k)
    m.points_m.push_back({(k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z});
  const std::uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                     {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

}  // namespace stirdem::test

// SPDX-License-Identifier: MIT
#pragma once

// The shapes as triangles, to be looked at (ParaView frames, `stirdem geometry`) or to be
// written as a mesh file (the contacts read a mesh only as a ContactMesh). The unbounded shapes
// (planes, shells) are cut to a view box and, a plane, to the inside of every chamber shell (as
// polygons of the same segments), so that a mill's floor is the chamber's disc and its wall the
// chamber's height.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "stirdem/core/vec3.hpp"
#include "stirdem/geometry/shape.hpp"
#include "stirdem/geometry/triangles.hpp"

namespace stirdem {

struct ViewBox {
  Vec3 lo_m;
  Vec3 hi_m;
};

struct Tessellation {
  ViewBox box;
  std::vector<CylinderShell> shells;  // a plane is cut to the inside of each
  int segments = 48;                  // around every circle
};

// The shape's surface in its group's frame at angle zero.
SurfaceMesh tessellate(const ShapeGeometry& shape, const Tessellation& t);
// The mesh turned with its group through the angle (rad).
SurfaceMesh turned(SurfaceMesh mesh, const ShapeGroup& group, double angle_rad);

}  // namespace stirdem

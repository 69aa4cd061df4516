// SPDX-License-Identifier: MIT
#pragma once

// Triangle meshes from files: STL (ASCII and binary) and the other formats Assimp reads (OBJ,
// PLY, ...), read through Assimp; and placed into a case: units, rotation, translation.

#include <string>

#include "stirdem/core/vec3.hpp"
#include "stirdem/geometry/triangles.hpp"

namespace stirdem {

// The file's triangles in its own units, every mesh of it joined, identical vertices shared.
// A file that cannot be read, a binary STL whose size disagrees with its triangle count, or
// triangles unusable for contacts (not finite, no area): InputError naming the file and what
// is wrong, in one line.
SurfaceMesh read_mesh_file(const std::string& path);

// A file's mesh into the case's frame: scaled (to metres), turned about x, then y, then z
// through the angles, then moved.
struct MeshPlacement {
  double scale = 1.0;
  Vec3 rotation_deg;
  Vec3 translation_m;
};
SurfaceMesh placed(SurfaceMesh mesh, const MeshPlacement& how);

// Metres per unit of a length unit's name ("m", "mm", "cm", "in"), or 0 for another name.
double metres_per_unit(const std::string& unit);

}  // namespace stirdem

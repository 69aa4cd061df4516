// SPDX-License-Identifier: MIT
#pragma once

// Stirrer parts too intricate for the analytic shapes, generated as closed triangle meshes with
// their normals out (toward the beads), in the mill's frame: the axis along z. Each is built on
// one polar grid whose faces share their vertices, so that it is watertight by construction.

#include "stirdem/geometry/triangles.hpp"

namespace stirdem {

// A flat disc on the axis, from inner_radius_m (inside the shaft it sits on) to outer_radius_m,
// thickness_m thick about the plane z = centre_z_m, with `holes` openings through it evenly
// around: each an annular sector (the kidney slots of IsaMill-like discs) from hole_inner to
// hole_outer radius, hole_angle_rad wide, the first centred at phase_rad from +x.
struct DiscPart {
  double inner_radius_m = 0.0;
  double outer_radius_m = 0.0;
  double thickness_m = 0.0;
  double centre_z_m = 0.0;
  int holes = 0;
  double hole_inner_radius_m = 0.0;
  double hole_outer_radius_m = 0.0;
  double hole_angle_rad = 0.0;
  double phase_rad = 0.0;
};
// `segments` around the whole circle (at least 3 in each hole and between holes).
SurfaceMesh disc_mesh(const DiscPart& disc, int segments);

// A screw's flight: a helical blade from inner_radius_m (inside the shaft) to outer_radius_m,
// thickness_m thick along the axis, its mid-surface starting at z = start_z_m at angle 0 and
// descending pitch_m (> 0) per turn for `turns` turns. hand +1: a right-handed helix (rising,
// it winds counterclockwise seen from above); -1 left-handed.
struct FlightPart {
  double inner_radius_m = 0.0;
  double outer_radius_m = 0.0;
  double thickness_m = 0.0;
  double start_z_m = 0.0;
  double pitch_m = 0.0;
  double turns = 0.0;
  int hand = 1;
};
// `segments` per turn, 4 across the blade.
SurfaceMesh flight_mesh(const FlightPart& flight, int segments);

}  // namespace stirdem

// SPDX-License-Identifier: MIT
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "stirdem/geometry/shape.hpp"
#include "stirdem/geometry/surface_mesh.hpp"

namespace stirdem {

// A batch, vertical, pin-stirred mill (the lab mill of docs/lab-mill.md): a flat-floored
// cylinder on the z axis, floor at z = 0, an optional flat lid at the top, a shaft hanging
// from the top on the axis, and pins through the shaft, each turned by the phase angle from
// the one above. SI units.
struct PinMill {
  double chamber_diameter_m = 0.0;
  double chamber_height_m = 0.0;
  bool lid = true;
  double shaft_diameter_m = 0.0;
  double shaft_length_m = 0.0;  // from the top down
  int pin_count = 0;
  double pin_diameter_m = 0.0;
  double pin_length_m = 0.0;  // through the axis: the tips sweep half of it
  double first_pin_from_top_m = 0.0;
  double pin_spacing_m = 0.0;
  double pin_phase_rad = 0.0;
  double speed_rpm = 0.0;
  int direction = 1;  // +1 counterclockwise seen from above (about +z), -1 clockwise
  int wall_material = 0;
  int stirrer_material = 0;
  // A stirrer drawn as a mesh instead of the shaft and pins (then pin_count is 0, shaft_* are
  // 0, and pin_length_m is twice the mesh's reach from the axis, so that the tip speed is its).
  std::optional<MeshShape> stirrer_mesh;
  // Counter-pins: rows of flat-ended pins fixed in the wall, each reaching in radially by
  // counter_pin_length_m, evenly around, the first of each row at the phase angle from +x.
  int counter_pin_rows = 0;
  int counter_pins_per_row = 0;
  double counter_pin_diameter_m = 0.0;
  double counter_pin_length_m = 0.0;
  double counter_pin_first_from_top_m = 0.0;
  double counter_pin_spacing_m = 0.0;
  double counter_pin_phase_rad = 0.0;

  double angular_speed_rad_s() const;
  double tip_radius_m() const { return 0.5 * pin_length_m; }
  double tip_speed_m_s() const;
  double pin_depth_m(int k) const { return first_pin_from_top_m + k * pin_spacing_m; }
  double chamber_volume_m3() const;
  // Volume the shaft and pins take up inside the chamber (overlaps at the shaft ignored).
  double stirrer_volume_m3() const;
  double counter_pin_volume_m3() const;
  // What the beads may fill: the chamber less the stirrer and the counter-pins.
  double free_volume_m3() const {
    return chamber_volume_m3() - stirrer_volume_m3() - counter_pin_volume_m3();
  }
  double counter_pin_depth_m(int row) const {
    return counter_pin_first_from_top_m + row * counter_pin_spacing_m;
  }
};

// The first geometric problem found, in words ("pin 4 reaches below the floor ..."), or
// empty when the mill can be built.
std::string pin_mill_problem(const PinMill& mill);

// Shapes: chamber wall, floor, lid, counter-pins (static) and shaft + pins, or the mesh
// (group 0, the stirrer).
struct MillGeometry {
  std::vector<ShapeGroup> groups;
  std::vector<Shape> shapes;
  int stirrer_group = 0;
};
MillGeometry build_pin_mill(const PinMill& mill);
// How the mill's surfaces are drawn: cut to the chamber (the floor and lid as its disc).
Tessellation pin_mill_tessellation(const PinMill& mill);

}  // namespace stirdem

// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "stirdem/geometry/shape.hpp"
#include "stirdem/geometry/surface_mesh.hpp"

namespace stirdem {

// The stirrer's kind: pins through a shaft, discs on a shaft (flat, or with slots through them),
// a screw (a helical flight on a shaft), or a mesh drawn in CAD.
enum class StirrerKind : std::uint8_t { pins, discs, screw, mesh };

// A batch stirred mill (the lab mill of docs/lab-mill.md), described in its own frame: a
// flat-ended cylinder on the z axis, floor at z = 0, an optional flat lid at the top (z =
// chamber_height_m), a shaft on the axis from the top down, and the stirrer's parts on it.
// Vertical, that frame is the world's; horizontal, the chamber is turned so that its axis lies
// along the world's x, the floor (the closed end) at x = 0 and the top (the drive end) at
// x = chamber_height_m, gravity still along -z. SI units.
struct StirredMill {
  double chamber_diameter_m = 0.0;
  double chamber_height_m = 0.0;  // along the axis: a horizontal chamber's length
  bool lid = true;
  bool horizontal = false;
  StirrerKind stirrer = StirrerKind::pins;
  double shaft_diameter_m = 0.0;
  double shaft_length_m = 0.0;  // from the top down
  // Pins: each through the shaft, turned by the phase angle from the one above.
  int pin_count = 0;
  double pin_diameter_m = 0.0;
  double pin_length_m = 0.0;  // through the axis: the tips sweep half of it
  double first_pin_from_top_m = 0.0;
  double pin_spacing_m = 0.0;
  double pin_phase_rad = 0.0;
  // Discs: each centred on its depth below the top, with `disc_holes` slots through it (annular
  // sectors between the hole diameters, hole_angle_rad wide), each disc's turned by
  // hole_phase_rad from the one above's.
  int disc_count = 0;
  double disc_diameter_m = 0.0;
  double disc_thickness_m = 0.0;
  double first_disc_from_top_m = 0.0;
  double disc_spacing_m = 0.0;
  int disc_holes = 0;
  double hole_inner_diameter_m = 0.0;
  double hole_outer_diameter_m = 0.0;
  double hole_angle_rad = 0.0;
  double hole_phase_rad = 0.0;
  // Screw: a flight from first_flight_from_top_m down, flight_turns turns of flight_pitch_m;
  // flight_hand +1 right-handed, -1 left-handed.
  double flight_diameter_m = 0.0;
  double flight_pitch_m = 0.0;
  double flight_turns = 0.0;
  double flight_thickness_m = 0.0;
  double first_flight_from_top_m = 0.0;
  int flight_hand = 1;
  // Segments around a circle of a generated mesh (a slotted disc, a screw's turn).
  int segments = 64;
  // A stirrer drawn as a mesh, in the mill's frame (no shaft: the mesh is the whole stirrer).
  std::optional<MeshShape> stirrer_mesh;
  double speed_rpm = 0.0;
  int direction = 1;  // +1 counterclockwise seen from the top (about the axis), -1 clockwise
  int wall_material = 0;
  int stirrer_material = 0;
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
  // How far the stirrer reaches from the axis: the radius its tips sweep.
  double tip_radius_m() const;
  double tip_speed_m_s() const;
  // The stirrer's finest part across (a pin's diameter, a disc's thickness), for the wear
  // maps' cells; a mesh's, a fortieth of the chamber.
  double feature_m() const;
  double pin_depth_m(int k) const { return first_pin_from_top_m + k * pin_spacing_m; }
  double disc_depth_m(int k) const { return first_disc_from_top_m + k * disc_spacing_m; }
  double chamber_volume_m3() const;
  // Volume the stirrer takes up inside the chamber (overlaps at the shaft ignored).
  double stirrer_volume_m3() const;
  double counter_pin_volume_m3() const;
  // What the beads may fill: the chamber less the stirrer and the counter-pins.
  double free_volume_m3() const {
    return chamber_volume_m3() - stirrer_volume_m3() - counter_pin_volume_m3();
  }
  double counter_pin_depth_m(int row) const {
    return counter_pin_first_from_top_m + row * counter_pin_spacing_m;
  }
  // The radius the stirrer sweeps between two depths below the top (its shaft's where only the
  // shaft passes there).
  double sweep_radius_between_m(double upper_depth_m, double lower_depth_m) const;

  // The chamber's axis in the world, and a point of the mill's frame in the world and back.
  Vec3 axis() const { return horizontal ? Vec3{1, 0, 0} : Vec3{0, 0, 1}; }
  Vec3 to_world(const Vec3& mill_m) const {
    return horizontal ? Vec3{mill_m.z, mill_m.y, -mill_m.x} : mill_m;
  }
  Vec3 to_mill(const Vec3& world_m) const {
    return horizontal ? Vec3{-world_m.z, world_m.y, world_m.x} : world_m;
  }
  // The box the chamber fills in the world.
  ViewBox chamber_box() const;
};

// The most triangles a mill's generated parts (slotted discs, a flight) may hold (about 200
// MB of contact mesh): a case asking for more is refused before they are made.
inline constexpr double kMostGeneratedTriangles = 1e6;

// The first geometric problem found, in words ("pin 4 reaches below the floor ..."), or
// empty when the mill can be built.
std::string stirred_mill_problem(const StirredMill& mill);

// Shapes in the world: chamber wall, floor, lid, counter-pins (static) and the stirrer's shaft
// and parts, or its mesh (group 0, the stirrer).
struct MillGeometry {
  std::vector<ShapeGroup> groups;
  std::vector<Shape> shapes;
  int stirrer_group = 0;
};
MillGeometry build_stirred_mill(const StirredMill& mill);
// How the mill's surfaces are drawn: cut to the chamber (the floor and lid as its disc).
Tessellation stirred_mill_tessellation(const StirredMill& mill);

}  // namespace stirdem

// SPDX-License-Identifier: MIT
#include "stirdem/geometry/pin_mill.hpp"

#include <fmt/format.h>

#include <cmath>

#include "stirdem/core/constants.hpp"

namespace stirdem {

double PinMill::angular_speed_rad_s() const {
  return direction * rpm_to_rad_s(speed_rpm);
}

double PinMill::tip_speed_m_s() const {
  return rpm_to_rad_s(speed_rpm) * tip_radius_m();
}

double PinMill::chamber_volume_m3() const {
  return pi * 0.25 * chamber_diameter_m * chamber_diameter_m * chamber_height_m;
}

double PinMill::stirrer_volume_m3() const {
  if (stirrer_mesh) return std::max(0.0, stirrer_mesh->mesh->signed_volume_m3());
  const double shaft = pi * 0.25 * shaft_diameter_m * shaft_diameter_m * shaft_length_m;
  const double pin_outside_shaft =
      pi * 0.25 * pin_diameter_m * pin_diameter_m * std::max(0.0, pin_length_m - shaft_diameter_m);
  return shaft + pin_count * pin_outside_shaft;
}

double PinMill::counter_pin_volume_m3() const {
  return counter_pin_rows * counter_pins_per_row * pi * 0.25 * counter_pin_diameter_m *
         counter_pin_diameter_m * counter_pin_length_m;
}

namespace {

// The first problem of the counter-pins: out of the chamber, or in the way of the stirrer
// (where a row's height meets a stirrer pin's, it must end outside the pins' sweep; anywhere,
// outside the shaft and a mesh stirrer's reach).
std::string counter_pin_problem(const PinMill& m) {
  const double chamber_radius = 0.5 * m.chamber_diameter_m;
  const double inner = chamber_radius - m.counter_pin_length_m;
  if (m.counter_pin_rows > 1 && m.counter_pin_spacing_m < m.counter_pin_diameter_m)
    return fmt::format(
        "the counter-pin rows hit each other: {:g} m between rows is less than "
        "the counter-pin diameter {:g} m",
        m.counter_pin_spacing_m, m.counter_pin_diameter_m);
  if (m.counter_pins_per_row > 1 &&
      2.0 * inner * std::sin(pi / m.counter_pins_per_row) < m.counter_pin_diameter_m)
    return fmt::format("the {} counter-pins of a row hit each other at their inner ends",
                       m.counter_pins_per_row);
  if (inner <= 0.5 * m.shaft_diameter_m)
    return fmt::format("the counter-pins ({:g} m long) reach the shaft", m.counter_pin_length_m);
  const double sweep = std::hypot(m.tip_radius_m(), 0.5 * m.pin_diameter_m);
  for (int row = 0; row < m.counter_pin_rows; ++row) {
    const double depth = m.counter_pin_depth_m(row);
    const double half = 0.5 * m.counter_pin_diameter_m;
    if (depth - half < 0.0 || depth + half > m.chamber_height_m)
      return fmt::format(
          "counter-pin row {} (axis {:g} m below the top) is not within the "
          "chamber's height",
          row + 1, depth);
    if (m.stirrer_mesh && inner <= m.tip_radius_m())
      return fmt::format(
          "counter-pin row {} reaches into the mesh stirrer's sweep ({:.4g} m "
          "from the axis; it ends {:.4g} m from it)",
          row + 1, m.tip_radius_m(), inner);
    for (int k = 0; k < m.pin_count; ++k)
      if (std::abs(m.pin_depth_m(k) - depth) < half + 0.5 * m.pin_diameter_m && inner <= sweep)
        return fmt::format(
            "counter-pin row {} hits stirrer pin {}: at the same height, it "
            "ends {:.4g} m from the axis, inside the pins' sweep of {:.4g} m",
            row + 1, k + 1, inner, sweep);
  }
  return {};
}

}  // namespace

std::string pin_mill_problem(const PinMill& m) {
  if (m.counter_pin_rows > 0)
    if (std::string problem = counter_pin_problem(m); !problem.empty()) return problem;
  const double chamber_radius = 0.5 * m.chamber_diameter_m;
  if (m.stirrer_mesh) {
    const ContactMesh& mesh = *m.stirrer_mesh->mesh;
    if (m.tip_radius_m() >= chamber_radius)
      return fmt::format(
          "the mesh stirrer hits the chamber wall: it reaches {:.4g} m from the "
          "axis, the chamber's radius is {:.4g} m",
          m.tip_radius_m(), chamber_radius);
    const double tol = 1e-6 * m.chamber_height_m;  // (an STL's coordinates are floats)
    if (mesh.lo_m().z < -tol || mesh.hi_m().z > m.chamber_height_m + tol)
      return fmt::format(
          "the mesh stirrer spans z = {:.4g} to {:.4g} m, outside the chamber's "
          "0 to {:.4g} m",
          mesh.lo_m().z, mesh.hi_m().z, m.chamber_height_m);
    if (!mesh.topology().closed() || mesh.topology().flipped_edges > 0)
      return fmt::format(
          "the mesh stirrer is not a closed surface ({} open edges, {} edges of "
          "three or more triangles, {} edges whose triangles face opposite ways)",
          mesh.topology().boundary_edges, mesh.topology().non_manifold_edges,
          mesh.topology().flipped_edges);
    if (!(mesh.signed_volume_m3() > 0.0))
      return "the mesh stirrer's normals point into it (expected out, toward the beads): flip "
             "its triangles";
    return {};
  }
  if (m.shaft_length_m > m.chamber_height_m)
    return fmt::format("the shaft ({:g} m) is longer than the chamber is high ({:g} m)",
                       m.shaft_length_m, m.chamber_height_m);
  if (0.5 * m.shaft_diameter_m >= chamber_radius)
    return fmt::format("the shaft ({:g} m across) does not fit in the chamber ({:g} m across)",
                       m.shaft_diameter_m, m.chamber_diameter_m);
  // The corner of a flat pin end sweeps sqrt((L/2)^2 + (d/2)^2).
  const double sweep = std::hypot(m.tip_radius_m(), 0.5 * m.pin_diameter_m);
  if (m.pin_count > 0 && sweep >= chamber_radius)
    return fmt::format(
        "the pins hit the chamber wall: their tips sweep a radius of {:.4g} m, the "
        "chamber's is {:.4g} m",
        sweep, chamber_radius);
  if (m.pin_count > 0 && m.pin_length_m <= m.shaft_diameter_m)
    return fmt::format("the pins ({:g} m long) do not reach out of the shaft ({:g} m across)",
                       m.pin_length_m, m.shaft_diameter_m);
  if (m.pin_count > 1 && m.pin_spacing_m < m.pin_diameter_m)
    return fmt::format(
        "the pins hit each other: {:g} m between pin centres is less than the pin "
        "diameter {:g} m",
        m.pin_spacing_m, m.pin_diameter_m);
  for (int k = 0; k < m.pin_count; ++k) {
    const double depth = m.pin_depth_m(k);
    if (depth + 0.5 * m.pin_diameter_m > m.shaft_length_m)
      return fmt::format(
          "pin {} (centre {:g} m below the top) is not on the shaft, which reaches "
          "{:g} m down",
          k + 1, depth, m.shaft_length_m);
    if (depth - 0.5 * m.pin_diameter_m < 0.0)
      return fmt::format("pin {} sticks out of the top of the chamber", k + 1);
  }
  return {};
}

MillGeometry build_pin_mill(const PinMill& m) {
  MillGeometry g;
  const double top = m.chamber_height_m;
  const Vec3 axis{0, 0, 1};
  g.groups.push_back(ShapeGroup{"stirrer", {0, 0, 0}, axis, m.angular_speed_rad_s()});
  g.stirrer_group = 0;
  g.shapes.push_back(Shape{"chamber_wall",
                           CylinderShell{{0, 0, 0}, axis, 0.5 * m.chamber_diameter_m},
                           m.wall_material, -1});
  g.shapes.push_back(Shape{"floor", Plane{{0, 0, 0}, axis}, m.wall_material, -1});
  if (m.lid) g.shapes.push_back(Shape{"lid", Plane{{0, 0, top}, -axis}, m.wall_material, -1});
  const double wall_r = 0.5 * m.chamber_diameter_m;
  for (int row = 0; row < m.counter_pin_rows; ++row)
    for (int k = 0; k < m.counter_pins_per_row; ++k) {
      const double angle = m.counter_pin_phase_rad + 2.0 * pi * k / m.counter_pins_per_row;
      const Vec3 out{std::cos(angle), std::sin(angle), 0.0};
      const Vec3 at{0, 0, top - m.counter_pin_depth_m(row)};
      // (From a little inside the wall's material, so that no gap opens at the root.)
      g.shapes.push_back(Shape{fmt::format("counter_pin{}_{}", row + 1, k + 1),
                               FiniteCylinder{at + out * (wall_r - m.counter_pin_length_m),
                                              at + out * (wall_r + 0.5 * m.counter_pin_diameter_m),
                                              0.5 * m.counter_pin_diameter_m},
                               m.wall_material, -1});
    }
  if (m.stirrer_mesh) {
    g.shapes.push_back(Shape{"stirrer", *m.stirrer_mesh, m.stirrer_material, g.stirrer_group});
    return g;
  }
  g.shapes.push_back(
      Shape{"shaft",
            FiniteCylinder{{0, 0, top - m.shaft_length_m}, {0, 0, top}, 0.5 * m.shaft_diameter_m},
            m.stirrer_material, g.stirrer_group});
  for (int k = 0; k < m.pin_count; ++k) {
    const double angle = k * m.pin_phase_rad;
    const Vec3 along{std::cos(angle), std::sin(angle), 0.0};
    const Vec3 centre{0, 0, top - m.pin_depth_m(k)};
    g.shapes.push_back(
        Shape{fmt::format("pin{}", k + 1),
              FiniteCylinder{centre - along * m.tip_radius_m(), centre + along * m.tip_radius_m(),
                             0.5 * m.pin_diameter_m},
              m.stirrer_material, g.stirrer_group});
  }
  return g;
}

Tessellation pin_mill_tessellation(const PinMill& mill) {
  const double r = 0.5 * mill.chamber_diameter_m;
  Tessellation t;
  t.box = {{-r, -r, 0.0}, {r, r, mill.chamber_height_m}};
  t.shells.push_back({{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, r});
  return t;
}

}  // namespace stirdem

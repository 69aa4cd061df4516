// SPDX-License-Identifier: MIT
#include "stirdem/geometry/stirred_mill.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <type_traits>
#include <variant>

#include "stirdem/core/constants.hpp"
#include "stirdem/geometry/stirrer_parts.hpp"

namespace stirdem {

double StirredMill::angular_speed_rad_s() const {
  return direction * rpm_to_rad_s(speed_rpm);
}

double StirredMill::tip_radius_m() const {
  switch (stirrer) {
    case StirrerKind::pins:
      return 0.5 * pin_length_m;
    case StirrerKind::discs:
      return 0.5 * disc_diameter_m;
    case StirrerKind::screw:
      return 0.5 * flight_diameter_m;
    case StirrerKind::mesh:
      break;
  }
  double reach = 0.0;
  if (stirrer_mesh)
    for (const Vec3& v : stirrer_mesh->mesh->vertices_m())
      reach = std::max(reach, std::hypot(v.x, v.y));
  return reach;
}

double StirredMill::tip_speed_m_s() const {
  return rpm_to_rad_s(speed_rpm) * tip_radius_m();
}

double StirredMill::feature_m() const {
  switch (stirrer) {
    case StirrerKind::pins:
      return pin_diameter_m;
    case StirrerKind::discs:
      return disc_thickness_m;
    case StirrerKind::screw:
    case StirrerKind::mesh:
      break;
  }
  return chamber_diameter_m / 40.0;
}

double StirredMill::chamber_volume_m3() const {
  return pi * 0.25 * chamber_diameter_m * chamber_diameter_m * chamber_height_m;
}

double StirredMill::stirrer_volume_m3() const {
  if (stirrer == StirrerKind::mesh)
    return stirrer_mesh ? std::max(0.0, stirrer_mesh->mesh->signed_volume_m3()) : 0.0;
  const double rs = 0.5 * shaft_diameter_m;
  const double shaft = pi * rs * rs * shaft_length_m;
  switch (stirrer) {
    case StirrerKind::pins:
      return shaft + pin_count * pi * 0.25 * pin_diameter_m * pin_diameter_m *
                         std::max(0.0, pin_length_m - shaft_diameter_m);
    case StirrerKind::discs: {
      const double rd = 0.5 * disc_diameter_m, ri = 0.5 * hole_inner_diameter_m,
                   ro = 0.5 * hole_outer_diameter_m;
      const double face =
          pi * (rd * rd - rs * rs) - disc_holes * 0.5 * hole_angle_rad * (ro * ro - ri * ri);
      return shaft + disc_count * face * disc_thickness_m;
    }
    case StirrerKind::screw: {
      // (The blade's volume is its axial thickness times the annulus it sweeps, per turn.)
      const double rf = 0.5 * flight_diameter_m;
      return shaft + flight_turns * flight_thickness_m * pi * (rf * rf - rs * rs);
    }
    case StirrerKind::mesh:
      break;
  }
  return shaft;
}

double StirredMill::counter_pin_volume_m3() const {
  return counter_pin_rows * counter_pins_per_row * pi * 0.25 * counter_pin_diameter_m *
         counter_pin_diameter_m * counter_pin_length_m;
}

double StirredMill::sweep_radius_between_m(double upper, double lower) const {
  auto meets = [&](double a, double b) { return a < lower && b > upper; };
  if (stirrer == StirrerKind::mesh) return tip_radius_m();
  double r = meets(0.0, shaft_length_m) ? 0.5 * shaft_diameter_m : 0.0;
  switch (stirrer) {
    case StirrerKind::pins:
      // (The corner of a flat pin end sweeps sqrt((L/2)^2 + (d/2)^2).)
      for (int k = 0; k < pin_count; ++k)
        if (meets(pin_depth_m(k) - 0.5 * pin_diameter_m, pin_depth_m(k) + 0.5 * pin_diameter_m))
          r = std::max(r, std::hypot(tip_radius_m(), 0.5 * pin_diameter_m));
      break;
    case StirrerKind::discs:
      for (int k = 0; k < disc_count; ++k)
        if (meets(disc_depth_m(k) - 0.5 * disc_thickness_m,
                  disc_depth_m(k) + 0.5 * disc_thickness_m))
          r = std::max(r, tip_radius_m());
      break;
    case StirrerKind::screw:
      if (meets(first_flight_from_top_m - 0.5 * flight_thickness_m,
                first_flight_from_top_m + flight_turns * flight_pitch_m + 0.5 * flight_thickness_m))
        r = std::max(r, tip_radius_m());
      break;
    case StirrerKind::mesh:
      break;
  }
  return r;
}

ViewBox StirredMill::chamber_box() const {
  const double r = 0.5 * chamber_diameter_m;
  if (horizontal) return {{0.0, -r, -r}, {chamber_height_m, r, r}};
  return {{-r, -r, 0.0}, {r, r, chamber_height_m}};
}

namespace {

// Slotted disc k's mesh, or the flight's (k < 0), in the mill's frame; each from half the
// shaft's radius, inside the shaft, so that no gap opens at the root.
SurfaceMesh generated_mesh(const StirredMill& m, int k) {
  const double rs = 0.5 * m.shaft_diameter_m;
  const double top = m.chamber_height_m;
  if (k < 0)
    return flight_mesh(
        {0.5 * rs, m.tip_radius_m(), m.flight_thickness_m, top - m.first_flight_from_top_m,
         m.flight_pitch_m, m.flight_turns, m.flight_hand},
        m.segments);
  return disc_mesh({0.5 * rs, m.tip_radius_m(), m.disc_thickness_m, top - m.disc_depth_m(k),
                    m.disc_holes, 0.5 * m.hole_inner_diameter_m, 0.5 * m.hole_outer_diameter_m,
                    m.hole_angle_rad, k * m.hole_phase_rad},
                   m.segments);
}

// The first problem of the counter-pins: out of the chamber, or in the way of the stirrer (a
// row must end outside what the stirrer sweeps at its height, and outside the shaft).
std::string counter_pin_problem(const StirredMill& m) {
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
  for (int row = 0; row < m.counter_pin_rows; ++row) {
    const double depth = m.counter_pin_depth_m(row);
    const double half = 0.5 * m.counter_pin_diameter_m;
    if (depth - half < 0.0 || depth + half > m.chamber_height_m)
      return fmt::format(
          "counter-pin row {} (axis {:g} m below the top) is not within the "
          "chamber's height",
          row + 1, depth);
    const double sweep = m.sweep_radius_between_m(depth - half, depth + half);
    if (inner <= sweep)
      return fmt::format(
          "counter-pin row {} reaches into the stirrer's sweep: at its height the stirrer "
          "sweeps {:.4g} m from the axis, the row ends {:.4g} m from it",
          row + 1, sweep, inner);
  }
  return {};
}

}  // namespace

namespace {

std::string mesh_stirrer_problem(const StirredMill& m) {
  const ContactMesh& mesh = *m.stirrer_mesh->mesh;
  if (m.tip_radius_m() >= 0.5 * m.chamber_diameter_m)
    return fmt::format(
        "the mesh stirrer hits the chamber wall: it reaches {:.4g} m from the "
        "axis, the chamber's radius is {:.4g} m",
        m.tip_radius_m(), 0.5 * m.chamber_diameter_m);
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

// The first of `count` parts on the shaft (part k centred first + k spacing below the top,
// `extent` along the axis) that is off the shaft's end or out of the top, in words.
std::string along_shaft_problem(const StirredMill& m, const char* part, int count, double first,
                                double spacing, double extent) {
  for (int k = 0; k < count; ++k) {
    const double depth = first + k * spacing;
    if (depth + 0.5 * extent > m.shaft_length_m)
      return fmt::format(
          "{} {} (centre {:g} m below the top) is not on the shaft, which reaches {:g} m down",
          part, k + 1, depth, m.shaft_length_m);
    if (depth - 0.5 * extent < 0.0)
      return fmt::format("{} {} sticks out of the top of the chamber", part, k + 1);
  }
  return {};
}

std::string pins_problem(const StirredMill& m) {
  if (m.pin_count > 0 && m.pin_length_m <= m.shaft_diameter_m)
    return fmt::format("the pins ({:g} m long) do not reach out of the shaft ({:g} m across)",
                       m.pin_length_m, m.shaft_diameter_m);
  if (m.pin_count > 1 && m.pin_spacing_m < m.pin_diameter_m)
    return fmt::format(
        "the pins hit each other: {:g} m between pin centres is less than the pin "
        "diameter {:g} m",
        m.pin_spacing_m, m.pin_diameter_m);
  return along_shaft_problem(m, "pin", m.pin_count, m.first_pin_from_top_m, m.pin_spacing_m,
                             m.pin_diameter_m);
}

std::string discs_problem(const StirredMill& m) {
  if (m.disc_diameter_m <= m.shaft_diameter_m)
    return fmt::format("the discs ({:g} m across) are not larger than the shaft ({:g} m)",
                       m.disc_diameter_m, m.shaft_diameter_m);
  if (m.disc_count > 1 && m.disc_spacing_m <= m.disc_thickness_m)
    return fmt::format(
        "the discs hit each other: {:g} m between disc centres is not more than "
        "their thickness {:g} m",
        m.disc_spacing_m, m.disc_thickness_m);
  if (std::string p = along_shaft_problem(m, "disc", m.disc_count, m.first_disc_from_top_m,
                                          m.disc_spacing_m, m.disc_thickness_m);
      !p.empty())
    return p;
  if (m.disc_holes == 0) return {};
  if (!(m.shaft_diameter_m < m.hole_inner_diameter_m &&
        m.hole_inner_diameter_m < m.hole_outer_diameter_m &&
        m.hole_outer_diameter_m < m.disc_diameter_m))
    return fmt::format(
        "the disc holes must lie between the shaft and the disc's rim: expected "
        "{:g} < hole_inner_diameter_m ({:g}) < hole_outer_diameter_m ({:g}) < {:g} m",
        m.shaft_diameter_m, m.hole_inner_diameter_m, m.hole_outer_diameter_m, m.disc_diameter_m);
  if (!(m.hole_angle_rad > 0.0 && m.disc_holes * m.hole_angle_rad < 2.0 * pi))
    return fmt::format("the {} disc holes of {:g} degrees each do not fit around a disc",
                       m.disc_holes, m.hole_angle_rad * 180.0 / pi);
  return {};
}

std::string screw_problem(const StirredMill& m) {
  if (m.flight_diameter_m <= m.shaft_diameter_m)
    return fmt::format("the flight ({:g} m across) is not larger than the shaft ({:g} m)",
                       m.flight_diameter_m, m.shaft_diameter_m);
  if (m.flight_pitch_m <= m.flight_thickness_m)
    return fmt::format(
        "the flight's turns hit each other: its pitch {:g} m is not more than its "
        "thickness {:g} m",
        m.flight_pitch_m, m.flight_thickness_m);
  const double lowest = m.first_flight_from_top_m + m.flight_turns * m.flight_pitch_m;
  if (m.first_flight_from_top_m - 0.5 * m.flight_thickness_m < 0.0)
    return "the flight sticks out of the top of the chamber";
  if (lowest + 0.5 * m.flight_thickness_m > m.shaft_length_m)
    return fmt::format(
        "the flight ends {:g} m below the top, beyond the shaft, which reaches {:g} m "
        "down",
        lowest, m.shaft_length_m);
  return {};
}

}  // namespace

std::string stirred_mill_problem(const StirredMill& m) {
  if (m.horizontal && !m.lid)
    return "a horizontal chamber is closed at both ends: it needs its lid (the drive end)";
  if (m.counter_pin_rows > 0)
    if (std::string problem = counter_pin_problem(m); !problem.empty()) return problem;
  if (m.stirrer == StirrerKind::mesh) return mesh_stirrer_problem(m);
  // (About 20 triangles per sector of a generated part's grid: its faces, rims and walls.)
  double triangles = 0.0;
  if (m.disc_holes > 0)
    triangles += 20.0 * m.disc_count * std::max<double>(m.segments, 6.0 * m.disc_holes);
  if (m.stirrer == StirrerKind::screw) triangles += 20.0 * m.segments * m.flight_turns;
  if (triangles > kMostGeneratedTriangles)
    return fmt::format(
        "the generated meshes would hold about {:.3g} triangles, more than {:g}: fewer "
        "segments, slotted discs or turns",
        triangles, kMostGeneratedTriangles);
  const double chamber_radius = 0.5 * m.chamber_diameter_m;
  if (m.shaft_length_m > m.chamber_height_m)
    return fmt::format("the shaft ({:g} m) is longer than the chamber is high ({:g} m)",
                       m.shaft_length_m, m.chamber_height_m);
  if (0.5 * m.shaft_diameter_m >= chamber_radius)
    return fmt::format("the shaft ({:g} m across) does not fit in the chamber ({:g} m across)",
                       m.shaft_diameter_m, m.chamber_diameter_m);
  const double sweep = m.sweep_radius_between_m(0.0, m.chamber_height_m);
  if (sweep >= chamber_radius)
    return fmt::format("{} the chamber wall: {} a radius of {:.4g} m, the chamber's is {:.4g} m",
                       m.stirrer == StirrerKind::pins    ? "the pins hit"
                       : m.stirrer == StirrerKind::discs ? "the discs hit"
                                                         : "the flight hits",
                       m.stirrer == StirrerKind::screw ? "it sweeps" : "they sweep", sweep,
                       chamber_radius);
  const std::string problem = m.stirrer == StirrerKind::pins    ? pins_problem(m)
                              : m.stirrer == StirrerKind::discs ? discs_problem(m)
                                                                : screw_problem(m);
  if (!problem.empty()) return problem;
  // (Parts too thin, or slots too narrow, for their triangles to have an area.)
  if (m.disc_holes > 0)
    if (const std::string p = mesh_problem(generated_mesh(m, 0)); !p.empty())
      return "the slotted discs cannot be meshed (" + p + "): thicker discs, wider slots or lands";
  if (m.stirrer == StirrerKind::screw)
    if (const std::string p = mesh_problem(generated_mesh(m, -1)); !p.empty())
      return "the flight cannot be meshed (" + p + "): a thicker or wider flight";
  return {};
}

namespace {

MeshShape generated(const SurfaceMesh& mesh, std::string what) {
  return {std::make_shared<const ContactMesh>(mesh), std::move(what)};
}

// The stirrer's shapes in the mill's frame, in the stirrer's group.
void add_stirrer(const StirredMill& m, MillGeometry& g) {
  const double top = m.chamber_height_m;
  auto part = [&](std::string name, ShapeGeometry geometry) {
    g.shapes.push_back(
        Shape{std::move(name), std::move(geometry), m.stirrer_material, g.stirrer_group});
  };
  if (m.stirrer == StirrerKind::mesh) {
    part("stirrer", *m.stirrer_mesh);
    return;
  }
  part("shaft",
       FiniteCylinder{{0, 0, top - m.shaft_length_m}, {0, 0, top}, 0.5 * m.shaft_diameter_m});
  for (int k = 0; k < m.pin_count; ++k) {
    const double angle = k * m.pin_phase_rad;
    const Vec3 along{std::cos(angle), std::sin(angle), 0.0};
    const Vec3 centre{0, 0, top - m.pin_depth_m(k)};
    part(fmt::format("pin{}", k + 1),
         FiniteCylinder{centre - along * m.tip_radius_m(), centre + along * m.tip_radius_m(),
                        0.5 * m.pin_diameter_m});
  }
  for (int k = 0; k < m.disc_count; ++k) {
    const double z = top - m.disc_depth_m(k);
    const double half = 0.5 * m.disc_thickness_m;
    const std::string name = fmt::format("disc{}", k + 1);
    if (m.disc_holes == 0) {
      part(name, FiniteCylinder{{0, 0, z - half}, {0, 0, z + half}, m.tip_radius_m()});
      continue;
    }
    part(name, generated(generated_mesh(m, k), "the generated " + name));
  }
  if (m.stirrer == StirrerKind::screw)
    part("flight", generated(generated_mesh(m, -1), "the generated flight"));
}

// The shape turned from the mill's frame into the world.
ShapeGeometry to_world(const ShapeGeometry& shape, const StirredMill& m) {
  auto w = [&](const Vec3& v) { return m.to_world(v); };  // (a rotation: points and directions)
  return std::visit(
      [&](const auto& s) -> ShapeGeometry {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, Plane>) return Plane{w(s.point_m), w(s.normal)};
        if constexpr (std::is_same_v<S, CylinderShell>)
          return CylinderShell{w(s.axis_point_m), w(s.axis), s.radius_m};
        if constexpr (std::is_same_v<S, Capsule>)
          return Capsule{w(s.start_m), w(s.end_m), s.radius_m};
        if constexpr (std::is_same_v<S, FiniteCylinder>)
          return FiniteCylinder{w(s.start_m), w(s.end_m), s.radius_m};
        if constexpr (std::is_same_v<S, MeshShape>) {
          SurfaceMesh turned{{}, s.mesh->triangles()};
          for (const Vec3& v : s.mesh->vertices_m()) turned.points_m.push_back(w(v));
          return MeshShape{std::make_shared<const ContactMesh>(turned), s.source};
        }
      },
      shape);
}

}  // namespace

MillGeometry build_stirred_mill(const StirredMill& m) {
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
  add_stirrer(m, g);
  if (m.horizontal) {
    for (ShapeGroup& group : g.groups) {
      group.axis_point_m = m.to_world(group.axis_point_m);
      group.axis = m.to_world(group.axis);
    }
    for (Shape& s : g.shapes) s.geometry = to_world(s.geometry, m);
  }
  return g;
}

Tessellation stirred_mill_tessellation(const StirredMill& mill) {
  Tessellation t;
  t.box = mill.chamber_box();
  t.shells.push_back({{0.0, 0.0, 0.0}, mill.axis(), 0.5 * mill.chamber_diameter_m});
  return t;
}

}  // namespace stirdem

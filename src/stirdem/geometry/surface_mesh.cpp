// SPDX-License-Identifier: MIT
#include "stirdem/geometry/surface_mesh.hpp"

#include <algorithm>
#include <cmath>

#include "stirdem/core/constants.hpp"

namespace stirdem {

double SurfaceMesh::area_m2() const {
  double a = 0.0;
  for (const auto& t : triangles)
    a += 0.5 * norm(cross(points_m[t[1]] - points_m[t[0]], points_m[t[2]] - points_m[t[0]]));
  return a;
}

void SurfaceMesh::append(const SurfaceMesh& more) {
  const auto base = static_cast<std::uint32_t>(points_m.size());
  points_m.insert(points_m.end(), more.points_m.begin(), more.points_m.end());
  for (const auto& t : more.triangles) triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

void SurfaceMesh::add_facing(std::uint32_t a, std::uint32_t b, std::uint32_t c, const Vec3& out) {
  if (dot(cross(points_m[b] - points_m[a], points_m[c] - points_m[a]), out) < 0.0) std::swap(b, c);
  triangles.push_back({a, b, c});
}

namespace {

// A point on the circle of radius r about `centre` in the plane of the unit vectors (u, w).
Vec3 on_circle(const Vec3& centre, const Vec3& u, const Vec3& w, double r, double angle) {
  return centre + u * (r * std::cos(angle)) + w * (r * std::sin(angle));
}

struct Builder {
  SurfaceMesh mesh;
  std::uint32_t add(const Vec3& x) {
    mesh.points_m.push_back(x);
    return static_cast<std::uint32_t>(mesh.points_m.size() - 1);
  }
  void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c, const Vec3& out) {
    mesh.add_facing(a, b, c, out);
  }
  // Rings of points (each closed, as many around) joined by quads, each facing away from
  // `inside(its middle)`: a point within a convex solid, or, for a shell's inner face, a point
  // outside it.
  template <class Inside>
  void band(const std::vector<std::vector<std::uint32_t>>& rings, Inside inside) {
    const std::vector<Vec3>& p = mesh.points_m;
    for (std::size_t r = 0; r + 1 < rings.size(); ++r) {
      const auto& a = rings[r];
      const auto& b = rings[r + 1];
      for (std::size_t k = 0; k < a.size(); ++k) {
        const std::size_t k1 = (k + 1) % a.size();
        const Vec3 middle = (p[a[k]] + p[b[k1]]) * 0.5;
        const Vec3 out = middle - inside(middle);
        if (a[k] != a[k1]) triangle(a[k], a[k1], b[k1], out);
        if (b[k] != b[k1]) triangle(a[k], b[k1], b[k], out);
      }
    }
  }
  // A convex polygon as a fan.
  void fan(const std::vector<Vec3>& polygon, const Vec3& out) {
    if (polygon.size() < 3) return;
    std::vector<std::uint32_t> at;
    for (const Vec3& x : polygon) at.push_back(add(x));
    for (std::size_t k = 1; k + 1 < at.size(); ++k) triangle(at[0], at[k], at[k + 1], out);
  }
};

// A ring of n points about the axis (point, unit direction u) at radius r, angles from the
// perpendicular any_perpendicular(u).
std::vector<std::uint32_t> ring(Builder& b, const Vec3& centre, const Vec3& axis, double r, int n) {
  const Vec3 u = any_perpendicular(axis);
  const Vec3 w = cross(axis, u);
  std::vector<std::uint32_t> at;
  if (r == 0.0) {
    at.assign(static_cast<std::size_t>(n), b.add(centre));
    return at;
  }
  for (int k = 0; k < n; ++k) at.push_back(b.add(on_circle(centre, u, w, r, 2.0 * pi * k / n)));
  return at;
}

// Keeps the part of the convex polygon where dot(x - point, normal) <= 0 (Sutherland-Hodgman).
std::vector<Vec3> clip(const std::vector<Vec3>& polygon, const Vec3& point, const Vec3& normal) {
  std::vector<Vec3> out;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Vec3& a = polygon[k];
    const Vec3& b = polygon[(k + 1) % polygon.size()];
    const double da = dot(a - point, normal), db = dot(b - point, normal);
    if (da <= 0.0) out.push_back(a);
    if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0))
      out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

SurfaceMesh plane_mesh(const Plane& s, const Tessellation& t) {
  // A square on the plane larger than the box, cut to the box and to each shell's polygon.
  const Vec3 centre = (t.box.lo_m + t.box.hi_m) * 0.5;
  const Vec3 foot = centre - s.normal * dot(centre - s.point_m, s.normal);
  const double half = 2.0 * norm(t.box.hi_m - t.box.lo_m) + 1e-9;
  const Vec3 u = any_perpendicular(s.normal) * half;
  const Vec3 w = cross(s.normal, u);
  std::vector<Vec3> polygon{foot - u - w, foot + u - w, foot + u + w, foot - u + w};
  for (int axis = 0; axis < 3; ++axis) {
    Vec3 e;
    (axis == 0 ? e.x : axis == 1 ? e.y : e.z) = 1.0;
    polygon = clip(polygon, t.box.hi_m, e);
    polygon = clip(polygon, t.box.lo_m, -e);
  }
  for (const CylinderShell& shell : t.shells) {
    const Vec3 su = any_perpendicular(shell.axis);
    const Vec3 sw = cross(shell.axis, su);
    // The edges of the shell's polygon (vertices at its segments' angles) face the middles.
    const double inner = shell.radius_m * std::cos(pi / t.segments);
    for (int k = 0; k < t.segments; ++k) {
      const double a = 2.0 * pi * (k + 0.5) / t.segments;
      const Vec3 n = su * std::cos(a) + sw * std::sin(a);
      polygon = clip(polygon, shell.axis_point_m + n * inner, n);
    }
  }
  Builder b;
  b.fan(polygon, s.normal);
  return b.mesh;
}

SurfaceMesh shell_mesh(const CylinderShell& s, const Tessellation& t) {
  // Along the axis as far as the box reaches.
  double lo = 1e308, hi = -1e308;
  for (int k = 0; k < 8; ++k) {
    const Vec3 corner{(k & 1) ? t.box.hi_m.x : t.box.lo_m.x, (k & 2) ? t.box.hi_m.y : t.box.lo_m.y,
                      (k & 4) ? t.box.hi_m.z : t.box.lo_m.z};
    const double along = dot(corner - s.axis_point_m, s.axis);
    lo = std::min(lo, along);
    hi = std::max(hi, along);
  }
  Builder b;
  // The particles are inside: the faces look at the axis (away from the mirror of the axis).
  b.band({ring(b, s.axis_point_m + s.axis * lo, s.axis, s.radius_m, t.segments),
          ring(b, s.axis_point_m + s.axis * hi, s.axis, s.radius_m, t.segments)},
         [&](const Vec3& x) {
           const Vec3 on_axis = s.axis_point_m + s.axis * dot(x - s.axis_point_m, s.axis);
           return x + (x - on_axis);
         });
  return b.mesh;
}

SurfaceMesh capsule_mesh(const Capsule& s, const Tessellation& t) {
  const Vec3 d = s.end_m - s.start_m;
  const double length = norm(d);
  const Vec3 axis = length > 0.0 ? d / length : Vec3{0, 0, 1};
  Builder b;
  std::vector<std::vector<std::uint32_t>> rings;
  const int quarter = std::max(2, t.segments / 4);
  // From the start's pole over its cap, along the side, over the end's cap to its pole.
  for (int k = 0; k <= quarter; ++k) {
    const double a = 0.5 * pi * k / quarter;
    rings.push_back(ring(b, s.start_m - axis * (s.radius_m * std::cos(a)), axis,
                         s.radius_m * std::sin(a), t.segments));
  }
  for (int k = 0; k <= quarter; ++k) {
    const double a = 0.5 * pi * k / quarter;
    rings.push_back(ring(b, s.end_m + axis * (s.radius_m * std::sin(a)), axis,
                         s.radius_m * std::cos(a), t.segments));
  }
  b.band(rings, [&](const Vec3&) { return (s.start_m + s.end_m) * 0.5; });
  return b.mesh;
}

SurfaceMesh cylinder_mesh(const FiniteCylinder& s, const Tessellation& t) {
  const Vec3 d = s.end_m - s.start_m;
  const Vec3 axis = d / norm(d);
  Builder b;
  b.band(
      {ring(b, s.start_m, axis, 0.0, t.segments), ring(b, s.start_m, axis, s.radius_m, t.segments),
       ring(b, s.end_m, axis, s.radius_m, t.segments), ring(b, s.end_m, axis, 0.0, t.segments)},
      [&](const Vec3&) { return (s.start_m + s.end_m) * 0.5; });
  return b.mesh;
}

}  // namespace

SurfaceMesh tessellate(const ShapeGeometry& shape, const Tessellation& t) {
  return std::visit(
      [&](const auto& s) -> SurfaceMesh {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, Plane>) return plane_mesh(s, t);
        if constexpr (std::is_same_v<S, CylinderShell>) return shell_mesh(s, t);
        if constexpr (std::is_same_v<S, Capsule>) return capsule_mesh(s, t);
        if constexpr (std::is_same_v<S, FiniteCylinder>) return cylinder_mesh(s, t);
        if constexpr (std::is_same_v<S, MeshShape>)
          return SurfaceMesh{s.mesh->vertices_m(), s.mesh->triangles()};
      },
      shape);
}

SurfaceMesh turned(SurfaceMesh mesh, const ShapeGroup& group, double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  for (Vec3& x : mesh.points_m)
    x = group.axis_point_m + rotate_about(x - group.axis_point_m, group.axis, c, s);
  return mesh;
}

}  // namespace stirdem

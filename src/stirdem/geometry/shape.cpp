// SPDX-License-Identifier: MIT
#include "stirdem/geometry/shape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace stirdem {

Vec3 any_perpendicular(const Vec3& u) {
  const Vec3 trial = std::abs(u.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  return normalized(cross(u, trial));
}

namespace {

bool parallel(const Vec3& a, const Vec3& b) {
  return norm(cross(a, b)) < 1e-12;
}

bool on_line(const Vec3& p, const Vec3& line_point, const Vec3& line_dir) {
  const Vec3 d = p - line_point;
  return norm(d - line_dir * dot(d, line_dir)) < 1e-12;
}

}  // namespace

SurfaceQuery query_surface(const Plane& s, const Vec3& x) {
  return {dot(x - s.point_m, s.normal), s.normal};
}

SurfaceQuery query_surface(const CylinderShell& s, const Vec3& x) {
  const Vec3 d = x - s.axis_point_m;
  const Vec3 radial = d - s.axis * dot(d, s.axis);
  const double r = norm(radial);
  const Vec3 inward = r > 0.0 ? -radial / r : any_perpendicular(s.axis);
  return {s.radius_m - r, inward};
}

namespace {

// The capsule and the flat-ended cylinder around the segment from `start` along the unit
// vector u over `length`.
SurfaceQuery capsule_query(const Vec3& start, const Vec3& u, double length, double radius,
                           const Vec3& x) {
  const double t = std::clamp(dot(x - start, u), 0.0, length);
  const Vec3 d = x - (start + u * t);
  const double dist = norm(d);
  const Vec3 n = dist > 0.0 ? d / dist : any_perpendicular(u);
  return {dist - radius, n};
}

SurfaceQuery flat_cylinder_query(const Vec3& start, const Vec3& u, double length, double radius,
                                 const Vec3& x) {
  const Vec3 d = x - start;
  const double axial = dot(d, u);
  const Vec3 radial = d - u * axial;
  const double r = norm(radial);
  const Vec3 radial_dir = r > 0.0 ? radial / r : any_perpendicular(u);
  const bool within_length = axial >= 0.0 && axial <= length;
  const bool within_radius = r <= radius;

  if (within_length && within_radius) {
    // Inside the solid: the nearest face decides (negative distance).
    const double to_side = radius - r;
    const double to_start = axial;
    const double to_end = length - axial;
    if (to_side <= to_start && to_side <= to_end) return {-to_side, radial_dir};
    if (to_start <= to_end) return {-to_start, -u};
    return {-to_end, u};
  }
  const double axial_excess = axial < 0.0 ? axial : (axial > length ? axial - length : 0.0);
  const double radial_excess = within_radius ? 0.0 : r - radius;
  const Vec3 offset = u * axial_excess + radial_dir * radial_excess;
  const double dist = norm(offset);
  return {dist, offset / dist};
}

// The unit direction and length of a segment (a zero-length one points along z).
std::pair<Vec3, double> direction_and_length(const Vec3& start, const Vec3& end) {
  const double length = norm(end - start);
  return {length > 0.0 ? (end - start) / length : Vec3{0, 0, 1}, length};
}

}  // namespace

SurfaceQuery query_surface(const Capsule& s, const Vec3& x) {
  const auto [u, length] = direction_and_length(s.start_m, s.end_m);
  return capsule_query(s.start_m, u, length, s.radius_m, x);
}

SurfaceQuery query_surface(const FiniteCylinder& s, const Vec3& x) {
  const auto [u, length] = direction_and_length(s.start_m, s.end_m);
  return flat_cylinder_query(s.start_m, u, length, s.radius_m, x);
}

SurfaceQuery query_surface(const MeshShape& s, const Vec3& x) {
  const ContactMesh::FacetQuery q = s.mesh->query(x);
  return {q.distance_m, q.normal};
}

SurfaceQuery query_surface(const ShapeGeometry& s, const Vec3& x) {
  return std::visit([&](const auto& shape) { return query_surface(shape, x); }, s);
}

bool is_invariant_under(const ShapeGeometry& s, const ShapeGroup& group) {
  const Vec3& a = group.axis_point_m;
  const Vec3& u = group.axis;
  if (const auto* p = std::get_if<Plane>(&s)) return parallel(p->normal, u);
  if (const auto* c = std::get_if<CylinderShell>(&s))
    return parallel(c->axis, u) && on_line(c->axis_point_m, a, u);
  auto segment_on_axis = [&](const Vec3& p0, const Vec3& p1) {
    return on_line(p0, a, u) && on_line(p1, a, u);
  };
  if (const auto* c = std::get_if<Capsule>(&s)) return segment_on_axis(c->start_m, c->end_m);
  if (std::holds_alternative<MeshShape>(s)) return false;
  const auto& f = std::get<FiniteCylinder>(s);
  return segment_on_axis(f.start_m, f.end_m);
}

PlacedShape::PlacedShape(const Shape& shape, const ShapeGroup* group)
    : geometry_(shape.geometry), group_(group) {
  rotate_queries_ = group_ != nullptr && !is_invariant_under(geometry_, *group_);
  auto segment = [&](const Vec3& start, const Vec3& end, double radius) {
    kind_ = Kind::segment;
    body_point_m_ = start;
    std::tie(body_direction_, length_m_) = direction_and_length(start, end);
    radius_m_ = radius;
  };
  if (const auto* p = std::get_if<Plane>(&geometry_)) {
    kind_ = Kind::plane;
    body_point_m_ = p->point_m;
    body_direction_ = p->normal;
  } else if (const auto* c = std::get_if<CylinderShell>(&geometry_)) {
    kind_ = Kind::shell;
    body_point_m_ = c->axis_point_m;
    body_direction_ = c->axis;
    radius_m_ = c->radius_m;
  } else if (const auto* k = std::get_if<Capsule>(&geometry_)) {
    segment(k->start_m, k->end_m, k->radius_m);
  } else if (const auto* m = std::get_if<MeshShape>(&geometry_)) {
    kind_ = Kind::mesh;
    mesh_ = m->mesh.get();
  } else {
    const auto& f = std::get<FiniteCylinder>(geometry_);
    segment(f.start_m, f.end_m, f.radius_m);
  }
  point_m_ = body_point_m_;
  direction_ = body_direction_;
  if (rotate_queries_) {
    // Every point of a capsule or a flat-ended cylinder lies within its radius of the axis
    // segment, whose ends are its farthest points from the rotation axis.
    auto from_axis = [&](const Vec3& x) {
      const Vec3 d = x - group_->axis_point_m;
      return norm(d - group_->axis * dot(d, group_->axis));
    };
    if (kind_ == Kind::mesh) {
      for (const Vec3& v : mesh_->vertices_m())
        sweep_radius_m_ = std::max(sweep_radius_m_, from_axis(v));
    } else
      sweep_radius_m_ = kind_ == Kind::segment
                            ? std::max(from_axis(body_point_m_),
                                       from_axis(body_point_m_ + body_direction_ * length_m_)) +
                                  radius_m_
                            : std::numeric_limits<double>::infinity();  // a tilted plane or shell
  }
}

void PlacedShape::set_angle(double angle_rad) {
  cos_angle_ = std::cos(angle_rad);
  sin_angle_ = std::sin(angle_rad);
  if (!rotate_queries_) return;
  const Vec3& a = group_->axis_point_m;
  const Vec3& u = group_->axis;
  point_m_ = a + rotate_about(body_point_m_ - a, u, cos_angle_, sin_angle_);
  direction_ = rotate_about(body_direction_, u, cos_angle_, sin_angle_);
}

SurfaceQuery PlacedShape::query(const Vec3& world_x) const {
  // A segment shape is queried in the world, where set_angle has placed its axis.
  if (kind_ == Kind::segment)
    return std::holds_alternative<Capsule>(geometry_)
               ? capsule_query(point_m_, direction_, length_m_, radius_m_, world_x)
               : flat_cylinder_query(point_m_, direction_, length_m_, radius_m_, world_x);
  if (!rotate_queries_) return query_surface(geometry_, world_x);
  const Vec3& a = group_->axis_point_m;
  const Vec3& u = group_->axis;
  const Vec3 body_x = a + rotate_about(world_x - a, u, cos_angle_, -sin_angle_);
  SurfaceQuery q = query_surface(geometry_, body_x);
  q.normal = rotate_about(q.normal, u, cos_angle_, sin_angle_);
  return q;
}

Vec3 PlacedShape::to_body(const Vec3& world_x) const {
  if (!rotate_queries_) return world_x;
  const Vec3& a = group_->axis_point_m;
  return a + rotate_about(world_x - a, group_->axis, cos_angle_, -sin_angle_);
}

Vec3 PlacedShape::to_world(const Vec3& body_direction) const {
  return rotate_queries_ ? rotate_about(body_direction, group_->axis, cos_angle_, sin_angle_)
                         : body_direction;
}

SurfaceQuery PlacedShape::query_facet(const Vec3& world_x, std::uint32_t facet) const {
  if (mesh_ == nullptr) return query(world_x);
  const ContactMesh::FacetQuery q = mesh_->query_facet(to_body(world_x), facet);
  return {q.distance_m, to_world(q.normal)};
}

}  // namespace stirdem

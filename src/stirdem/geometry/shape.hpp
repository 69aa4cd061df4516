// SPDX-License-Identifier: MIT
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "stirdem/core/vec3.hpp"
#include "stirdem/geometry/contact_mesh.hpp"

namespace stirdem {

// The answer of a shape to "where is your surface nearest to this point?".
// `distance_m` is signed: positive outside the shape's material (where particles live),
// negative inside it. `normal` is the unit vector from the surface toward the point.
struct SurfaceQuery {
  double distance_m = 0.0;
  Vec3 normal;

  // The point of the surface nearest to the queried point x.
  Vec3 surface_point_m(const Vec3& x) const { return x - normal * distance_m; }
};

// Infinite plane; particles live on the side the normal points to.
struct Plane {
  Vec3 point_m;
  Vec3 normal;  // unit
  friend bool operator==(const Plane&, const Plane&) = default;
};

// The inside of an infinitely long cylinder shell (a chamber wall); particles live inside.
struct CylinderShell {
  Vec3 axis_point_m;
  Vec3 axis;  // unit
  double radius_m = 0.0;
  friend bool operator==(const CylinderShell&, const CylinderShell&) = default;
};

// A solid capsule: all points within radius of the segment [start, end] (a rounded pin).
struct Capsule {
  Vec3 start_m;
  Vec3 end_m;
  double radius_m = 0.0;
  friend bool operator==(const Capsule&, const Capsule&) = default;
};

// A solid cylinder with flat ends from start to end (a shaft or a flat-ended pin).
struct FiniteCylinder {
  Vec3 start_m;
  Vec3 end_m;
  double radius_m = 0.0;
  friend bool operator==(const FiniteCylinder&, const FiniteCylinder&) = default;
};

// A triangle mesh (a CAD stirrer, a liner): particles live on the side its normals point to.
// Shared: shapes are copied, the mesh is not.
struct MeshShape {
  std::shared_ptr<const ContactMesh> mesh;
  std::string source;  // where it came from (a file), for messages
  // The same surface: the same vertices and triangles, wherever they came from.
  friend bool operator==(const MeshShape& a, const MeshShape& b) {
    return a.mesh == b.mesh || (a.mesh->vertices_m() == b.mesh->vertices_m() &&
                                a.mesh->triangles() == b.mesh->triangles());
  }
};

using ShapeGeometry = std::variant<Plane, CylinderShell, Capsule, FiniteCylinder, MeshShape>;

SurfaceQuery query_surface(const Plane& s, const Vec3& x);
SurfaceQuery query_surface(const CylinderShell& s, const Vec3& x);
SurfaceQuery query_surface(const Capsule& s, const Vec3& x);
SurfaceQuery query_surface(const FiniteCylinder& s, const Vec3& x);
SurfaceQuery query_surface(const MeshShape& s, const Vec3& x);
SurfaceQuery query_surface(const ShapeGeometry& s, const Vec3& x);

// Rigid motion of a group of shapes: rotation about an axis at a constant angular speed.
// A group with zero speed is static.
struct ShapeGroup {
  std::string name;
  Vec3 axis_point_m;
  Vec3 axis{0.0, 0.0, 1.0};  // unit
  double angular_speed_rad_s = 0.0;

  bool is_moving() const { return angular_speed_rad_s != 0.0; }
  // Velocity of the group's rigid body at a world point.
  Vec3 surface_velocity_m_s(const Vec3& world_point_m) const {
    return cross(axis * angular_speed_rad_s, world_point_m - axis_point_m);
  }
  Vec3 angular_velocity_rad_s() const { return axis * angular_speed_rad_s; }
};

// A wall or stirrer part: geometry in its group's frame at time zero, a material, and the
// group that moves it (-1: static).
struct Shape {
  std::string name;
  ShapeGeometry geometry;
  int material = 0;
  int group = -1;
};

// Any unit vector perpendicular to the unit vector u (the same one for the same u).
Vec3 any_perpendicular(const Vec3& u);

// True when the shape looks the same at every angle of its group (a coaxial shell, a coaxial
// shaft, a plane normal to the axis): its geometry is then static although its surface moves.
bool is_invariant_under(const ShapeGeometry& s, const ShapeGroup& group);

// A shape placed in the world at time t: answers surface queries in world coordinates.
class PlacedShape {
 public:
  PlacedShape(const Shape& shape, const ShapeGroup* group);

  // Sets the angle (rad) its group has turned through since time zero.
  void set_angle(double angle_rad);
  SurfaceQuery query(const Vec3& world_x) const;
  // A mesh's facet f against the point (an analytic shape has one facet: query()).
  SurfaceQuery query_facet(const Vec3& world_x, std::uint32_t facet) const;
  // The mesh of a meshed shape, or null; its queries take points in its frame (to_body) and
  // answer directions in it (to_world).
  const ContactMesh* mesh() const { return mesh_; }
  Vec3 to_body(const Vec3& world_x) const;
  Vec3 to_world(const Vec3& body_direction) const;
  // How far the surface moves when the group turns through one radian (m/rad): the largest
  // distance of the shape's points from the axis; 0 for a shape whose geometry does not change
  // as it turns (a coaxial shaft or shell). The neighbour lists use it: a moving shape's
  // candidates are the particles near it at the build angle, valid while it has moved less
  // than half the skin.
  double sweep_radius_m() const { return sweep_radius_m_; }
  // True when the point is certainly farther than `reach` from the surface: a test without
  // square roots or divisions that spares the full query for most candidates.
  bool is_beyond(const Vec3& world_x, double reach_m) const {
    switch (kind_) {
      case Kind::plane:
        return dot(world_x - point_m_, direction_) >= reach_m;
      case Kind::shell: {
        const Vec3 d = world_x - point_m_;
        const double inner = radius_m_ - reach_m;
        return inner > 0.0 && norm2(d - direction_ * dot(d, direction_)) <= inner * inner;
      }
      case Kind::mesh:
        return false;
      case Kind::segment: {
        // The capsule around the segment holds a flat-ended cylinder of the same radius.
        const Vec3 d = world_x - point_m_;
        const double t = std::clamp(dot(d, direction_), 0.0, length_m_);
        const double out = radius_m_ + reach_m;
        return norm2(d - direction_ * t) >= out * out;
      }
    }
    return false;
  }
  bool moves() const { return group_ != nullptr && group_->is_moving(); }
  const ShapeGroup* group() const { return group_; }

 private:
  ShapeGeometry geometry_;
  const ShapeGroup* group_;
  const ContactMesh* mesh_ = nullptr;
  bool rotate_queries_ = false;
  double sweep_radius_m_ = 0.0;
  double cos_angle_ = 1.0;  // of the group's angle, kept so that a query costs no trigonometry
  double sin_angle_ = 0.0;
  // For is_beyond and the segment queries, in world coordinates at the current angle: a plane
  // (point, normal), a shell (axis point, axis, radius) or a segment (start, unit direction,
  // length, radius).
  enum class Kind : std::uint8_t { plane, shell, segment, mesh };
  Kind kind_ = Kind::plane;
  Vec3 point_m_;
  Vec3 direction_;
  double length_m_ = 0.0;
  double radius_m_ = 0.0;
  Vec3 body_point_m_;  // the same point and direction at angle zero
  Vec3 body_direction_;
};

}  // namespace stirdem

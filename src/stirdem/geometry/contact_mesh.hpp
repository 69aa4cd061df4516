// SPDX-License-Identifier: MIT
#pragma once

// A triangle mesh made ready for contacts: vertices welded, each triangle's unit normal, the
// pseudo-normals that give the signed distance of any point (Baerentzen and Aanaes 2005), the
// topology the contact rule needs (which triangles share an edge or a vertex), and a cell index
// over the triangles. All in the mesh's own frame (its shape group's frame at time zero).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "stirdem/core/vec3.hpp"
#include "stirdem/geometry/triangles.hpp"

namespace stirdem {

// Where on a triangle its nearest point to a point lies: inside, on edge k (from vertex k to
// vertex k+1), or at vertex k.
enum class Feature : std::uint8_t { face, edge0, edge1, edge2, vertex0, vertex1, vertex2 };

struct TrianglePoint {
  Vec3 point_m;
  Feature feature = Feature::face;
};

// The point of triangle (a, b, c) nearest to x, by its Voronoi regions (Ericson 2005,
// Real-Time Collision Detection, 5.1.5).
TrianglePoint closest_on_triangle(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c);

// What a mesh's topology says about it, for `check` and the case reader.
struct MeshTopology {
  std::size_t boundary_edges = 0;      // edges of one triangle (a hole or an open sheet)
  std::size_t non_manifold_edges = 0;  // edges of three triangles or more
  std::size_t flipped_edges = 0;       // edges both triangles run the same way (normals disagree)
  std::size_t components = 0;          // sets of triangles joined by edges
  bool closed() const { return boundary_edges == 0 && non_manifold_edges == 0; }
};

// The first problem that makes triangles unusable for contacts, in words naming the triangle
// (1-based, in the order given) or the vertex, or empty: a coordinate that is not finite, a
// vertex index out of range, a triangle without area.
std::string mesh_problem(const SurfaceMesh& mesh);

class ContactMesh {
 public:
  // The mesh (its triangles counter-clockwise seen from the side the particles live on), its
  // vertices welded within `weld_m`. The mesh must have no mesh_problem.
  explicit ContactMesh(const SurfaceMesh& mesh, double weld_m = 0.0);

  std::size_t facets() const { return triangles_.size(); }
  const std::vector<Vec3>& vertices_m() const { return vertices_m_; }
  const std::vector<std::array<std::uint32_t, 3>>& triangles() const { return triangles_; }
  const Vec3& facet_normal(std::uint32_t f) const { return normal_[f]; }
  const MeshTopology& topology() const { return topology_; }
  Vec3 lo_m() const { return lo_m_; }
  Vec3 hi_m() const { return hi_m_; }
  // The shortest edge of any triangle (m): the mesh's finest feature.
  double shortest_edge_m() const { return shortest_edge_m_; }
  // Enclosed volume (m^3) by the divergence theorem: positive for a closed mesh whose normals
  // point out of it (a solid stirrer), negative for one whose normals point in (a chamber).
  double signed_volume_m3() const;

  // Facet f's nearest point to x: its distance, the unit normal from that point toward x, and
  // the feature it lies on. Unsigned: which side of the surface x is on follows only from the
  // mesh's nearest facet (query), so that a contact pushes a bead back to the side it is on,
  // as the established codes treat mesh walls.
  struct FacetQuery {
    double distance_m = 0.0;
    Vec3 normal;
    Feature feature = Feature::face;
    Vec3 point_m;
    std::uint32_t facet = 0;
  };
  FacetQuery query_facet(const Vec3& x, std::uint32_t f) const;
  // The nearest point of the whole mesh, signed as a shape answers (positive on the side the
  // normals point to, by the pseudo-normal of its feature); where parts overlap (a union of
  // closed surfaces), a point inside any part is inside.
  FacetQuery query(const Vec3& x) const;
  // The facets whose nearest point is closer to x than `reach_m`, ascending; `out` is
  // cleared first.
  void facets_within(const Vec3& x, double reach_m, std::vector<std::uint32_t>& out) const;
  // True when every vertex of the feature (of facet f) is a vertex of facet g.
  bool feature_on(std::uint32_t f, Feature feature, std::uint32_t g) const;
  bool share_vertex(std::uint32_t f, std::uint32_t g) const;

 private:
  // Facet f's query signed by the pseudo-normal of its feature: right for the mesh's nearest
  // facet (Baerentzen and Aanaes 2005), not for any other.
  FacetQuery signed_query(const Vec3& x, std::uint32_t f) const;
  void build_topology();
  void build_index();
  template <class Visit>
  void for_each_cell_facet(const Vec3& lo, const Vec3& hi, Visit&& visit) const;

  std::vector<Vec3> vertices_m_;
  std::vector<std::array<std::uint32_t, 3>> triangles_;
  std::vector<Vec3> normal_;                      // per facet, unit
  std::vector<std::array<Vec3, 3>> edge_normal_;  // per facet and edge: the sum over its faces
  std::vector<Vec3> vertex_normal_;               // angle-weighted
  std::vector<std::uint32_t> component_;          // per facet: its part (facets joined by edges)
  MeshTopology topology_;
  Vec3 lo_m_, hi_m_;
  double shortest_edge_m_ = 0.0;
  // The cell index: a box grid over the mesh's bounds, each cell listing the facets whose
  // bounding box meets it.
  double cell_m_ = 1.0;
  std::array<int, 3> cells_{1, 1, 1};
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> cell_facets_;
};

}  // namespace stirdem

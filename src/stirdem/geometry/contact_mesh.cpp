// SPDX-License-Identifier: MIT
#include "stirdem/geometry/contact_mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

namespace stirdem {

TrianglePoint closest_on_triangle(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = x - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, Feature::vertex0};
  const Vec3 bp = x - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return {b, Feature::vertex1};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return {a + ab * (d1 / (d1 - d3)), Feature::edge0};
  const Vec3 cp = x - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return {c, Feature::vertex2};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return {a + ac * (d2 / (d2 - d6)), Feature::edge2};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)
    return {b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))), Feature::edge1};
  const double denom = 1.0 / (va + vb + vc);
  return {a + ab * (vb * denom) + ac * (vc * denom), Feature::face};
}

std::string mesh_problem(const SurfaceMesh& mesh) {
  const auto finite = [](const Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
  };
  if (mesh.triangles.empty()) return "it has no triangles";
  for (std::size_t v = 0; v < mesh.points_m.size(); ++v)
    if (!finite(mesh.points_m[v]))
      return fmt::format("vertex {} ({}, {}, {}) is not a finite point", v + 1, mesh.points_m[v].x,
                         mesh.points_m[v].y, mesh.points_m[v].z);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (std::uint32_t v : tri)
      if (v >= mesh.points_m.size())
        return fmt::format("triangle {} names vertex {}, of {}", t + 1, v + 1,
                           mesh.points_m.size());
    const Vec3 a = mesh.points_m[tri[0]], b = mesh.points_m[tri[1]], c = mesh.points_m[tri[2]];
    const double longest2 = std::max({norm2(b - a), norm2(c - b), norm2(a - c)});
    // Twice the area against the longest edge squared: zero for a sliver or a point.
    if (!(norm(cross(b - a, c - a)) > 1e-12 * longest2) || longest2 == 0.0)
      return fmt::format(
          "triangle {} has no area (vertices ({:g}, {:g}, {:g}), ({:g}, {:g}, {:g}), ({:g}, {:g}, "
          "{:g}))",
          t + 1, a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z);
  }
  return {};
}

namespace {

// The vertices merged where they lie within `tol` of each other: the index each one keeps.
std::vector<std::uint32_t> weld(const std::vector<Vec3>& p, double tol) {
  std::vector<std::uint32_t> order(p.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return p[a].x < p[b].x || (p[a].x == p[b].x && a < b);
  });
  std::vector<std::uint32_t> to(p.size());
  std::iota(to.begin(), to.end(), 0u);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::uint32_t a = order[k];
    if (to[a] != a) continue;
    for (std::size_t m = k + 1; m < order.size() && p[order[m]].x - p[a].x <= tol; ++m) {
      const std::uint32_t b = order[m];
      if (to[b] == b && norm2(p[b] - p[a]) <= tol * tol) to[b] = a;
    }
  }
  return to;
}

double angle_between(const Vec3& u, const Vec3& v) {
  return std::atan2(norm(cross(u, v)), dot(u, v));
}

constexpr int vertex_of(Feature f) {
  return static_cast<int>(f) - static_cast<int>(Feature::vertex0);
}
constexpr int edge_of(Feature f) {
  return static_cast<int>(f) - static_cast<int>(Feature::edge0);
}

}  // namespace

ContactMesh::ContactMesh(const SurfaceMesh& mesh, double weld_m) {
  const std::vector<std::uint32_t> to = weld(mesh.points_m, weld_m);
  std::vector<std::uint32_t> index(mesh.points_m.size(), UINT32_MAX);
  for (std::size_t v = 0; v < mesh.points_m.size(); ++v)
    if (to[v] == v) {
      index[v] = static_cast<std::uint32_t>(vertices_m_.size());
      vertices_m_.push_back(mesh.points_m[v]);
    }
  for (const auto& t : mesh.triangles) {
    std::array<std::uint32_t, 3> w{index[to[t[0]]], index[to[t[1]]], index[to[t[2]]]};
    if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) continue;  // welded into an edge
    triangles_.push_back(w);
  }
  lo_m_ = hi_m_ = vertices_m_.empty() ? Vec3{} : vertices_m_[0];
  for (const Vec3& v : vertices_m_) {
    lo_m_ = {std::min(lo_m_.x, v.x), std::min(lo_m_.y, v.y), std::min(lo_m_.z, v.z)};
    hi_m_ = {std::max(hi_m_.x, v.x), std::max(hi_m_.y, v.y), std::max(hi_m_.z, v.z)};
  }
  shortest_edge_m_ = std::numeric_limits<double>::infinity();
  for (const auto& t : triangles_) {
    const Vec3 a = vertices_m_[t[0]], b = vertices_m_[t[1]], c = vertices_m_[t[2]];
    normal_.push_back(normalized(cross(b - a, c - a)));
    shortest_edge_m_ = std::min({shortest_edge_m_, norm(b - a), norm(c - b), norm(a - c)});
  }
  build_topology();
  build_index();
}

void ContactMesh::build_topology() {
  const std::size_t nt = triangles_.size();
  vertex_normal_.assign(vertices_m_.size(), Vec3{});
  for (std::size_t f = 0; f < nt; ++f)
    for (int k = 0; k < 3; ++k) {
      const Vec3& v = vertices_m_[triangles_[f][k]];
      const Vec3& next = vertices_m_[triangles_[f][(k + 1) % 3]];
      const Vec3& prev = vertices_m_[triangles_[f][(k + 2) % 3]];
      vertex_normal_[triangles_[f][k]] += normal_[f] * angle_between(next - v, prev - v);
    }
  // Each edge's triangles, by its vertices in ascending order, and the way each runs along it.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::pair<std::uint32_t, bool>>>
      edges;
  for (std::size_t f = 0; f < nt; ++f)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = triangles_[f][k], b = triangles_[f][(k + 1) % 3];
      edges[{std::min(a, b), std::max(a, b)}].emplace_back(static_cast<std::uint32_t>(f), a < b);
    }
  edge_normal_.assign(nt, {});
  std::vector<std::uint32_t> parent(nt);
  std::iota(parent.begin(), parent.end(), 0u);
  const auto root = [&](std::uint32_t f) {
    while (parent[f] != f) f = parent[f] = parent[parent[f]];
    return f;
  };
  for (const auto& [key, faces] : edges) {
    Vec3 sum;
    for (const auto& [f, forward] : faces) sum += normal_[f];
    for (const auto& [f, forward] : faces) {
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = triangles_[f][k], b = triangles_[f][(k + 1) % 3];
        if (std::min(a, b) == key.first && std::max(a, b) == key.second) edge_normal_[f][k] = sum;
      }
      parent[root(f)] = root(faces.front().first);
    }
    if (faces.size() == 1) ++topology_.boundary_edges;
    if (faces.size() > 2) ++topology_.non_manifold_edges;
    if (faces.size() == 2 && faces[0].second == faces[1].second) ++topology_.flipped_edges;
  }
  std::vector<std::uint32_t> id(nt, UINT32_MAX);
  component_.assign(nt, 0);
  for (std::uint32_t f = 0; f < nt; ++f) {
    const std::uint32_t r = root(f);
    if (id[r] == UINT32_MAX) id[r] = static_cast<std::uint32_t>(topology_.components++);
    component_[f] = id[r];
  }
}

void ContactMesh::build_index() {
  // Cells about as many as eight per triangle, none thinner than a thousandth of the mesh.
  const Vec3 size = hi_m_ - lo_m_;
  const double extent = std::max({size.x, size.y, size.z});
  const double floor_m = 1e-3 * extent;
  const double volume =
      std::max(size.x, floor_m) * std::max(size.y, floor_m) * std::max(size.z, floor_m);
  cell_m_ = std::max(std::cbrt(volume / (8.0 * static_cast<double>(facets()))), floor_m);
  if (!(cell_m_ > 0.0)) cell_m_ = 1.0;
  for (int d = 0; d < 3; ++d) {
    const double along = d == 0 ? size.x : d == 1 ? size.y : size.z;
    cells_[d] = std::clamp(static_cast<int>(along / cell_m_) + 1, 1, 512);
  }
  const std::size_t count = static_cast<std::size_t>(cells_[0]) * cells_[1] * cells_[2];
  std::vector<std::vector<std::uint32_t>> lists(count);
  for (std::uint32_t f = 0; f < facets(); ++f) {
    const auto& t = triangles_[f];
    Vec3 lo = vertices_m_[t[0]], hi = lo;
    for (int k = 1; k < 3; ++k) {
      const Vec3& v = vertices_m_[t[k]];
      lo = {std::min(lo.x, v.x), std::min(lo.y, v.y), std::min(lo.z, v.z)};
      hi = {std::max(hi.x, v.x), std::max(hi.y, v.y), std::max(hi.z, v.z)};
    }
    const auto cell = [&](double v, double origin, int d) {
      return std::clamp(static_cast<int>((v - origin) / cell_m_), 0, cells_[d] - 1);
    };
    for (int i = cell(lo.x, lo_m_.x, 0); i <= cell(hi.x, lo_m_.x, 0); ++i)
      for (int j = cell(lo.y, lo_m_.y, 1); j <= cell(hi.y, lo_m_.y, 1); ++j)
        for (int k = cell(lo.z, lo_m_.z, 2); k <= cell(hi.z, lo_m_.z, 2); ++k)
          lists[(static_cast<std::size_t>(k) * cells_[1] + j) * cells_[0] + i].push_back(f);
  }
  cell_start_.assign(count + 1, 0);
  for (std::size_t c = 0; c < count; ++c)
    cell_start_[c + 1] = cell_start_[c] + static_cast<std::uint32_t>(lists[c].size());
  cell_facets_.reserve(cell_start_.back());
  for (const auto& l : lists) cell_facets_.insert(cell_facets_.end(), l.begin(), l.end());
}

template <class Visit>
void ContactMesh::for_each_cell_facet(const Vec3& lo, const Vec3& hi, Visit&& visit) const {
  if (hi.x < lo_m_.x || hi.y < lo_m_.y || hi.z < lo_m_.z || lo.x > hi_m_.x || lo.y > hi_m_.y ||
      lo.z > hi_m_.z)
    return;
  const auto cell = [&](double v, double origin, int d) {
    return std::clamp(static_cast<int>(std::floor((v - origin) / cell_m_)), 0, cells_[d] - 1);
  };
  for (int k = cell(lo.z, lo_m_.z, 2); k <= cell(hi.z, lo_m_.z, 2); ++k)
    for (int j = cell(lo.y, lo_m_.y, 1); j <= cell(hi.y, lo_m_.y, 1); ++j)
      for (int i = cell(lo.x, lo_m_.x, 0); i <= cell(hi.x, lo_m_.x, 0); ++i) {
        const std::size_t c = (static_cast<std::size_t>(k) * cells_[1] + j) * cells_[0] + i;
        for (std::uint32_t e = cell_start_[c]; e < cell_start_[c + 1]; ++e) visit(cell_facets_[e]);
      }
}

double ContactMesh::signed_volume_m3() const {
  double six_v = 0.0;
  for (const auto& t : triangles_)
    six_v += dot(vertices_m_[t[0]], cross(vertices_m_[t[1]], vertices_m_[t[2]]));
  return six_v / 6.0;
}

ContactMesh::FacetQuery ContactMesh::query_facet(const Vec3& x, std::uint32_t f) const {
  const auto& t = triangles_[f];
  const TrianglePoint tp =
      closest_on_triangle(x, vertices_m_[t[0]], vertices_m_[t[1]], vertices_m_[t[2]]);
  const Vec3 d = x - tp.point_m;
  const double dist = norm(d);
  FacetQuery q;
  q.feature = tp.feature;
  q.point_m = tp.point_m;
  q.facet = f;
  q.distance_m = dist;
  q.normal = dist > 0.0 ? d / dist : normal_[f];
  return q;
}

ContactMesh::FacetQuery ContactMesh::signed_query(const Vec3& x, std::uint32_t f) const {
  FacetQuery q = query_facet(x, f);
  const auto& t = triangles_[f];
  const Vec3 pseudo = q.feature == Feature::face    ? normal_[f]
                      : q.feature <= Feature::edge2 ? edge_normal_[f][edge_of(q.feature)]
                                                    : vertex_normal_[t[vertex_of(q.feature)]];
  if (q.distance_m > 0.0 && dot(x - q.point_m, pseudo) < 0.0) {
    q.distance_m = -q.distance_m;
    q.normal = -q.normal;
  }
  return q;
}

ContactMesh::FacetQuery ContactMesh::query(const Vec3& x) const {
  // The nearest facet of each part (a stirrer's pins pass through its shaft, each a closed
  // surface of its own); of those, the one that puts x deepest: inside any part is inside.
  std::vector<FacetQuery> nearest(topology_.components);
  std::vector<char> seen(topology_.components, 0);
  const auto consider = [&](std::uint32_t f) {
    const FacetQuery q = signed_query(x, f);
    const std::uint32_t c = component_[f];
    if (!seen[c] || std::abs(q.distance_m) < std::abs(nearest[c].distance_m)) nearest[c] = q;
    seen[c] = 1;
  };
  const auto best = [&] {
    FacetQuery b;
    b.distance_m = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < nearest.size(); ++c)
      if (seen[c] && nearest[c].distance_m < b.distance_m) b = nearest[c];
    return b;
  };
  // Rings of growing reach: a facet nearer than the reach lies in the cells the reach covers.
  const Vec3 outside{std::max({lo_m_.x - x.x, 0.0, x.x - hi_m_.x}),
                     std::max({lo_m_.y - x.y, 0.0, x.y - hi_m_.y}),
                     std::max({lo_m_.z - x.z, 0.0, x.z - hi_m_.z})};
  const double diagonal = norm(hi_m_ - lo_m_);
  for (double reach = norm(outside) + cell_m_; reach < norm(outside) + 2.0 * diagonal + cell_m_;
       reach *= 2.0) {
    const Vec3 r{reach, reach, reach};
    for_each_cell_facet(x - r, x + r, consider);
    const FacetQuery b = best();
    if (std::abs(b.distance_m) < reach) return b;
  }
  for (std::uint32_t f = 0; f < facets(); ++f) consider(f);
  return best();
}

void ContactMesh::facets_within(const Vec3& x, double reach_m,
                                std::vector<std::uint32_t>& out) const {
  out.clear();
  const Vec3 r{reach_m, reach_m, reach_m};
  for_each_cell_facet(x - r, x + r, [&](std::uint32_t f) { out.push_back(f); });
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  std::erase_if(out, [&](std::uint32_t f) {
    const auto& t = triangles_[f];
    return !(
        norm2(x - closest_on_triangle(x, vertices_m_[t[0]], vertices_m_[t[1]], vertices_m_[t[2]])
                      .point_m) < reach_m * reach_m);
  });
}

bool ContactMesh::feature_on(std::uint32_t f, Feature feature, std::uint32_t g) const {
  const auto& t = triangles_[f];
  const auto& u = triangles_[g];
  const auto in_g = [&](std::uint32_t v) { return v == u[0] || v == u[1] || v == u[2]; };
  if (feature == Feature::face) return false;
  if (feature <= Feature::edge2) {
    const int k = edge_of(feature);
    return in_g(t[k]) && in_g(t[(k + 1) % 3]);
  }
  return in_g(t[vertex_of(feature)]);
}

bool ContactMesh::share_vertex(std::uint32_t f, std::uint32_t g) const {
  for (std::uint32_t v : triangles_[f])
    if (v == triangles_[g][0] || v == triangles_[g][1] || v == triangles_[g][2]) return true;
  return false;
}

}  // namespace stirdem

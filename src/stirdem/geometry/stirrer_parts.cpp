// SPDX-License-Identifier: MIT
#include "stirdem/geometry/stirrer_parts.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "stirdem/core/constants.hpp"

namespace stirdem {

namespace {

// A slab over a polar grid of radius nodes i and angle nodes k: the cells (ring j between
// radius nodes j and j + 1, sector k between angle nodes k and k + 1) marked solid are
// extruded between a lower and an upper sheet, point(i, k, upper) giving each node's place.
// Every face (the sheets over solid cells, a wall wherever a solid cell meets an empty one or
// the grid's edge) is made of the grid's own nodes, so the surface is closed; each triangle
// faces away from the middle of its solid cell. `periodic`: the last sector joins the first.
struct PolarSlab {
  std::size_t radii = 0;
  std::size_t angles = 0;
  bool periodic = true;
  std::function<bool(std::size_t ring, std::size_t sector)> solid;
  std::function<Vec3(std::size_t i, std::size_t k, bool upper)> point;

  std::size_t sectors() const { return periodic ? angles : angles - 1; }
  bool solid_at(long j, long k) const {
    if (j < 0 || j + 1 >= static_cast<long>(radii)) return false;
    if (periodic) k = (k + static_cast<long>(angles)) % static_cast<long>(angles);
    if (k < 0 || k >= static_cast<long>(sectors())) return false;
    return solid(static_cast<std::size_t>(j), static_cast<std::size_t>(k));
  }

  SurfaceMesh build() const {
    SurfaceMesh m;
    auto node = [&](std::size_t i, std::size_t k, bool upper) {
      return static_cast<std::uint32_t>((upper ? radii * angles : 0) + (k % angles) * radii + i);
    };
    for (int upper = 0; upper < 2; ++upper)
      for (std::size_t k = 0; k < angles; ++k)
        for (std::size_t i = 0; i < radii; ++i) m.points_m.push_back(point(i, k, upper != 0));
    auto centre = [&](std::size_t j, std::size_t k) {
      Vec3 c{};
      for (int upper = 0; upper < 2; ++upper)
        for (std::size_t i : {j, j + 1})
          for (std::size_t q : {k, k + 1}) c += m.points_m[node(i, q, upper != 0)];
      return c * 0.125;
    };
    // A quad's two triangles, each facing away from the solid cell's middle.
    auto quad = [&](std::array<std::uint32_t, 4> v, const Vec3& inside) {
      const Vec3 middle =
          (m.points_m[v[0]] + m.points_m[v[1]] + m.points_m[v[2]] + m.points_m[v[3]]) * 0.25;
      m.add_facing(v[0], v[1], v[2], middle - inside);
      m.add_facing(v[0], v[2], v[3], middle - inside);
    };
    const long nr = static_cast<long>(radii);
    const long ns = static_cast<long>(sectors());
    for (long j = 0; j + 1 < nr; ++j)
      for (long k = 0; k < ns; ++k) {
        if (!solid_at(j, k)) continue;
        const auto i = static_cast<std::size_t>(j);
        const auto q = static_cast<std::size_t>(k);
        const Vec3 inside = centre(i, q);
        for (bool upper : {false, true})
          quad({node(i, q, upper), node(i + 1, q, upper), node(i + 1, q + 1, upper),
                node(i, q + 1, upper)},
               inside);
        // The walls this cell shares with empty neighbours: inner and outer arc, the two
        // radial sides.
        auto wall = [&](std::size_t a_i, std::size_t a_k, std::size_t b_i, std::size_t b_k) {
          quad({node(a_i, a_k, false), node(b_i, b_k, false), node(b_i, b_k, true),
                node(a_i, a_k, true)},
               inside);
        };
        if (!solid_at(j - 1, k)) wall(i, q, i, q + 1);
        if (!solid_at(j + 1, k)) wall(i + 1, q, i + 1, q + 1);
        if (!solid_at(j, k - 1)) wall(i, q, i + 1, q);
        if (!solid_at(j, k + 1)) wall(i, q + 1, i + 1, q + 1);
      }
    return m;
  }
};

}  // namespace

SurfaceMesh disc_mesh(const DiscPart& d, int segments) {
  PolarSlab slab;
  std::vector<double> radii{d.inner_radius_m, d.outer_radius_m};
  std::vector<double> angles;
  std::vector<bool> hole_sector;
  if (d.holes > 0) {
    radii = {d.inner_radius_m, d.hole_inner_radius_m, d.hole_outer_radius_m, d.outer_radius_m};
    const double period = 2.0 * pi / d.holes;
    const double land = period - d.hole_angle_rad;
    const int in_hole =
        std::max(3, static_cast<int>(std::lround(segments * d.hole_angle_rad / (2.0 * pi))));
    const int on_land = std::max(3, static_cast<int>(std::lround(segments * land / (2.0 * pi))));
    for (int h = 0; h < d.holes; ++h) {
      const double start = d.phase_rad + h * period - 0.5 * d.hole_angle_rad;
      for (int q = 0; q < in_hole; ++q) {
        angles.push_back(start + d.hole_angle_rad * q / in_hole);
        hole_sector.push_back(true);
      }
      for (int q = 0; q < on_land; ++q) {
        angles.push_back(start + d.hole_angle_rad + land * q / on_land);
        hole_sector.push_back(false);
      }
    }
  } else {
    for (int q = 0; q < std::max(3, segments); ++q) {
      angles.push_back(d.phase_rad + 2.0 * pi * q / std::max(3, segments));
      hole_sector.push_back(false);
    }
  }
  slab.radii = radii.size();
  slab.angles = angles.size();
  slab.solid = [&](std::size_t ring, std::size_t sector) {
    return !(d.holes > 0 && ring == 1 && hole_sector[sector]);
  };
  slab.point = [&](std::size_t i, std::size_t k, bool upper) {
    const double z = d.centre_z_m + (upper ? 0.5 : -0.5) * d.thickness_m;
    return Vec3{radii[i] * std::cos(angles[k]), radii[i] * std::sin(angles[k]), z};
  };
  return slab.build();
}

SurfaceMesh flight_mesh(const FlightPart& f, int segments) {
  constexpr int across = 4;
  const auto sectors =
      static_cast<std::size_t>(std::max(3.0, std::ceil(std::max(3, segments) * f.turns)));
  PolarSlab slab;
  slab.radii = across + 1;
  slab.angles = sectors + 1;
  slab.periodic = false;
  slab.solid = [](std::size_t, std::size_t) { return true; };
  slab.point = [&](std::size_t i, std::size_t k, bool upper) {
    // Descending from the start: phi turns, the blade falls pitch per turn and (right hand)
    // winds clockwise seen from above, so that rising it winds counterclockwise.
    const double phi = 2.0 * pi * f.turns * static_cast<double>(k) / static_cast<double>(sectors);
    const double r = f.inner_radius_m + (f.outer_radius_m - f.inner_radius_m) * i / across;
    const double angle = -f.hand * phi;
    const double z =
        f.start_z_m - f.pitch_m * phi / (2.0 * pi) + (upper ? 0.5 : -0.5) * f.thickness_m;
    return Vec3{r * std::cos(angle), r * std::sin(angle), z};
  };
  return slab.build();
}

}  // namespace stirdem

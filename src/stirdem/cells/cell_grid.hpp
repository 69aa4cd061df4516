// SPDX-License-Identifier: MIT
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "stirdem/core/vec3.hpp"

namespace stirdem {

// A uniform grid of cubic cells over the particles' bounding box. `build` bins the particles
// and gives the order that sorts them by cell (stable, so equal inputs give equal orders).
class CellGrid {
 public:
  // cell_size_m must be at least the largest contact search distance.
  void build(std::span<const Vec3> positions_m, double cell_size_m);

  // Particle indices sorted by cell; particles of cell c are order()[start(c) .. start(c+1)).
  std::span<const std::uint32_t> order() const { return order_; }
  std::uint32_t start(std::size_t cell) const { return cell_start_[cell]; }
  std::array<int, 3> coords_of(const Vec3& x) const;
  std::size_t index_of(const std::array<int, 3>& c) const {
    return static_cast<std::size_t>(c[0]) +
           static_cast<std::size_t>(dims_[0]) *
               (static_cast<std::size_t>(c[1]) + static_cast<std::size_t>(dims_[1]) * c[2]);
  }

  std::size_t memory_bytes() const {
    return (order_.capacity() + cell_start_.capacity() + cell_of_.capacity()) *
           sizeof(std::uint32_t);
  }

  // Calls f(cell_index) for the up to 27 cells around and including cell coordinates c.
  template <class F>
  void for_each_neighbor_cell(const std::array<int, 3>& c, F&& f) const {
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = c[2] + dz;
      if (z < 0 || z >= dims_[2]) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = c[1] + dy;
        if (y < 0 || y >= dims_[1]) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = c[0] + dx;
          if (x < 0 || x >= dims_[0]) continue;
          f(index_of({x, y, z}));
        }
      }
    }
  }

 private:
  Vec3 origin_m_;
  double cell_size_m_ = 1.0;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<std::uint32_t> order_;
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> cell_of_;
};

}  // namespace stirdem

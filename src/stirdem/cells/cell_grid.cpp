// SPDX-License-Identifier: MIT
#include "stirdem/cells/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stirdem {

std::array<int, 3> CellGrid::coords_of(const Vec3& x) const {
  auto axis = [&](double v, double o, int n) {
    return std::clamp(static_cast<int>(std::floor((v - o) / cell_size_m_)), 0, n - 1);
  };
  return {axis(x.x, origin_m_.x, dims_[0]), axis(x.y, origin_m_.y, dims_[1]),
          axis(x.z, origin_m_.z, dims_[2])};
}

void CellGrid::build(std::span<const Vec3> positions_m, double cell_size_m) {
  const std::size_t n = positions_m.size();
  constexpr double inf = std::numeric_limits<double>::infinity();
  Vec3 lo{inf, inf, inf};
  Vec3 hi{-inf, -inf, -inf};
  for (const Vec3& p : positions_m) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  if (n == 0) lo = hi = Vec3{};
  origin_m_ = lo;
  // Grow the cells if the box is so sparse that empty cells would outnumber the particles
  // many times over (a particle that flew far away).
  const double max_cells = std::max<double>(64.0 * static_cast<double>(n), 4096.0);
  cell_size_m_ = cell_size_m;
  for (;;) {
    for (int a = 0; a < 3; ++a) {
      const double extent = a == 0 ? hi.x - lo.x : (a == 1 ? hi.y - lo.y : hi.z - lo.z);
      dims_[a] = std::max(1, static_cast<int>(std::floor(extent / cell_size_m_)) + 1);
    }
    if (static_cast<double>(dims_[0]) * dims_[1] * dims_[2] <= max_cells) break;
    cell_size_m_ *= 1.5;
  }
  const std::size_t cells = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  cell_of_.resize(n);
  cell_start_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell_of_[i] = static_cast<std::uint32_t>(index_of(coords_of(positions_m[i])));
    ++cell_start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  order_.resize(n);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
}

}  // namespace stirdem

// SPDX-License-Identifier: MIT
#include "stirdem/dynamics/swirl_table.hpp"

#include <algorithm>
#include <utility>

namespace stirdem {

SwirlTable::SwirlTable(std::vector<double> r_m, std::vector<double> z_m, std::vector<double> u_m_s)
    : r_m_(std::move(r_m)), z_m_(std::move(z_m)), u_m_s_(std::move(u_m_s)) {}

namespace {

// The cell [nodes[k], nodes[k + 1]] holding x and x's fraction t across it, held to [0, 1].
std::pair<std::size_t, double> cell_of(const std::vector<double>& nodes, double x) {
  const auto upper = std::upper_bound(nodes.begin() + 1, nodes.end() - 1, x);
  const auto k = static_cast<std::size_t>(upper - nodes.begin()) - 1;
  const double t = (x - nodes[k]) / (nodes[k + 1] - nodes[k]);
  return {k, std::clamp(t, 0.0, 1.0)};
}

}  // namespace

SwirlTable::Sample SwirlTable::at(double r_m, double z_m) const {
  const auto [i, s] = cell_of(r_m_, r_m);
  const auto [j, t] = cell_of(z_m_, z_m);
  const std::size_t nz = z_m_.size();
  auto u = [&](std::size_t a, std::size_t b) { return u_m_s_[a * nz + b]; };
  const double inner = (1.0 - t) * u(i, j) + t * u(i, j + 1);
  const double outer = (1.0 - t) * u(i + 1, j) + t * u(i + 1, j + 1);
  const bool inside = r_m > r_m_.front() && r_m < r_m_.back();
  return {(1.0 - s) * inner + s * outer, inside ? (outer - inner) / (r_m_[i + 1] - r_m_[i]) : 0.0};
}

}  // namespace stirdem

// SPDX-License-Identifier: MIT
#include "stirdem/fluid/drag_exchange.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace stirdem {

void set_implicit_drag(const BeadField& field, std::span<const Vec3> position_m,
                       std::span<const Vec3> velocity_m_s, std::span<const double> beta_N_s_m,
                       AnnulusFlow& flow) {
  const AnnulusGrid& g = flow.grid();
  const std::size_t n = position_m.size(), faces = static_cast<std::size_t>(g.face_count());
  if (velocity_m_s.size() != n || beta_N_s_m.size() != n)
    throw std::invalid_argument("set_implicit_drag: one velocity and beta per bead");
  std::vector<Vec3> weight(n), momentum(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3& x = position_m[k];
    const double r = std::hypot(x.x, x.y);
    const double c = r > 0.0 ? 1.0 / r : 0.0;
    // (Along e_r, e_theta and e_z at the bead: each face's component takes its own.)
    const Vec3 e_r{x.x * c, x.y * c, 0.0}, e_theta{-x.y * c, x.x * c, 0.0};
    weight[k] = (e_r + e_theta + Vec3{0.0, 0.0, 1.0}) * beta_N_s_m[k];
    momentum[k] = velocity_m_s[k] * beta_N_s_m[k];
  }
  // (Spread as reactions: minus the beads' sums.)
  std::vector<double> beta_sum(faces, 0.0), beta_velocity(faces, 0.0);
  field.add_reaction_forces_N(weight, beta_sum);
  field.add_reaction_forces_N(momentum, beta_velocity);
  for (int f = 0; f < g.face_count(); ++f) {
    const auto s = static_cast<std::size_t>(f);
    const double b = -beta_sum[s];
    const bool none = g.is_wall_face(f) || !(b > 0.0);
    flow.drag_1_s()[s] = none ? 0.0 : b / flow.face_mass_kg(f);
    flow.drag_target_m_s()[s] = none ? 0.0 : -beta_velocity[s] / b;
  }
}

void set_exchange_source(std::span<const double> correction_N_s, double interval_s,
                         AnnulusFlow& flow) {
  const AnnulusGrid& g = flow.grid();
  if (correction_N_s.size() != static_cast<std::size_t>(g.face_count()) || !(interval_s > 0.0))
    throw std::invalid_argument("set_exchange_source: one value per face, an interval > 0");
  for (int f = 0; f < g.face_count(); ++f) {
    const auto s = static_cast<std::size_t>(f);
    flow.source_m_s2()[s] =
        g.is_wall_face(f) ? 0.0 : correction_N_s[s] / (flow.face_mass_kg(f) * interval_s);
  }
}

}  // namespace stirdem

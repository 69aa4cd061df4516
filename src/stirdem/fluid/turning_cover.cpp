// SPDX-License-Identifier: MIT
#include "stirdem/fluid/turning_cover.hpp"

#include <cmath>

namespace stirdem {

TurningCover::TurningCover(const AnnulusGrid& grid, const SignedDistance& at_zero_m,
                           int refinement_levels)
    : grid_(grid),
      zero_(cover_faces(
          grid, at_zero_m, [](const Vec3&) { return Vec3{}; }, refinement_levels)) {}

FaceCover TurningCover::at(double angle_rad, double omega_rad_s) const {
  const double cells = angle_rad / grid_.dtheta_rad();
  const double whole = std::floor(cells);
  const double blend = cells - whole;  // of the next cell back, in [0, 1)
  const int shift = grid_.wrap_theta(static_cast<int>(std::fmod(whole, grid_.ntheta())));
  FaceCover out;
  out.covered_fraction.assign(zero_.covered_fraction.size(), 0.0);
  out.body_velocity_m_s.assign(zero_.covered_fraction.size(), 0.0);
  const auto moved = [&](const FaceIndex& f, int back) {
    const int j = f.j - shift - back;
    switch (f.kind) {
      case FaceKind::r:
        return grid_.r_face(f.i, j, f.k);
      case FaceKind::theta:
        return grid_.theta_face(f.i, j, f.k);
      case FaceKind::z:
        break;
    }
    return grid_.z_face(f.i, j, f.k);
  };
  for (int id = 0; id < grid_.face_count(); ++id) {
    const FaceIndex f = grid_.face_index(id);
    const double fraction = (1.0 - blend) * zero_.covered_fraction[moved(f, 0)] +
                            blend * zero_.covered_fraction[moved(f, 1)];
    out.covered_fraction[id] = fraction;
    // omega x r along the face: omega r on a theta-face, at its radius (the cell centre's).
    if (fraction > 0.0 && f.kind == FaceKind::theta)
      out.body_velocity_m_s[id] = omega_rad_s * grid_.r_centre_m(f.i);
  }
  return out;
}

}  // namespace stirdem

// SPDX-License-Identifier: MIT
#include "stirdem/fluid/solid_cover.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace stirdem {

namespace {

// The smoothed step's ramp: the finest sub-box's largest edge, so that along each axis the
// samples' ramps add up to a linear function of the surface's position (the samples' hats
// are a partition of unity), which takes out the noise of where the surface falls between
// them.
double covered(double d_m, double ramp_m) {
  return std::clamp(0.5 - d_m / ramp_m, 0.0, 1.0);
}

double box_volume_m3(const FaceBox& b) {
  // The integral of r dr dtheta dz over the box.
  return 0.5 * (b.r_lo_m + b.r_hi_m) * (b.r_hi_m - b.r_lo_m) * (b.theta_hi_rad - b.theta_lo_rad) *
         (b.z_hi_m - b.z_lo_m);
}

// An upper bound on the distance from the box's centre to any of its points: for points
// dr, dtheta, dz away, |x - c|^2 = dr^2 + 2 r r_c (1 - cos dtheta) + dz^2
// <= dr^2 + r r_c dtheta^2 + dz^2 (1 - cos x <= x^2 / 2).
double box_reach_m(const FaceBox& b) {
  const double a = 0.5 * (b.r_hi_m - b.r_lo_m);
  const double t = 0.5 * (b.theta_hi_rad - b.theta_lo_rad);
  const double c = 0.5 * (b.z_hi_m - b.z_lo_m);
  const double r_c = 0.5 * (b.r_lo_m + b.r_hi_m);
  return std::sqrt(a * a + (r_c + a) * r_c * t * t + c * c);
}

// The covered volume of a box: at the finest level the smoothed step at its centre times its
// volume; above it, decided by one query where the surface cannot come within the ramp of
// any of its points (|grad d| <= 1), else the sum over its eight halves. The same as sampling
// every finest sub-box, at the cost of those near the surface.
double covered_volume_m3(const FaceBox& b, const SignedDistance& signed_distance_m, int levels_left,
                         double ramp_m) {
  const CylindricalPoint centre{0.5 * (b.r_lo_m + b.r_hi_m),
                                0.5 * (b.theta_lo_rad + b.theta_hi_rad),
                                0.5 * (b.z_lo_m + b.z_hi_m)};
  const double d_m = signed_distance_m(to_cartesian(centre));
  if (levels_left == 0) return covered(d_m, ramp_m) * box_volume_m3(b);
  const double margin_m = box_reach_m(b) + 0.5 * ramp_m;
  if (d_m >= margin_m) return 0.0;
  if (d_m <= -margin_m) return box_volume_m3(b);
  double sum_m3 = 0.0;
  for (int half = 0; half < 8; ++half) {
    FaceBox h = b;
    ((half & 1) ? h.r_lo_m : h.r_hi_m) = centre.r_m;
    ((half & 2) ? h.theta_lo_rad : h.theta_hi_rad) = centre.theta_rad;
    ((half & 4) ? h.z_lo_m : h.z_hi_m) = centre.z_m;
    sum_m3 += covered_volume_m3(h, signed_distance_m, levels_left - 1, ramp_m);
  }
  return sum_m3;
}

double box_fraction(const FaceBox& b, const SignedDistance& signed_distance_m, int levels) {
  const double n = std::ldexp(1.0, levels);  // sub-boxes per direction
  const double ramp_m =
      std::max({(b.r_hi_m - b.r_lo_m) / n, b.r_hi_m * (b.theta_hi_rad - b.theta_lo_rad) / n,
                (b.z_hi_m - b.z_lo_m) / n});
  return covered_volume_m3(b, signed_distance_m, levels, ramp_m) / box_volume_m3(b);
}

}  // namespace

FaceBox face_box(const AnnulusGrid& g, int face) {
  const FaceIndex f = g.face_index(face);
  FaceBox b{g.r_face_m(f.i),           g.r_face_m(f.i + 1), g.theta_face_rad(f.j),
            g.theta_face_rad(f.j + 1), g.z_face_m(f.k),     g.z_face_m(f.k + 1)};
  switch (f.kind) {
    case FaceKind::r:
      b.r_lo_m = std::max(g.r_inner_m(), g.r_face_m(f.i) - 0.5 * g.dr_m());
      b.r_hi_m = std::min(g.r_outer_m(), g.r_face_m(f.i) + 0.5 * g.dr_m());
      break;
    case FaceKind::theta:
      b.theta_lo_rad = g.theta_face_rad(f.j) - 0.5 * g.dtheta_rad();
      b.theta_hi_rad = g.theta_face_rad(f.j) + 0.5 * g.dtheta_rad();
      break;
    case FaceKind::z:
      b.z_lo_m = std::max(0.0, g.z_face_m(f.k) - 0.5 * g.dz_m());
      b.z_hi_m = std::min(g.height_m(), g.z_face_m(f.k) + 0.5 * g.dz_m());
      break;
  }
  return b;
}

Vec3 face_direction(const AnnulusGrid& g, int face) {
  const FaceIndex f = g.face_index(face);
  const double theta = g.face_centre(face).theta_rad;
  switch (f.kind) {
    case FaceKind::r:
      return {std::cos(theta), std::sin(theta), 0.0};
    case FaceKind::theta:
      return {-std::sin(theta), std::cos(theta), 0.0};
    case FaceKind::z:
      break;
  }
  return {0.0, 0.0, 1.0};
}

FaceCover cover_faces(const AnnulusGrid& grid, const SignedDistance& signed_distance_m,
                      const BodyVelocity& velocity_m_s, int refinement_levels) {
  if (refinement_levels < 0 || refinement_levels > 10) {
    throw std::invalid_argument("cover_faces: refinement_levels must be in 0..10");
  }
  FaceCover cover;
  cover.covered_fraction.assign(grid.face_count(), 0.0);
  cover.body_velocity_m_s.assign(grid.face_count(), 0.0);
  for (int f = 0; f < grid.face_count(); ++f) {
    const double fraction = box_fraction(face_box(grid, f), signed_distance_m, refinement_levels);
    cover.covered_fraction[f] = fraction;
    if (fraction > 0.0) {
      const Vec3 x = to_cartesian(grid.face_centre(f));
      cover.body_velocity_m_s[f] = dot(velocity_m_s(x), face_direction(grid, f));
    }
  }
  return cover;
}

void set_penalisation(const FaceCover& cover, double tau_s, AnnulusFlow& flow) {
  const std::size_t n = flow.penal_1_s().size();
  if (!(tau_s > 0.0) || cover.covered_fraction.size() != n || cover.body_velocity_m_s.size() != n) {
    throw std::invalid_argument("set_penalisation: need tau > 0 and a cover of the flow's grid");
  }
  for (std::size_t f = 0; f < n; ++f) {
    flow.penal_1_s()[f] = cover.covered_fraction[f] / tau_s;
    flow.penal_target_m_s()[f] = cover.body_velocity_m_s[f];
  }
}

}  // namespace stirdem

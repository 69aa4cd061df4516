// SPDX-License-Identifier: MIT
// The faces' cover by a solid: a pin along r thinner than a cell covers its volume on each
// component's faces within the sampling's curvature error, and every face it passes through;
// nothing covers nothing; the target is the turning body's omega x r at the face's centre;
// and the penalisation is the cover over tau.

#include "stirdem/fluid/solid_cover.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "stirdem/core/constants.hpp"

namespace stirdem {
namespace {

// Cells of about 6.4 x 6.25 mm in r and z, 3.9 to 9.2 mm of arc along the pin.
AnnulusGrid mill_grid() {
  return AnnulusGrid({0.013, 0.090, 0.100, 12, 48, 16});
}

// A stirrer's pin: a cylinder of radius rho along the radial direction at theta0, height z0,
// from r = a to r = b (flat ends), its exact signed distance (Quilez's capped cylinder).
struct RadialPin {
  double theta0_rad, z0_m, a_m, b_m, rho_m;
  double signed_distance_m(const Vec3& x) const {
    const Vec3 axis{std::cos(theta0_rad), std::sin(theta0_rad), 0.0};
    const Vec3 p{x.x, x.y, x.z - z0_m};
    const double t = dot(p, axis);
    const double across = norm(p - axis * t) - rho_m;
    const double along = std::abs(t - 0.5 * (a_m + b_m)) - 0.5 * (b_m - a_m);
    const double out_x = std::max(across, 0.0), out_y = std::max(along, 0.0);
    return std::min(std::max(across, along), 0.0) + std::hypot(out_x, out_y);
  }
  double volume_m3() const { return pi * rho_m * rho_m * (b_m - a_m); }
};

Vec3 at_rest(const Vec3&) {
  return {};
}

// The covered volume on each component's faces: sum of fraction times face volume.
void covered_per_kind(const AnnulusGrid& g, const FaceCover& c, double out_m3[3]) {
  out_m3[0] = out_m3[1] = out_m3[2] = 0.0;
  for (int f = 0; f < g.face_count(); ++f) {
    out_m3[static_cast<int>(g.face_index(f).kind)] += c.covered_fraction[f] * g.face_volume_m3(f);
  }
}

TEST(SolidCover, CoversAThinRadialPinsVolumeWithinTheSamplingsCurvatureError) {
  const AnnulusGrid g = mill_grid();
  // A third of a cell across, clear of the walls.
  const RadialPin pin{0.7, 0.043, 0.030, 0.070, g.dr_m() / 6.0};
  const FaceCover c = cover_faces(
      g, [&](const Vec3& x) { return pin.signed_distance_m(x); }, at_rest);
  // The smoothed step's ramp w is at most the finest sub-box's largest edge, the arc at the
  // pin's outer end the largest; the side's error w^2 / (12 rho^2) of the volume, twice that
  // allowed for the ends' rims.
  const double n = std::ldexp(1.0, kCoverRefinementLevels);
  const double w_m = std::max({g.dr_m(), g.dz_m(), (pin.b_m + g.dr_m()) * g.dtheta_rad()}) / n;
  const double tolerance = 2.0 * w_m * w_m / (12.0 * pin.rho_m * pin.rho_m);
  ASSERT_LT(tolerance, 0.1);
  double covered_m3[3];
  covered_per_kind(g, c, covered_m3);
  for (double v : covered_m3) EXPECT_NEAR(v / pin.volume_m3(), 1.0, tolerance);
}

TEST(SolidCover, CoversEveryFaceAThinPinPassesThrough) {
  const AnnulusGrid g = mill_grid();
  const RadialPin pin{2.0, 0.061, 0.020, 0.080, g.dr_m() / 6.0};
  const FaceCover c = cover_faces(
      g, [&](const Vec3& x) { return pin.signed_distance_m(x); }, at_rest);
  // Along the axis, the theta-face whose control volume holds the point (theta-faces at
  // j dtheta, their volumes half a cell either side).
  for (double r = pin.a_m + 1e-4; r < pin.b_m; r += 1e-3) {
    const int i = static_cast<int>((r - g.r_inner_m()) / g.dr_m());
    const int j = static_cast<int>(std::lround(pin.theta0_rad / g.dtheta_rad()));
    const int k = static_cast<int>(pin.z0_m / g.dz_m());
    EXPECT_GT(c.covered_fraction[g.theta_face(i, j, k)], 0.0) << "r = " << r;
  }
}

TEST(SolidCover, GivesNoCoverForABodyOutsideTheChamber) {
  const AnnulusGrid g = mill_grid();
  // A ball of 1 cm above the top.
  const Vec3 centre{0.05, 0.0, g.height_m() + 0.02};
  const FaceCover c = cover_faces(
      g, [&](const Vec3& x) { return norm(x - centre) - 0.01; }, at_rest);
  for (int f = 0; f < g.face_count(); ++f) {
    EXPECT_EQ(c.covered_fraction[f], 0.0);
    EXPECT_EQ(c.body_velocity_m_s[f], 0.0);
  }
}

TEST(SolidCover, CoversAllOfEveryFaceInsideABodyFillingTheChamber) {
  const AnnulusGrid g({0.013, 0.030, 0.020, 3, 12, 3});
  const FaceCover c = cover_faces(
      g, [](const Vec3&) { return -1.0; }, at_rest);
  for (int f = 0; f < g.face_count(); ++f) EXPECT_DOUBLE_EQ(c.covered_fraction[f], 1.0);
}

TEST(SolidCover, TargetsTheTurningBodysOmegaCrossRAtTheFaceCentre) {
  const AnnulusGrid g = mill_grid();
  const RadialPin pin{4.0, 0.050, 0.020, 0.085, g.dr_m() / 2.0};
  const Vec3 omega_rad_s{0.0, 0.0, 30.0};
  const FaceCover c = cover_faces(
      g, [&](const Vec3& x) { return pin.signed_distance_m(x); },
      [&](const Vec3& x) { return cross(omega_rad_s, x); });
  int covered_faces = 0;
  for (int f = 0; f < g.face_count(); ++f) {
    if (c.covered_fraction[f] == 0.0) continue;
    ++covered_faces;
    const CylindricalPoint p = g.face_centre(f);
    const bool theta = g.face_index(f).kind == FaceKind::theta;
    const double expected_m_s = theta ? omega_rad_s.z * p.r_m : 0.0;
    EXPECT_NEAR(c.body_velocity_m_s[f], expected_m_s, 1e-12 * omega_rad_s.z * g.r_outer_m());
  }
  EXPECT_GT(covered_faces, 0);
}

TEST(SolidCover, SetsThePenalisationToTheCoverOverTau) {
  const AnnulusGrid g({0.013, 0.030, 0.020, 3, 12, 3});
  AnnulusFlow flow(g, AnnulusFlowSpec{});
  const RadialPin pin{1.0, 0.010, 0.015, 0.028, 0.002};
  const FaceCover c = cover_faces(
      g, [&](const Vec3& x) { return pin.signed_distance_m(x); },
      [](const Vec3& x) {
        return cross(Vec3{0.0, 0.0, 5.0}, x);
      });
  const double tau_s = penalisation_time_s(1e-3);
  set_penalisation(c, tau_s, flow);
  for (int f = 0; f < g.face_count(); ++f) {
    EXPECT_EQ(flow.penal_1_s()[f], c.covered_fraction[f] / tau_s);
    EXPECT_EQ(flow.penal_target_m_s()[f], c.body_velocity_m_s[f]);
  }
  EXPECT_THROW(set_penalisation(c, 0.0, flow), std::invalid_argument);
}

}  // namespace
}  // namespace stirdem

// SPDX-License-Identifier: MIT
// A turning body's cover, sampled once and turned: by whole cells it is the cover sampled there,
// between them a blend that keeps the covered volume; its velocity is omega r along theta.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "stirdem/fluid/turning_cover.hpp"

namespace stirdem {
namespace {

const AnnulusGrid kGrid({0.013, 0.090, 0.100, 8, 32, 10});

// Two pins through the axis (a third of a cell across), at heights 0.03 and 0.07 m, the second
// turned by 60 degrees: the body turned by `angle` about +z.
SignedDistance pins(double angle) {
  return [angle](const Vec3& x) {
    double d = 1e9;
    for (int k = 0; k < 2; ++k) {
      const double a = angle + k * pi / 3.0;
      const Vec3 axis{std::cos(a), std::sin(a), 0.0};
      const Vec3 rel{x.x, x.y, x.z - (0.03 + 0.04 * k)};
      const double along = std::clamp(dot(rel, axis), -0.08, 0.08);
      d = std::min(d, norm(rel - axis * along) - 0.004);
    }
    return d;
  };
}

double covered_volume_m3(const FaceCover& c, FaceKind kind) {
  double v = 0.0;
  for (int f = 0; f < kGrid.face_count(); ++f)
    if (kGrid.face_index(f).kind == kind) v += c.covered_fraction[f] * kGrid.face_volume_m3(f);
  return v;
}

TEST(TurningCover, TurnedByWholeCellsIsTheCoverSampledThere) {
  const TurningCover turning(kGrid, pins(0.0));
  const double omega = 42.3;
  for (const int cells : {3, 17, 32 + 5}) {
    const double angle = cells * kGrid.dtheta_rad();
    const FaceCover turned = turning.at(angle, omega);
    const FaceCover sampled = cover_faces(kGrid, pins(angle), [omega](const Vec3& x) {
      return Vec3{-omega * x.y, omega * x.x, 0};
    });
    double largest = 0.0;
    for (int f = 0; f < kGrid.face_count(); ++f) {
      EXPECT_NEAR(turned.covered_fraction[f], sampled.covered_fraction[f], 1e-9)
          << cells << " " << f;
      if (turned.covered_fraction[f] > 1e-9 && sampled.covered_fraction[f] > 1e-9) {
        EXPECT_NEAR(turned.body_velocity_m_s[f], sampled.body_velocity_m_s[f], 1e-12) << f;
      }
      largest = std::max(largest, turned.covered_fraction[f]);
    }
    EXPECT_GT(largest, 0.1);  // (the pins are there)
  }
}

TEST(TurningCover, BetweenWholeCellsItBlendsAndKeepsTheCoveredVolume) {
  const TurningCover turning(kGrid, pins(0.0));
  const FaceCover a = turning.at(4 * kGrid.dtheta_rad(), 1.0);
  const FaceCover b = turning.at(5 * kGrid.dtheta_rad(), 1.0);
  const FaceCover half = turning.at(4.5 * kGrid.dtheta_rad(), 1.0);
  for (int f = 0; f < kGrid.face_count(); ++f)
    EXPECT_NEAR(half.covered_fraction[f], 0.5 * (a.covered_fraction[f] + b.covered_fraction[f]),
                1e-15);
  for (const FaceKind kind : {FaceKind::r, FaceKind::theta, FaceKind::z}) {
    const double zero = covered_volume_m3(turning.at_zero(), kind);
    EXPECT_GT(zero, 0.0);
    EXPECT_NEAR(covered_volume_m3(half, kind), zero, 1e-12 * zero);
    EXPECT_NEAR(covered_volume_m3(turning.at(-2.7, 1.0), kind), zero, 1e-12 * zero);
  }
}

TEST(TurningCover, ItsVelocityIsTheTurningsAlongThetaOnly) {
  const TurningCover turning(kGrid, pins(0.0));
  const FaceCover c = turning.at(0.3, 10.0);
  for (int f = 0; f < kGrid.face_count(); ++f) {
    const FaceIndex i = kGrid.face_index(f);
    if (c.covered_fraction[f] == 0.0 || i.kind != FaceKind::theta) {
      EXPECT_EQ(c.body_velocity_m_s[f], 0.0);
    } else {
      EXPECT_DOUBLE_EQ(c.body_velocity_m_s[f], 10.0 * kGrid.r_centre_m(i.i));
    }
  }
}

}  // namespace
}  // namespace stirdem

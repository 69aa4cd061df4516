// SPDX-License-Identifier: MIT
#include "stirdem/geometry/stirrer_parts.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "stirdem/core/constants.hpp"
#include "stirdem/geometry/contact_mesh.hpp"

namespace stirdem {
namespace {

// The area of the polygonal annulus sector between radii a < b spanning `sectors` chords of
// `angle` each: what a polar grid of straight chords covers.
double chord_area(double a, double b, double angle, int sectors) {
  return 0.5 * (b * b - a * a) * std::sin(angle) * sectors;
}

void expect_closed_and_out(const ContactMesh& m) {
  EXPECT_TRUE(m.topology().closed());
  EXPECT_EQ(m.topology().flipped_edges, 0u);
  EXPECT_EQ(m.topology().components, 1u);
  EXPECT_GT(m.signed_volume_m3(), 0.0);
}

TEST(DiscPart, IsAClosedSlabOfTheChordedAnnulus) {
  const DiscPart d{0.01, 0.05, 0.004, 0.2, 0, 0, 0, 0, 0.3};
  const ContactMesh m(disc_mesh(d, 60));
  expect_closed_and_out(m);
  EXPECT_NEAR(m.signed_volume_m3(), 0.004 * chord_area(0.01, 0.05, 2 * pi / 60, 60), 1e-15);
  EXPECT_NEAR(m.lo_m().z, 0.198, 1e-15);
  EXPECT_NEAR(m.hi_m().z, 0.202, 1e-15);
  // A point above the face is outside by its height; one in the slab, inside.
  EXPECT_NEAR(m.query({0.03, 0.0, 0.21}).distance_m, 0.008, 1e-12);
  EXPECT_NEAR(m.query({0.03, 0.0, 0.2005}).distance_m, -0.0015, 1e-12);
}

TEST(DiscPart, HolesGoThroughIt) {
  // Four kidney slots 40 degrees wide between 20 and 40 mm, the first centred on +x.
  const DiscPart d{0.01, 0.05, 0.004, 0.0, 4, 0.02, 0.04, 40 * pi / 180, 0.0};
  const ContactMesh m(disc_mesh(d, 72));
  expect_closed_and_out(m);
  // 72 segments: 8 in each hole (40 deg), 10 on each land (50 deg).
  const double disc = chord_area(0.01, 0.05, 5 * pi / 180, 72);
  const double holes = chord_area(0.02, 0.04, 5 * pi / 180, 4 * 8);
  EXPECT_NEAR(m.signed_volume_m3(), 0.004 * (disc - holes), 1e-15);
  // The slot's middle is open: outside the disc, nearest to the outer arc's chords next to +x
  // (10 mm away on the circle, 10 cos 2.5 deg mm on the chords; the inner arc's chords bow
  // away, the radial sides are 0.03 sin 20 deg away).
  EXPECT_NEAR(m.query({0.03, 0.0, 0.0}).distance_m, 0.01 * std::cos(2.5 * pi / 180), 1e-12);
  // Between slots the disc is solid.
  EXPECT_LT(m.query({0.03 * std::cos(pi / 4), 0.03 * std::sin(pi / 4), 0.0}).distance_m, 0.0);
  // A bead falling along the axis of a slot's middle passes through; beside it, it lands.
  EXPECT_GT(m.query({0.03, 0.0, 0.003}).distance_m, 0.004);
  EXPECT_NEAR(m.query({0.03 * std::cos(pi / 4), 0.03 * std::sin(pi / 4), 0.003}).distance_m, 0.001,
              1e-12);
}

TEST(FlightPart, IsAClosedHelicalBladeOfTheChordedAnnulusPerTurn) {
  // The blade's upper and lower sheets are one surface shifted by the thickness along the axis,
  // so the volume between them is the thickness times the swept chorded annulus, exactly.
  for (int hand : {1, -1}) {
    const FlightPart f{0.02, 0.1, 0.01, 0.5, 0.12, 2.5, hand};
    const ContactMesh m(flight_mesh(f, 64));
    expect_closed_and_out(m);
    EXPECT_NEAR(m.signed_volume_m3(), 0.01 * chord_area(0.02, 0.1, 2 * pi / 64, 160), 1e-14);
    EXPECT_NEAR(m.hi_m().z, 0.505, 1e-15);
    EXPECT_NEAR(m.lo_m().z, 0.5 - 2.5 * 0.12 - 0.005, 1e-15);
    // Its hand: a quarter turn down from the start, the blade is at -y (right) or +y (left),
    // at a quarter pitch below the start.
    // (Half the thickness along the axis is half of it times cos(slope) across the blade.)
    const double slope = std::atan(0.12 / (2 * pi * 0.06));
    const Vec3 at{0.0, -hand * 0.06, 0.5 - 0.03};
    EXPECT_NEAR(m.query(at).distance_m, -0.005 * std::cos(slope), 5e-5);
    EXPECT_GT(m.query({0.0, hand * 0.06, 0.5 - 0.03}).distance_m, 0.02);
  }
}

}  // namespace
}  // namespace stirdem

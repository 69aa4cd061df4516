// SPDX-License-Identifier: MIT
// The pin stirrer builder and its validation.

#include <gtest/gtest.h>

#include <cmath>

#include "stirdem/core/constants.hpp"
#include "stirdem/geometry/pin_mill.hpp"

namespace stirdem {
namespace {

PinMill lab_mill() {
  PinMill m;
  m.chamber_diameter_m = 0.180;
  m.chamber_height_m = 0.224;
  m.shaft_diameter_m = 0.026;
  m.shaft_length_m = 0.186;
  m.pin_count = 4;
  m.pin_diameter_m = 0.017;
  m.pin_length_m = 0.120;
  m.first_pin_from_top_m = 0.08325;
  m.pin_spacing_m = 0.0245;
  m.pin_phase_rad = pi / 2;
  m.speed_rpm = 404;
  return m;
}

TEST(PinMill, LabMillShapesAndTipSpeed) {
  const PinMill m = lab_mill();
  EXPECT_EQ(pin_mill_problem(m), "");
  EXPECT_NEAR(m.tip_speed_m_s(), 404 * 2 * pi / 60 * 0.06, 1e-12);  // about 2.5 m/s
  EXPECT_NEAR(m.chamber_volume_m3() * 1e6, 5700.0, 5.0);            // pi 0.09^2 0.224
  const MillGeometry g = build_pin_mill(m);
  ASSERT_EQ(g.shapes.size(), 3u + 1u + 4u);  // wall, floor, lid, shaft, 4 pins
  // Pin k: centre on the axis at depth 0.08325 + k 0.0245, along the angle k 90 degrees.
  for (int k = 0; k < 4; ++k) {
    const auto& pin = std::get<FiniteCylinder>(g.shapes[4 + k].geometry);
    const Vec3 centre = (pin.start_m + pin.end_m) * 0.5;
    EXPECT_NEAR(centre.z, 0.224 - 0.08325 - k * 0.0245, 1e-12);
    EXPECT_NEAR(norm(pin.end_m - pin.start_m), 0.120, 1e-12);
    const Vec3 dir = normalized(pin.end_m - pin.start_m);
    EXPECT_NEAR(dir.x, std::cos(k * pi / 2), 1e-12);
    EXPECT_NEAR(dir.y, std::sin(k * pi / 2), 1e-12);
    EXPECT_EQ(g.shapes[4 + k].group, g.stirrer_group);
  }
  EXPECT_NEAR(g.groups[0].angular_speed_rad_s, 404 * 2 * pi / 60, 1e-12);
}

TEST(PinMill, ValidationNamesTheProblem) {
  PinMill m = lab_mill();
  m.pin_length_m = 0.180;
  EXPECT_NE(pin_mill_problem(m).find("the pins hit the chamber wall"), std::string::npos);
  m = lab_mill();
  m.pin_spacing_m = 0.010;
  EXPECT_NE(pin_mill_problem(m).find("the pins hit each other"), std::string::npos);
  m = lab_mill();
  m.shaft_length_m = 0.3;
  EXPECT_NE(pin_mill_problem(m).find("longer than the chamber"), std::string::npos);
  m = lab_mill();
  m.pin_count = 5;  // the 5th pin reaches below the end of the shaft
  EXPECT_NE(pin_mill_problem(m).find("pin 5"), std::string::npos);
}

}  // namespace
}  // namespace stirdem

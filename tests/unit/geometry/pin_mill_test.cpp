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

TEST(PinMill, CounterPinsInTheWall) {
  PinMill m = lab_mill();
  m.counter_pin_rows = 3;
  m.counter_pins_per_row = 4;
  m.counter_pin_diameter_m = 0.006;
  m.counter_pin_length_m = 0.025;
  m.counter_pin_first_from_top_m = 0.0955;
  m.counter_pin_spacing_m = 0.0245;
  m.counter_pin_phase_rad = pi / 4;
  EXPECT_EQ(pin_mill_problem(m), "");
  const MillGeometry g = build_pin_mill(m);
  ASSERT_EQ(g.shapes.size(), 3u + 12u + 1u + 4u);
  // Row 2's third counter-pin: static, at 0.224 - 0.12 m, at 45 + 180 degrees, from 25 mm in
  // front of the wall into it.
  const Shape& cp = g.shapes[3 + 4 + 2];
  EXPECT_EQ(cp.name, "counter_pin2_3");
  EXPECT_EQ(cp.group, -1);
  const auto& c = std::get<FiniteCylinder>(cp.geometry);
  EXPECT_NEAR(c.start_m.z, 0.224 - 0.12, 1e-12);
  EXPECT_NEAR(std::hypot(c.start_m.x, c.start_m.y), 0.09 - 0.025, 1e-12);
  EXPECT_NEAR(std::atan2(c.start_m.y, c.start_m.x), -0.75 * pi, 1e-12);
  EXPECT_NEAR(c.radius_m, 0.003, 1e-15);
  EXPECT_NEAR(m.free_volume_m3(),
              m.chamber_volume_m3() - m.stirrer_volume_m3() - 12 * pi * 0.003 * 0.003 * 0.025,
              1e-15);
  // At a stirrer pin's height, a counter-pin must end outside the pins' sweep.
  PinMill clash = m;
  clash.counter_pin_first_from_top_m = 0.08325;
  clash.counter_pin_length_m = 0.035;  // (ends 55 mm from the axis)
  EXPECT_NE(pin_mill_problem(clash).find("counter-pin row 1 hits stirrer pin 1"),
            std::string::npos);
  clash.counter_pin_length_m = 0.02;  // (ends 70 mm from the axis, outside the 60.6 mm sweep)
  EXPECT_EQ(pin_mill_problem(clash), "");
  PinMill crowded = m;
  crowded.counter_pins_per_row = 80;  // (5.1 mm apart at their inner ends, 6 mm across)
  EXPECT_NE(pin_mill_problem(crowded).find("hit each other"), std::string::npos);
  PinMill deep = m;
  deep.counter_pin_length_m = 0.08;
  EXPECT_NE(pin_mill_problem(deep).find("reach the shaft"), std::string::npos);
}

}  // namespace
}  // namespace stirdem

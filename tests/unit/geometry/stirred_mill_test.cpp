// SPDX-License-Identifier: MIT
// The mill builder (pins, discs, a screw; vertical or horizontal) and its validation.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "stirdem/core/constants.hpp"
#include "stirdem/geometry/stirred_mill.hpp"

namespace stirdem {
namespace {

StirredMill lab_mill() {
  StirredMill m;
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

TEST(StirredMill, LabMillShapesAndTipSpeed) {
  const StirredMill m = lab_mill();
  EXPECT_EQ(stirred_mill_problem(m), "");
  EXPECT_NEAR(m.tip_speed_m_s(), 404 * 2 * pi / 60 * 0.06, 1e-12);  // about 2.5 m/s
  EXPECT_NEAR(m.chamber_volume_m3() * 1e6, 5700.0, 5.0);            // pi 0.09^2 0.224
  const MillGeometry g = build_stirred_mill(m);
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

TEST(StirredMill, ValidationNamesTheProblem) {
  StirredMill m = lab_mill();
  m.pin_length_m = 0.180;
  EXPECT_NE(stirred_mill_problem(m).find("the pins hit the chamber wall"), std::string::npos);
  m = lab_mill();
  m.pin_spacing_m = 0.010;
  EXPECT_NE(stirred_mill_problem(m).find("the pins hit each other"), std::string::npos);
  m = lab_mill();
  m.shaft_length_m = 0.3;
  EXPECT_NE(stirred_mill_problem(m).find("longer than the chamber"), std::string::npos);
  m = lab_mill();
  m.pin_count = 5;  // the 5th pin reaches below the end of the shaft
  EXPECT_NE(stirred_mill_problem(m).find("pin 5"), std::string::npos);
}

TEST(StirredMill, CounterPinsInTheWall) {
  StirredMill m = lab_mill();
  m.counter_pin_rows = 3;
  m.counter_pins_per_row = 4;
  m.counter_pin_diameter_m = 0.006;
  m.counter_pin_length_m = 0.025;
  m.counter_pin_first_from_top_m = 0.0955;
  m.counter_pin_spacing_m = 0.0245;
  m.counter_pin_phase_rad = pi / 4;
  EXPECT_EQ(stirred_mill_problem(m), "");
  const MillGeometry g = build_stirred_mill(m);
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
  StirredMill clash = m;
  clash.counter_pin_first_from_top_m = 0.08325;
  clash.counter_pin_length_m = 0.035;  // (ends 55 mm from the axis)
  EXPECT_NE(stirred_mill_problem(clash).find(
                "counter-pin row 1 reaches into the stirrer's sweep: at its height the stirrer "
                "sweeps 0.0606 m from the axis, the row ends 0.055 m from it"),
            std::string::npos)
      << stirred_mill_problem(clash);
  clash.counter_pin_length_m = 0.02;  // (ends 70 mm from the axis, outside the 60.6 mm sweep)
  EXPECT_EQ(stirred_mill_problem(clash), "");
  StirredMill crowded = m;
  crowded.counter_pins_per_row = 80;  // (5.1 mm apart at their inner ends, 6 mm across)
  EXPECT_NE(stirred_mill_problem(crowded).find("hit each other"), std::string::npos);
  StirredMill deep = m;
  deep.counter_pin_length_m = 0.08;
  EXPECT_NE(stirred_mill_problem(deep).find("reach the shaft"), std::string::npos);
}

// Example 13's discs: six on a 30 mm shaft, 120 mm across, 10 mm thick, 32 mm apart.
StirredMill disc_mill(int holes) {
  StirredMill m;
  m.chamber_diameter_m = 0.150;
  m.chamber_height_m = 0.220;
  m.stirrer = StirrerKind::discs;
  m.shaft_diameter_m = 0.030;
  m.shaft_length_m = 0.200;
  m.disc_count = 6;
  m.disc_diameter_m = 0.120;
  m.disc_thickness_m = 0.010;
  m.first_disc_from_top_m = 0.030;
  m.disc_spacing_m = 0.032;
  m.disc_holes = holes;
  m.hole_inner_diameter_m = 0.050;
  m.hole_outer_diameter_m = 0.096;
  m.hole_angle_rad = 50 * pi / 180;
  m.hole_phase_rad = pi / 4;
  m.segments = 720;
  m.speed_rpm = 1500;
  return m;
}

TEST(StirredMill, DiscsFlatAndSlotted) {
  const StirredMill flat = disc_mill(0);
  EXPECT_EQ(stirred_mill_problem(flat), "");
  EXPECT_NEAR(flat.tip_speed_m_s(), 1500 * 2 * pi / 60 * 0.06, 1e-12);
  const MillGeometry g = build_stirred_mill(flat);
  ASSERT_EQ(g.shapes.size(), 3u + 1u + 6u);  // wall, floor, lid, shaft, 6 discs
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(g.shapes[4 + k].name, "disc" + std::to_string(k + 1));
    const auto& d = std::get<FiniteCylinder>(g.shapes[4 + k].geometry);
    EXPECT_NEAR(0.5 * (d.start_m.z + d.end_m.z), 0.220 - 0.030 - k * 0.032, 1e-12);
    EXPECT_NEAR(d.end_m.z - d.start_m.z, 0.010, 1e-12);
    EXPECT_NEAR(d.radius_m, 0.060, 1e-15);
  }
  // Slotted, each disc a mesh: its volume the disc's less its slots' (720 segments: chords
  // 1.3e-5 inside the circles), the slots of disc k turned by k 45 degrees.
  const StirredMill slotted = disc_mill(4);
  EXPECT_EQ(stirred_mill_problem(slotted), "");
  const MillGeometry h = build_stirred_mill(slotted);
  ASSERT_EQ(h.shapes.size(), 10u);
  const double rs = 0.015, rd = 0.06, ri = 0.025, ro = 0.048, t = 0.010;
  const double slots = 4 * 0.5 * (50 * pi / 180) * (ro * ro - ri * ri) * t;
  for (int k = 0; k < 6; ++k) {
    const auto& mesh = *std::get<MeshShape>(h.shapes[4 + k].geometry).mesh;
    EXPECT_TRUE(mesh.topology().closed());
    // (The mesh's bore is at half the shaft's radius, inside the shaft.)
    EXPECT_NEAR(mesh.signed_volume_m3(), pi * (rd * rd - 0.25 * rs * rs) * t - slots,
                2e-5 * mesh.signed_volume_m3());
    const double z = 0.220 - 0.030 - k * 0.032;
    const double a = k * pi / 4;
    EXPECT_GT(mesh.query({0.036 * std::cos(a), 0.036 * std::sin(a), z}).distance_m, 0.004);
    EXPECT_LT(
        mesh.query({0.036 * std::cos(a + pi / 4), 0.036 * std::sin(a + pi / 4), z}).distance_m,
        0.0);
  }
  EXPECT_NEAR(slotted.stirrer_volume_m3(),
              pi * rs * rs * 0.2 + 6 * (pi * (rd * rd - rs * rs) * t - slots), 1e-15);

  StirredMill m = disc_mill(4);
  m.hole_outer_diameter_m = 0.13;
  EXPECT_NE(stirred_mill_problem(m).find("the disc holes must lie between the shaft and the "
                                         "disc's rim"),
            std::string::npos);
  m = disc_mill(8);
  EXPECT_NE(stirred_mill_problem(m).find("the 8 disc holes of 50 degrees each do not fit"),
            std::string::npos);
  m = disc_mill(0);
  m.disc_spacing_m = 0.008;
  EXPECT_NE(stirred_mill_problem(m).find("the discs hit each other"), std::string::npos);
  m = disc_mill(0);
  m.disc_count = 7;  // the 7th disc's lower face, 0.227 m down, is below the shaft's end
  EXPECT_NE(stirred_mill_problem(m).find("disc 7 (centre 0.222 m below the top) is not on the "
                                         "shaft"),
            std::string::npos);
  m = disc_mill(0);
  m.disc_diameter_m = 0.150;
  EXPECT_NE(stirred_mill_problem(m).find("the discs hit the chamber wall"), std::string::npos);
  // A counter-pin row at a disc's height must end outside its rim; between discs it may not.
  m = disc_mill(0);
  m.counter_pin_rows = 1;
  m.counter_pins_per_row = 4;
  m.counter_pin_diameter_m = 0.006;
  m.counter_pin_length_m = 0.025;  // (ends 50 mm from the axis)
  m.counter_pin_first_from_top_m = 0.046;
  EXPECT_EQ(stirred_mill_problem(m), "");
  m.counter_pin_first_from_top_m = 0.035;
  EXPECT_NE(stirred_mill_problem(m).find("counter-pin row 1 reaches into the stirrer's sweep"),
            std::string::npos);
}

TEST(StirredMill, ScrewFlightOnTheShaft) {
  StirredMill m;
  m.chamber_diameter_m = 0.200;
  m.chamber_height_m = 0.350;
  m.stirrer = StirrerKind::screw;
  m.shaft_diameter_m = 0.030;
  m.shaft_length_m = 0.340;
  m.flight_diameter_m = 0.140;
  m.flight_pitch_m = 0.070;
  m.flight_turns = 3.5;
  m.flight_thickness_m = 0.006;
  m.first_flight_from_top_m = 0.050;
  EXPECT_EQ(stirred_mill_problem(m), "");
  const MillGeometry g = build_stirred_mill(m);
  ASSERT_EQ(g.shapes.size(), 5u);  // wall, floor, lid, shaft, flight
  EXPECT_EQ(g.shapes[4].name, "flight");
  const auto& flight = *std::get<MeshShape>(g.shapes[4].geometry).mesh;
  EXPECT_TRUE(flight.topology().closed());
  EXPECT_NEAR(flight.hi_m().z, 0.350 - 0.050 + 0.003, 1e-12);
  EXPECT_NEAR(flight.lo_m().z, 0.350 - 0.050 - 3.5 * 0.070 - 0.003, 1e-12);
  EXPECT_NEAR(m.tip_radius_m(), 0.070, 1e-15);
  EXPECT_NEAR(m.stirrer_volume_m3(),
              pi * 0.015 * 0.015 * 0.34 + 3.5 * 0.006 * pi * (0.07 * 0.07 - 0.015 * 0.015), 1e-15);
  // Right-handed and turned clockwise seen from above, the blade rises past a fixed point: the
  // turn that crosses +x at 0.23 m is, 0.5 rad later, 0.07 * 0.5 / (2 pi) = 5.6 mm higher.
  m.direction = -1;
  const MillGeometry turning = build_stirred_mill(m);
  PlacedShape blade(turning.shapes[4], &turning.groups[0]);
  const double rise = 0.07 * 0.5 / (2 * pi);
  EXPECT_LT(blade.query({0.045, 0, 0.23}).distance_m, -0.002);
  blade.set_angle(-0.5);
  EXPECT_LT(blade.query({0.045, 0, 0.23 + rise}).distance_m, -0.002);
  EXPECT_GT(blade.query({0.045, 0, 0.23}).distance_m, 0.001);
  StirredMill tight = m;
  tight.flight_pitch_m = 0.005;
  EXPECT_NE(stirred_mill_problem(tight).find("the flight's turns hit each other"),
            std::string::npos);
  StirredMill foil = m;
  foil.flight_thickness_m = 1e-300;
  EXPECT_NE(stirred_mill_problem(foil).find("the flight cannot be meshed (triangle"),
            std::string::npos)
      << stirred_mill_problem(foil);
  StirredMill endless = m;
  endless.chamber_height_m = endless.shaft_length_m = 1e6;
  endless.flight_turns = 1e9;
  EXPECT_NE(stirred_mill_problem(endless).find("the generated meshes would hold about 1.28e+12 "
                                               "triangles, more than 1e+06"),
            std::string::npos)
      << stirred_mill_problem(endless);
  StirredMill deep = m;
  deep.flight_turns = 5;  // (ends 0.4 m down)
  EXPECT_NE(
      stirred_mill_problem(deep).find("the flight ends 0.4 m below the top, beyond the shaft"),
      std::string::npos);
}

TEST(StirredMill, HorizontalIsTheVerticalTurned) {
  // Every surface of the horizontal mill answers at to_world(x) what the vertical one answers
  // at x: the same distance, the normal turned.
  for (StirredMill m : {lab_mill(), disc_mill(4)}) {
    m.counter_pin_rows = 1;
    m.counter_pins_per_row = 3;
    m.counter_pin_diameter_m = 0.006;
    m.counter_pin_length_m = 0.01;
    m.counter_pin_first_from_top_m = 0.01;
    m.segments = 64;
    StirredMill h = m;
    h.horizontal = true;
    ASSERT_EQ(stirred_mill_problem(h), "");
    const MillGeometry gv = build_stirred_mill(m);
    const MillGeometry gh = build_stirred_mill(h);
    ASSERT_EQ(gv.shapes.size(), gh.shapes.size());
    EXPECT_EQ(gh.groups[0].axis, (Vec3{1, 0, 0}));
    EXPECT_EQ(std::get<Plane>(gh.shapes[1].geometry).normal, (Vec3{1, 0, 0}));  // the floor
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-0.09, 0.09), z(0.0, 0.224);
    for (std::size_t s = 0; s < gv.shapes.size(); ++s) {
      const PlacedShape v(gv.shapes[s], nullptr), w(gh.shapes[s], nullptr);
      for (int k = 0; k < 200; ++k) {
        const Vec3 x{u(rng), u(rng), z(rng)};
        const SurfaceQuery a = v.query(x), b = w.query(h.to_world(x));
        ASSERT_NEAR(a.distance_m, b.distance_m, 1e-15) << gv.shapes[s].name;
        ASSERT_LT(norm(h.to_world(a.normal) - b.normal), 1e-12) << gv.shapes[s].name;
      }
    }
    EXPECT_EQ(h.to_mill(h.to_world({1, 2, 3})), (Vec3{1, 2, 3}));
    h.lid = false;
    EXPECT_NE(stirred_mill_problem(h).find("a horizontal chamber is closed at both ends"),
              std::string::npos);
  }
  // The lab mill's first pin, along +x of the mill's frame, points down in the world.
  StirredMill h = lab_mill();
  h.horizontal = true;
  const MillGeometry turned = build_stirred_mill(h);
  const auto& pin = std::get<FiniteCylinder>(turned.shapes[4].geometry);
  EXPECT_NEAR(pin.end_m.z - pin.start_m.z, -0.120, 1e-12);
  EXPECT_NEAR(pin.start_m.x, 0.224 - 0.08325, 1e-12);
}

}  // namespace
}  // namespace stirdem

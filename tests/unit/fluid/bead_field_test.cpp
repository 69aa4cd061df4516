// SPDX-License-Identifier: MIT
// The beads smoothed onto the annulus: the solids' volume is the beads' (walls, ends and the
// seam at theta = 0 included), a uniform motion is seen unaltered on every face, and the
// forces go to the fluid with the weights the fluid's velocity comes back with: momentum
// along z, torque about z, and the power of the exchange the same on both sides.

#include "stirdem/fluid/bead_field.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "stirdem/core/constants.hpp"

namespace stirdem {
namespace {

// A small chamber of 4 mm cells; the kernel (6 mm) wider than a cell, beads of 1-2.4 mm.
AnnulusGrid small_grid() {
  return AnnulusGrid({0.013, 0.045, 0.040, 8, 24, 10});
}
constexpr double kernel_m = 0.006;

struct Beads {
  std::vector<Vec3> position_m;
  std::vector<double> radius_m;
  std::vector<Vec3> velocity_m_s;
  std::vector<Vec3> force_N;
};

Vec3 at(double r_m, double theta_rad, double z_m) {
  return to_cartesian({r_m, theta_rad, z_m});
}

// Random beads in the chamber, and on purpose ones touching the shaft, the wall, the floor and
// the top, and ones either side of theta = 0.
Beads random_beads(const AnnulusGrid& g, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Beads b;
  auto add = [&](double radius_m, const Vec3& x_m) {
    b.position_m.push_back(x_m);
    b.radius_m.push_back(radius_m);
    b.velocity_m_s.push_back({u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5});
    b.force_N.push_back({u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5});
  };
  const double r1 = g.r_inner_m(), r2 = g.r_outer_m(), h = g.height_m();
  for (int n = 0; n < count; ++n) {
    const double a = 0.0005 + 0.0007 * u(rng);
    const double theta = 2.0 * pi * u(rng);
    add(a, at(r1 + a + (r2 - r1 - 2 * a) * u(rng), theta, a + (h - 2 * a) * u(rng)));
    const double z = a + (h - 2 * a) * u(rng);
    add(a, at(r1 + a, theta, z));                                      // on the shaft
    add(a, at(r2 - a, theta, z));                                      // on the wall
    add(a, at(r1 + (r2 - r1) * u(rng), theta, a));                     // on the floor
    add(a, at(r1 + (r2 - r1) * u(rng), theta, h - a));                 // under the top
    add(a, at(r1 + (r2 - r1) * u(rng), 1e-4 * u(rng), z));             // just past 0
    add(a, at(r1 + (r2 - r1) * u(rng), 2.0 * pi - 1e-4 * u(rng), z));  // just short of 2 pi
  }
  return b;
}

double total_volume_m3(const Beads& b) {
  double sum = 0.0;
  for (double a : b.radius_m) sum += 4.0 / 3.0 * pi * a * a * a;
  return sum;
}

// The unit vector of a face's component (Cartesian), at the face's theta.
Vec3 direction(const AnnulusGrid& g, int f) {
  const double theta = g.face_centre(f).theta_rad;
  switch (g.face_index(f).kind) {
    case FaceKind::r:
      return {std::cos(theta), std::sin(theta), 0.0};
    case FaceKind::theta:
      return {-std::sin(theta), std::cos(theta), 0.0};
    case FaceKind::z:
      break;
  }
  return {0.0, 0.0, 1.0};
}

BeadField built(const AnnulusGrid& g, const Beads& b, double width_m = kernel_m) {
  BeadField field(g, width_m);
  field.build(b.position_m, b.radius_m, b.velocity_m_s);
  return field;
}

TEST(BeadField, MapsTheBeadsVolumeOntoTheCellsAndEachComponentsFaces) {
  const AnnulusGrid g = small_grid();
  const Beads b = random_beads(g, 30, 1);
  const double volume_m3 = total_volume_m3(b);
  const BeadField field = built(g, b);
  EXPECT_NEAR(field.solid_volume_m3(), volume_m3, 1e-12 * volume_m3);
  double on_faces_m3[3] = {0.0, 0.0, 0.0};
  for (int f = 0; f < g.face_count(); ++f) {
    on_faces_m3[static_cast<int>(g.face_index(f).kind)] +=
        field.face_solid_fraction()[f] * g.face_volume_m3(f);
  }
  for (double v : on_faces_m3) EXPECT_NEAR(v, volume_m3, 1e-12 * volume_m3);
}

TEST(BeadField, KeepsTheVolumeWhenTheKernelIsWiderThanTheChamber) {
  // 3 cm of kernel in a gap of 2 cm and a height of 1 cm: reflected more than once.
  const AnnulusGrid g({0.010, 0.030, 0.010, 4, 12, 2});
  const Beads b = random_beads(g, 5, 2);
  const double volume_m3 = total_volume_m3(b);
  const BeadField field = built(g, b, 0.030);
  EXPECT_NEAR(field.solid_volume_m3(), volume_m3, 1e-12 * volume_m3);
}

TEST(BeadField, SeesAUniformBeadVelocityOnEveryFaceWithSolids) {
  const AnnulusGrid g = small_grid();
  Beads b = random_beads(g, 10, 3);
  const Vec3 v_m_s{0.3, -0.2, 0.1};
  std::fill(b.velocity_m_s.begin(), b.velocity_m_s.end(), v_m_s);
  const BeadField field = built(g, b);
  int faces_with_solids = 0;
  for (int f = 0; f < g.face_count(); ++f) {
    if (field.face_solid_fraction()[f] == 0.0) continue;
    ++faces_with_solids;
    EXPECT_NEAR(field.face_solid_velocity_m_s()[f], dot(v_m_s, direction(g, f)),
                1e-12 * norm(v_m_s));
  }
  EXPECT_GT(faces_with_solids, g.face_count() / 10);
}

TEST(BeadField, GivesTheFluidMinusTheBeadsAxialForceAndTorque) {
  const AnnulusGrid g = small_grid();
  const Beads b = random_beads(g, 20, 4);
  const BeadField field = built(g, b);
  std::vector<double> face_force_N(g.face_count(), 0.0);
  field.add_reaction_forces_N(b.force_N, face_force_N);

  double bead_z_N = 0.0, bead_torque_N_m = 0.0, bead_radial_N = 0.0, scale_N = 0.0;
  for (std::size_t n = 0; n < b.force_N.size(); ++n) {
    const Vec3& x = b.position_m[n];
    const Vec3& F = b.force_N[n];
    bead_z_N += F.z;
    bead_torque_N_m += cross(x, F).z;
    bead_radial_N += dot(F, Vec3{x.x, x.y, 0.0}) / std::hypot(x.x, x.y);
    scale_N += norm(F);
  }
  double fluid_z_N = 0.0, fluid_torque_N_m = 0.0, fluid_radial_N = 0.0;
  for (int f = 0; f < g.face_count(); ++f) {
    const double F = face_force_N[f];
    switch (g.face_index(f).kind) {
      case FaceKind::r:
        fluid_radial_N += F;
        break;
      case FaceKind::theta:
        fluid_torque_N_m += g.face_centre(f).r_m * F;
        break;
      case FaceKind::z:
        fluid_z_N += F;
        break;
    }
    // Nothing lost into a wall: the walls' faces carry no flow.
    if (g.is_wall_face(f)) {
      EXPECT_EQ(F, 0.0);
    }
  }
  EXPECT_NEAR(fluid_z_N, -bead_z_N, 1e-12 * scale_N);
  EXPECT_NEAR(fluid_torque_N_m, -bead_torque_N_m, 1e-12 * scale_N * g.r_outer_m());
  EXPECT_NEAR(fluid_radial_N, -bead_radial_N, 1e-12 * scale_N);
}

TEST(BeadField, ExchangesPowerWithTheSameWeightsBothWays) {
  // The fluid's velocity at the beads is the transpose of the force's spreading: the power
  // the fluid gets, sum over faces of F_f u_f, is minus the beads' F . u(bead).
  const AnnulusGrid g = small_grid();
  const Beads b = random_beads(g, 20, 5);
  const BeadField field = built(g, b);
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> face_velocity_m_s(g.face_count());
  for (int f = 0; f < g.face_count(); ++f) face_velocity_m_s[f] = g.is_wall_face(f) ? 0.0 : u(rng);
  std::vector<double> face_force_N(g.face_count(), 0.0);
  field.add_reaction_forces_N(b.force_N, face_force_N);
  std::vector<Vec3> fluid_at_bead_m_s(b.force_N.size());
  field.fluid_velocity_at_beads(face_velocity_m_s, fluid_at_bead_m_s);

  double fluid_W = 0.0, beads_W = 0.0, scale_W = 0.0;
  for (int f = 0; f < g.face_count(); ++f) fluid_W += face_force_N[f] * face_velocity_m_s[f];
  for (std::size_t n = 0; n < b.force_N.size(); ++n) {
    beads_W += dot(b.force_N[n], fluid_at_bead_m_s[n]);
    scale_W += norm(b.force_N[n]) * norm(fluid_at_bead_m_s[n]);
  }
  EXPECT_NEAR(fluid_W, -beads_W, 1e-12 * scale_W);
}

TEST(BeadField, InterpolatesASolidBodyRotationAndAUniformRiseExactly) {
  const AnnulusGrid g = small_grid();
  const Beads b = random_beads(g, 10, 7);
  const BeadField field = built(g, b);
  const double omega_rad_s = 12.0, rise_m_s = 0.05;
  std::vector<double> face_velocity_m_s(g.face_count(), 0.0);
  for (int f = 0; f < g.face_count(); ++f) {
    const FaceKind kind = g.face_index(f).kind;
    if (kind == FaceKind::theta) face_velocity_m_s[f] = omega_rad_s * g.face_centre(f).r_m;
    if (kind == FaceKind::z && !g.is_wall_face(f)) face_velocity_m_s[f] = rise_m_s;
  }
  std::vector<Vec3> fluid_m_s(b.position_m.size());
  field.fluid_velocity_at_beads(face_velocity_m_s, fluid_m_s);
  for (std::size_t n = 0; n < fluid_m_s.size(); ++n) {
    const Vec3 expected =
        cross(Vec3{0.0, 0.0, omega_rad_s}, b.position_m[n]) + Vec3{0.0, 0.0, rise_m_s};
    const double tol = 1e-12 * omega_rad_s * g.r_outer_m();
    EXPECT_NEAR(fluid_m_s[n].x, expected.x, tol);
    EXPECT_NEAR(fluid_m_s[n].y, expected.y, tol);
    EXPECT_NEAR(fluid_m_s[n].z, expected.z, tol);
  }
}

TEST(BeadField, FloorsTheVoidageOfACrowdAndInterpolatesItBetweenTheFloorAndOne) {
  const AnnulusGrid g = small_grid();
  Beads b = random_beads(g, 5, 8);
  const std::size_t lone = b.position_m.size();
  // A crowd: 400 beads of 1.5 mm radius in one spot overfill the cells about it.
  for (int n = 0; n < 400; ++n) {
    b.position_m.push_back(at(0.03, 1.0, 0.02));
    b.radius_m.push_back(0.0015);
    b.velocity_m_s.push_back({});
  }
  const BeadField field = built(g, b);
  double most_phi = 0.0;
  for (int c = 0; c < g.cell_count(); ++c) {
    const double phi = field.cell_solid_fraction()[c];
    most_phi = std::max(most_phi, phi);
    EXPECT_EQ(field.cell_voidage()[c], std::max(1.0 - phi, BeadField::kLeastVoidage));
  }
  EXPECT_GT(most_phi, 1.0 - BeadField::kLeastVoidage);
  std::vector<double> voidage(b.position_m.size());
  field.voidage_at_beads(voidage);
  for (double e : voidage) {
    EXPECT_GE(e, BeadField::kLeastVoidage);
    EXPECT_LT(e, 1.0);
  }
  EXPECT_LT(voidage.back(), *std::min_element(voidage.begin(), voidage.begin() + lone));
}

TEST(BeadField, MovesTheSolidFractionSmoothlyAsABeadCrossesACellBoundary) {
  // A bead's weights are the kernel's integrals over the cells, each direction's changing by
  // at most the kernel's peak density 1/h times the move: a move of 2 um in each direction
  // across a corner of cells moves a cell's phi by at most 3 (2 um / h) V_bead / V_cell, not
  // by V_bead / V_cell as with a bead wholly in the cell of its centre.
  const AnnulusGrid g = small_grid();
  const double radius_m = 0.001;
  const double boundary_m = g.r_face_m(4), z_boundary_m = g.z_face_m(5);
  const double theta_boundary = g.theta_face_rad(7);
  const double half_move_m = 1e-6;
  const std::vector<double> radii{radius_m};
  const std::vector<Vec3> still{Vec3{}};
  const std::vector<Vec3> x0{at(boundary_m - half_move_m, theta_boundary - half_move_m / boundary_m,
                                z_boundary_m - half_move_m)};
  const std::vector<Vec3> x1{at(boundary_m + half_move_m, theta_boundary + half_move_m / boundary_m,
                                z_boundary_m + half_move_m)};
  BeadField before(g, kernel_m), after(g, kernel_m);
  before.build(x0, radii, still);
  after.build(x1, radii, still);
  double largest_change = 0.0;
  for (int c = 0; c < g.cell_count(); ++c) {
    largest_change = std::max(
        largest_change, std::abs(after.cell_solid_fraction()[c] - before.cell_solid_fraction()[c]));
  }
  const double bead_m3 = 4.0 / 3.0 * pi * radius_m * radius_m * radius_m;
  const double bound = 3.0 * (2.0 * half_move_m / kernel_m) * bead_m3 / g.cell_volume_m3(3);
  EXPECT_GT(largest_change, 0.0);
  EXPECT_LT(largest_change, bound);
}

TEST(BeadField, RefusesAKernelOfNoWidth) {
  EXPECT_THROW(BeadField(small_grid(), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace stirdem

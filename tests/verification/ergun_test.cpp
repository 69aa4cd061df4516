// SPDX-License-Identifier: MIT
// A fixed bed of beads with a flow through it: the pieces of the solved slurry (AnnulusFlow,
// BeadField, the drag laws) put together as SolvedSlurry::couple puts them, without the DEM. The
// pressure gradient that drives the flow against the beads' drag must be Ergun's (1952), the
// law of packed beds: to about the grid's error with Gidaspow's drag (Ergun's own law below a
// voidage of 0.8), within 10 % with Di Felice's (a different correlation), and then as Di
// Felice's closed form says.
//
// The set-up. The annulus is closed in r and z and periodic in theta, so the flow goes round
// the axis, driven by a uniform azimuthal body force G (Pa/m, as a source G / rho on the
// theta-faces) that stands for the pressure gradient along a straight bed. In model A
// (annulus_flow.hpp) the steady balance of the fluid is 0 = G - n F / eps, n F the beads'
// drag per unit volume of bed: G = n F / eps is the bed's pressure gradient. The beads sit at
// rest on a lattice that fills the annulus, and the grid is fitted to it so that the voidage
// of every cell off the cylinders is the lattice's exactly:
// - rings 2 mm apart in r, each ring with a bead every 2 pi (2 mm) / 6 of arc (63 + 6 m beads on
//   ring m: the count proportional to the radius, so the volume fraction is the same at every
//   radius), layers 10/6 mm apart in z; one bead 2 mm across per lattice cell makes a solid
//   fraction of 0.6, a voidage of 0.4. The beads overlap (no packing of equal spheres is that dense
//   on this lattice): they are here only as volume and drag for the fluid, not as bodies.
// - cells of 2 ring spacings in r, 3 layer spacings in z and a third of the circle in theta
//   (every ring's count a multiple of 3): each cell takes a whole number of periods of the
//   lattice, so the smoothed volume in it is exact whatever the kernel does inside. In r the
//   kernel's half-width is 2 ring spacings too, where the raised cosine's spectrum vanishes at
//   the lattice's frequencies: no ripple is left to weigh with the radius. Only the cells on
//   the cylinders differ (the kernel folded back there carries the bead's radius, not its
//   image's), and only the theta-faces at least two kernel half-widths from them are measured.
//   Three cells around are enough: the flow does not depend on theta.
// The ends slip freely, so only the cylinders shear the flow, and the Brinkman screening length
// sqrt(nu / K) (K the drag's relaxation rate, about 4000 1/s) is a tenth of a millimetre against
// a 40 mm gap: away from the cylinders the flow is the bed's uniform one.
//
// What remains between the measured gradient and Ergun's: the drag spread onto the theta-faces
// as a torque (face f takes w_f F r_b / r_f, which keeps the angular momentum), so the drag per
// unit volume there is n F (1 + s^2 / r^2), s^2 the variance of the kernel and the cell (about
// 3.4e-6 m^2): +0.2 % in the middle radii; and the viscous term nu u / r^2 against K u, 1e-5.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "stirdem/core/constants.hpp"
#include "stirdem/core/vec3.hpp"
#include "stirdem/dynamics/slurry.hpp"
#include "stirdem/fluid/annulus_flow.hpp"
#include "stirdem/fluid/bead_field.hpp"
#include "stirdem/fluid/drag_exchange.hpp"

namespace stirdem {
namespace {

// A viscous slurry, so that the first case is mainly Ergun's viscous term.
constexpr double density_kg_m3 = 1000.0;
constexpr double viscosity_Pa_s = 0.05;
constexpr double bead_radius_m = 1e-3;
constexpr double bead_diameter_m = 2.0 * bead_radius_m;
constexpr double r_inner_m = 0.02;
constexpr double r_outer_m = 0.06;
constexpr double height_m = 0.01;
constexpr int rings = 20;                  // 2 mm apart
constexpr int layers = 6;                  // 10/6 mm apart
constexpr int beads_per_ring_spacing = 6;  // of a ring's radius: 63 + 6 m beads on ring m
constexpr double kernel_width_m = 4e-3;    // two ring spacings

double ring_spacing_m() {
  return (r_outer_m - r_inner_m) / rings;
}
double layer_spacing_m() {
  return height_m / layers;
}
double bead_volume_m3() {
  return 4.0 / 3.0 * pi * bead_radius_m * bead_radius_m * bead_radius_m;
}
// One bead per lattice cell of ring spacing x arc spacing (2 pi ring spacing / 6) x layer
// spacing.
double lattice_voidage() {
  const double arc_spacing_m = 2.0 * pi * ring_spacing_m() / beads_per_ring_spacing;
  return 1.0 - bead_volume_m3() / (ring_spacing_m() * arc_spacing_m * layer_spacing_m());
}

AnnulusGrid bed_grid() {
  return AnnulusGrid({r_inner_m, r_outer_m, height_m, rings / 2, 3, layers / 3});
}

std::vector<Vec3> bed_positions_m(const AnnulusGrid& grid) {
  std::vector<Vec3> out;
  for (int m = 0; m < rings; ++m) {
    const double r_m = r_inner_m + (m + 0.5) * ring_spacing_m();
    const double count = beads_per_ring_spacing * r_m / ring_spacing_m();
    const int n = static_cast<int>(std::lround(count));
    // (The lattice's premise: a whole number of beads per ring, a whole number per cell.)
    EXPECT_NEAR(count, n, 1e-9);
    EXPECT_EQ(n % grid.ntheta(), 0);
    for (int l = 0; l < layers; ++l) {
      const double z_m = (l + 0.5) * layer_spacing_m();
      for (int b = 0; b < n; ++b) {
        const double theta_rad = (b + 0.5) * 2.0 * pi / n;
        out.push_back(to_cartesian({r_m, theta_rad, z_m}));
      }
    }
  }
  return out;
}

// Ergun (1952), Chem. Eng. Prog. 48, 89: -dp/dx = 150 (1-eps)^2 mu U / (eps^3 d^2)
// + 1.75 (1-eps) rho U^2 / (eps^3 d), U the superficial velocity.
double ergun_gradient_Pa_m(double voidage, double superficial_m_s) {
  const double solids = 1.0 - voidage, d = bead_diameter_m;
  const double e3 = voidage * voidage * voidage;
  return 150.0 * solids * solids * viscosity_Pa_s * superficial_m_s / (e3 * d * d) +
         1.75 * solids * density_kg_m3 * superficial_m_s * superficial_m_s / (e3 * d);
}

// Di Felice (1994), Int. J. Multiphase Flow 20, 153: on one bead F = 1/2 C_d rho (pi d^2 / 4)
// U^2 eps^-chi, U = eps u the superficial slip, C_d = (0.63 + 4.8 / sqrt(Re))^2 (Dallavalle
// 1948) at Re = rho d U / mu, chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2); in model A the
// bed's gradient is n F / eps with n = (1 - eps) / V_b beads per unit volume.
double di_felice_gradient_Pa_m(double voidage, double interstitial_m_s) {
  const double d = bead_diameter_m;
  const double superficial_m_s = voidage * interstitial_m_s;
  const double re = density_kg_m3 * d * superficial_m_s / viscosity_Pa_s;
  const double a = 0.63 + 4.8 / std::sqrt(re);
  const double l = 1.5 - std::log10(re);
  const double chi = 3.7 - 0.65 * std::exp(-0.5 * l * l);
  const double force_N = 0.5 * a * a * density_kg_m3 * pi * d * d / 4.0 * superficial_m_s *
                         superficial_m_s * std::pow(voidage, -chi);
  return (1.0 - voidage) / bead_volume_m3() * force_N / voidage;
}

// The superficial velocity at Ergun's Reynolds number rho U d / (mu (1 - eps)) (Ergun 1952).
double superficial_at_m_s(double reynolds, double voidage) {
  return reynolds * viscosity_Pa_s * (1.0 - voidage) / (density_kg_m3 * bead_diameter_m);
}

struct BedFlow {
  double voidage = 0.0;              // mean over the measured theta-faces
  double voidage_spread = 0.0;       // the largest departure there from the lattice's
  double interstitial_m_s = 0.0;     // mean u_theta there
  double drag_rate_1_s = 0.0;        // mean K there
  double wall_face_speed_m_s = 0.0;  // mean u_theta on the cells next to the cylinders
  int sweeps = 0;                    // renewals of the drag coefficients
  bool converged = false;
};

// The flow through the bed at the gradient G: the drag coefficients renewed from the fluid's
// velocity at the beads, the flow stepped to its steady state with them, until neither changes.
BedFlow flow_through_bed(DragLaw law, double gradient_Pa_m) {
  const AnnulusGrid grid = bed_grid();
  const std::vector<Vec3> position_m = bed_positions_m(grid);
  const std::size_t n = position_m.size();
  const std::vector<double> radius_m(n, bead_radius_m);
  const std::vector<Vec3> at_rest(n);
  BeadField field(grid, kernel_width_m);
  field.build(position_m, radius_m, at_rest);
  AnnulusFlowSpec spec;
  spec.density_kg_m3 = density_kg_m3;
  spec.viscosity_Pa_s = viscosity_Pa_s;
  spec.bottom = EndWall::free_slip;
  spec.top = EndWall::free_slip;
  AnnulusFlow flow(grid, spec);
  flow.set_voidage(field.cell_voidage(), 0.0);
  std::vector<double> voidage(n);
  field.voidage_at_beads(voidage);

  const int faces = grid.face_count();
  // The measured theta-faces: beyond the wall cell and two kernel half-widths, where no bead
  // whose kernel reaches a wall cell spreads its drag.
  const int clear = 1 + static_cast<int>(std::ceil(2.0 * kernel_width_m / grid.dr_m() - 1e-9));
  std::vector<int> middle, beside_walls;
  for (int f = 0; f < faces; ++f) {
    const FaceIndex x = grid.face_index(f);
    if (x.kind != FaceKind::theta) continue;
    flow.source_m_s2()[f] = gradient_Pa_m / density_kg_m3;
    if (x.i >= clear && x.i < grid.nr() - clear) middle.push_back(f);
    if (x.i == 0 || x.i == grid.nr() - 1) beside_walls.push_back(f);
  }
  auto mean_over = [&](const std::vector<int>& set, auto&& value) {
    double sum = 0.0;
    for (int f : set) sum += value(f);
    return sum / static_cast<double>(set.size());
  };
  auto middle_speed_m_s = [&] {
    return mean_over(middle, [&](int f) { return flow.velocity_m_s()[f]; });
  };

  BedFlow out;
  std::vector<Vec3> fluid_m_s(n);
  std::vector<double> beta(n);
  double last_m_s = 0.0;
  for (int sweep = 1; sweep <= 100 && !out.converged; ++sweep) {
    out.sweeps = sweep;
    // The drag as SolvedSlurry::couple sets it (set_implicit_drag): each bead's beta at its slip
    // (the beads at rest: the fluid's velocity) and voidage, K_f = B_f / m_f toward the beads'
    // velocity, zero.
    field.fluid_velocity_at_beads(flow.velocity_m_s(), fluid_m_s);
    for (std::size_t b = 0; b < n; ++b)
      beta[b] = drag_coefficient_N_s_m(law, density_kg_m3, viscosity_Pa_s, bead_radius_m,
                                       norm(fluid_m_s[b]), voidage[b]);
    set_implicit_drag(field, position_m, at_rest, beta, flow);
    // The steady state at these coefficients. The drag is implicit, so the step is the
    // viscous and advective limit however far beyond 1/K it goes (dt K is a few hundred):
    // each step then leaves about a third of the departure (the Runge-Kutta stages' blend).
    for (int step = 0; step < 500; ++step) {
      const std::vector<double> before = flow.velocity_m_s();
      flow.step(flow.stable_time_step_s());
      double change = 0.0, largest = 0.0;
      for (int f : middle) {
        change = std::max(change, std::abs(flow.velocity_m_s()[f] - before[f]));
        largest = std::max(largest, std::abs(flow.velocity_m_s()[f]));
      }
      if (change < 1e-13 * largest) break;
    }
    const double now_m_s = middle_speed_m_s();
    out.converged = sweep > 1 && std::abs(now_m_s - last_m_s) < 1e-10 * std::abs(now_m_s);
    last_m_s = now_m_s;
  }
  out.interstitial_m_s = last_m_s;
  out.voidage = mean_over(middle, [&](int f) { return flow.face_voidage()[f]; });
  for (int f : middle) {
    out.voidage_spread =
        std::max(out.voidage_spread, std::abs(flow.face_voidage()[f] - lattice_voidage()));
  }
  out.drag_rate_1_s = mean_over(middle, [&](int f) { return flow.drag_1_s()[f]; });
  out.wall_face_speed_m_s = mean_over(beside_walls, [&](int f) { return flow.velocity_m_s()[f]; });
  return out;
}

// The premises every case rests on: the voidage there the lattice's, the flow settled, the
// cylinders' boundary layers far thinner than a cell.
void expect_a_clean_bed(const BedFlow& bed) {
  ASSERT_TRUE(bed.converged) << "after " << bed.sweeps << " sweeps";
  EXPECT_LT(bed.voidage_spread, 1e-12);
  const double screening_m = std::sqrt(viscosity_Pa_s / density_kg_m3 / bed.drag_rate_1_s);
  EXPECT_LT(screening_m, 0.05 * bed_grid().dr_m());
}

TEST(Ergun, WithGidaspowsDragTheBedsPressureGradientIsErguns) {
  const double voidage = lattice_voidage();
  ASSERT_NEAR(voidage, 0.4, 1e-12);
  // Ergun's Reynolds number 1 (the viscous term: inertia 1 % of the gradient) and 50 (inertia
  // 37 % of it).
  for (double reynolds : {1.0, 50.0}) {
    const double gradient_Pa_m =
        ergun_gradient_Pa_m(voidage, superficial_at_m_s(reynolds, voidage));
    const BedFlow bed = flow_through_bed(DragLaw::gidaspow, gradient_Pa_m);
    ASSERT_NO_FATAL_FAILURE(expect_a_clean_bed(bed));
    const double ergun_Pa_m = ergun_gradient_Pa_m(bed.voidage, bed.voidage * bed.interstitial_m_s);
    std::printf(
        "[measured] Gidaspow, Re %.0f: eps %.6f, u %.6e m/s (by the cylinders %.6e), "
        "G %.6e Pa/m, Ergun's at u %.6e (G / Ergun %+.3e), %d sweeps\n",
        reynolds, bed.voidage, bed.interstitial_m_s, bed.wall_face_speed_m_s, gradient_Pa_m,
        ergun_Pa_m, gradient_Pa_m / ergun_Pa_m - 1.0, bed.sweeps);
    // Expected +0.2 % (the torque spreading, above). A drag or a source without the 1/eps of
    // model A, or the superficial velocity in place of the interstitial one, is off by a factor
    // of 0.4 or 2.5.
    EXPECT_NEAR(gradient_Pa_m / ergun_Pa_m, 1.0, 0.01);
  }
}

TEST(Ergun, WithDiFelicesDragTheGradientIsWithinTenPercentOfErguns) {
  const double voidage = lattice_voidage();
  // Di Felice against Ergun, analytically: as Re -> 0, C_d -> 23.04 / Re and chi -> 3.7, so
  // G = 17.28 (1-eps) mu u eps^-3.7 / d^2 against Ergun's 150 (1-eps)^2 mu u / (eps^2 d^2):
  // the ratio 17.28 eps^-1.7 / (150 (1-eps)) = 0.912 at eps = 0.4. Dallavalle's 4.8 x 0.63
  // sqrt(Re) cross term lifts it to 0.955 at Ergun's Re 1, and at Re 50 it is 0.938.
  const double creeping_m_s = 1e-14 / (density_kg_m3 * bead_diameter_m * voidage / viscosity_Pa_s);
  EXPECT_NEAR(di_felice_gradient_Pa_m(voidage, creeping_m_s) /
                  ergun_gradient_Pa_m(voidage, voidage * creeping_m_s),
              17.28 * std::pow(voidage, -1.7) / (150.0 * (1.0 - voidage)), 1e-5);
  for (double reynolds : {1.0, 50.0}) {
    const double gradient_Pa_m =
        ergun_gradient_Pa_m(voidage, superficial_at_m_s(reynolds, voidage));
    const BedFlow bed = flow_through_bed(DragLaw::di_felice, gradient_Pa_m);
    ASSERT_NO_FATAL_FAILURE(expect_a_clean_bed(bed));
    const double u_m_s = bed.interstitial_m_s;
    const double measured = gradient_Pa_m / ergun_gradient_Pa_m(bed.voidage, bed.voidage * u_m_s);
    const double analytic = di_felice_gradient_Pa_m(bed.voidage, u_m_s) /
                            ergun_gradient_Pa_m(bed.voidage, bed.voidage * u_m_s);
    std::printf(
        "[measured] Di Felice, Re %.0f: eps %.6f, u %.6e m/s, G / Ergun %.5f, Di Felice's "
        "closed form / Ergun %.5f (%+.3e), %d sweeps\n",
        reynolds, bed.voidage, u_m_s, measured, analytic, measured / analytic - 1.0, bed.sweeps);
    EXPECT_NEAR(measured, 1.0, 0.10);
    // The same +0.2 % of the spreading as with Gidaspow's; the drag taken at a voidage off by
    // 0.01 is off by 6 % (eps^(1 - chi), chi about 3.5).
    EXPECT_NEAR(measured / analytic, 1.0, 0.01);
  }
}

}  // namespace
}  // namespace stirdem

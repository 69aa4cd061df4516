// SPDX-License-Identifier: MIT
// Hindered settling: a suspension of equal spheres in a closed container settles at Richardson
// and Zaki's u_t eps^n, within 10 %, at solid fractions 0.1 to 0.4. The solved fluid
// (AnnulusFlow, model A) and the beads are coupled as SolvedSlurry::couple couples them, the beads
// moved here by hand (no DEM engine), as in falling_sphere_test.cpp.
//
// The physics. In a closed container the beads and the fluid they displace carry no net volume
// flux through a horizontal section (Batchelor 1972, J. Fluid Mech. 52, 245):
// (1 - eps) v + eps u = 0, v the beads' velocity and u the fluid's (interstitial) along z, eps the
// voidage. The fluid flows up through the falling beads, u = -(1 - eps) v / eps, and the slip is
// u - v = -v / eps: the superficial slip eps (u - v) is minus the beads' velocity relative to the
// container, the v_s = u_t eps^n of Richardson & Zaki (1954, Trans. Instn Chem. Engrs 32, 35),
// who found it equal to the superficial velocity that fluidises a bed at the same eps. Model A
// (annulus_flow.hpp; Zhou et al. 2010), steady and uniform, p the pressure less its hydrostatic
// part (the beads' apparent weight holds that, as in SolvedSlurry), F the drag on one bead (up),
// n = (1 - eps) / V beads per unit volume:
//   fluid: 0 = -dp/dz - n F / eps;
//   bead:  0 = -(rho_p - rho_f) V g - V dp/dz + F = -(rho_p - rho_f) V g + F / eps.
// So F = eps (rho_p - rho_f) V g and -dp/dz = (1 - eps) (rho_p - rho_f) g, the suspension's
// excess hydrostatic weight: the drag carries eps of each bead's buoyant weight, the push
// -V dp/dz the rest. Di Felice's drag (1994, Int. J. Multiphase Flow 20, 153) at the superficial
// slip U = eps |u - v| = v_s:
//   1/2 rho_f C_d(Re) pi R^2 v_s^2 eps^-chi(Re) = eps (rho_p - rho_f) V g,  Re = rho_f d v_s / mu,
// C_d = (0.63 + 4.8 / sqrt(Re))^2 (Dallavalle 1948), chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2);
// alone (eps = 1) the same gives the single sphere's terminal speed u_t. In creeping flow
// (C_d ~ 1/Re, chi = 3.7) v_s / u_t = eps^(1 + chi) = eps^4.7 against Richardson and Zaki's
// eps^4.65; Dallavalle's cross term (C_d Re falls by 3 % from Re_t 0.022 to the suspension's
// Re 0.002 at 0.4) brings the two closer still.
//
// The set-up. The suspension fills a band of the annulus' height, gravity along -z, the ends
// closed: they force the zero net flux (along the periodic theta nothing would). The grid's own
// viscosity is left out (the drag keeps its viscosity: it is the closure's), as in
// falling_sphere_test.cpp's second case: AnnulusFlow's cylinders have no slip, and their shear on
// the back-flow would carry a share of the suspension's weight (a Brinkman layer about a bead
// thick, which cells of 6 mm cannot resolve); without it every wall slips freely, and in a
// uniform suspension the viscous term of the averaged equations vanishes anyway. The beads sit on
// a lattice fitted to the grid, so that the smoothed voidage is uniform in each cell the band
// covers, wherever the lattice has fallen to:
// - one ring of beads at the centre of each radial cell (cells 6 mm wide, rings at 12 and
//   18 mm), the kernel's half-width (1.875 mm) under half a cell: each ring's volume stays in
//   its cell, and none reaches a cylinder to be folded back;
// - 3 q (2 + m) beads evenly round ring m: in proportion to its radius, as the cells' volume is,
//   and each of the 3 cells round takes whole periods of the ring, so its share is exact
//   whatever the kernel;
// - layers 1.875 mm apart, the cells' height and the kernel's half-width: the layers' raised
//   cosines then sum to a constant (a partition of unity), so the voidage of a cell in the band,
//   and the solids' volume below a face in it, do not depend on where the lattice is.
// Per bead 6 mm x 2 pi 6 mm / (3 q) x 1.875 mm: a solid fraction of 0.1 q for 3 mm beads. At 0.4
// they overlap: they are volume and drag here, not bodies. The flow is then one-dimensional,
// u_z(z) the same across r and theta and u_r = u_theta = 0 (checked).
//
// The beads move as one rigid lattice (a fluid-only test: no contacts), one velocity v along z,
// integrated with the forces on the beads of its middle 8 of 24 layers: the 8 layers at each end
// are carried along by the constraint that holds the lattice, their forces taken by it (their
// drag still goes to the fluid). By an edge the voidage rises to 1 over a few kernel widths and a
// bead is less hindered: with those beads' forces the lattice's speed would be off the
// homogeneous one by up to 1 % at 0.1 and 4 % at 0.4 (a static estimate), varying as it falls
// through the cells. What a middle bead feels depends on the lattice within
// 6.5 layer spacings (its samples' faces and cells; their beads' drag; those beads' samples), so
// the middle layers are a homogeneous suspension, exactly.
//
// The exchange, as SolvedSlurry::couple makes it, every coupling interval: (1) the beads and
// their velocity onto the grid, the cells' voidage into the continuity (its rate over the last
// interval: what makes the back-flow); the beads' drag impulses since the last coupling spread as
// their reaction, less what the fluid's implicit drag gave it, a source over the next interval;
// the implicit drag's rate per face K_f = B_f / m_f toward the beads' velocity, B_f their beta
// spread as the reaction; (2) the fluid stepped over the interval; (3) its velocity and pressure
// gradient sampled at the beads (BeadField::fluid_velocity_at_beads, as sample_beads: the push is
// -V grad p); (4) each bead's beta renewed at its slip and voidage (once per interval, as the
// DEM's drag_refresh_steps would), then the lattice over the interval,
// M dv/dt = sum [-(rho_p - rho_f) V g - V dp/dz + beta (u_z - v)], linear in v at the held
// samples and integrated exactly; each bead's impulse is beta (u dt - dz). The beads neither turn
// nor move across, so their Cartesian impulses are their cylindrical ones.
//
// What is exact: once steady, the discrete balance is the closed form above (the implicit drag
// divides the last stage's pressure by 1 + dt K, and the explicit correction gives it back), so
// the settling speed, the flux and the pressure gradient are Di Felice's in model A up to the
// convergence (1e-6 at 0.1 after these runs, by a one-dimensional emulation of the exchange).
// Against Richardson and Zaki (the closed form): v_s / (u_t eps^n) at 0.1, 0.2, 0.3, 0.4 is
// 1.003, 1.005, 1.004, 1.001 at Re_t 0.022 (n 4.65); 1.030, 1.040, 1.026, 0.988 at Re_t 1.68
// (n 4.23); 1.029, 1.046, 1.037, 0.981 at Re_t 22 (n 3.27).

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

constexpr double fluid_density_kg_m3 = 1000.0;
constexpr double bead_density_kg_m3 = 2500.0;
constexpr double bead_radius_m = 1.5e-3;
constexpr double bead_diameter_m = 2.0 * bead_radius_m;
// The lattice and the grid fitted to it (above).
constexpr double ring_spacing_m = 6e-3;       // the cells' width
constexpr double layer_spacing_m = 1.875e-3;  // the cells' height
constexpr double kernel_width_m = layer_spacing_m;
constexpr int first_ring = 2;  // ring m at (first_ring + m) ring spacings from the axis
constexpr int rings = 2;
constexpr int layers = 24;
constexpr int edge_layers = 8;        // at each end: carried, not measured
constexpr int cells_z = 48;           // 90 mm
constexpr int first_layer_cell = 20;  // the lowest layer starts at this cell's centre

AnnulusGrid suspension_grid() {
  return AnnulusGrid({(first_ring - 0.5) * ring_spacing_m,
                      (first_ring + rings - 0.5) * ring_spacing_m, cells_z * layer_spacing_m, rings,
                      3, cells_z});
}

double bead_volume_m3() {
  return 4.0 / 3.0 * pi * bead_radius_m * bead_radius_m * bead_radius_m;
}
// The weight less the buoyancy (Archimedes), its magnitude.
double buoyant_weight_N() {
  return (bead_density_kg_m3 - fluid_density_kg_m3) * bead_volume_m3() * standard_gravity_m_s2;
}
int beads_on_ring(int m, int q) {
  return 3 * q * (first_ring + m);
}
// One bead per ring spacing x arc spacing (2 pi r / (3 q (first_ring + m)), r = (first_ring + m)
// ring spacings) x layer spacing.
double lattice_solid_fraction(int q) {
  return 3.0 * q * bead_volume_m3() /
         (2.0 * pi * ring_spacing_m * ring_spacing_m * layer_spacing_m);
}

struct Lattice {
  std::vector<Vec3> position_m;  // before it falls
  std::vector<int> layer;
};
Lattice suspension_lattice(int q) {
  Lattice out;
  for (int l = 0; l < layers; ++l) {
    const double z_m = (first_layer_cell + l + 0.5) * layer_spacing_m;
    for (int m = 0; m < rings; ++m) {
      const double r_m = (first_ring + m) * ring_spacing_m;
      const int count = beads_on_ring(m, q);
      for (int b = 0; b < count; ++b) {
        out.position_m.push_back(to_cartesian({r_m, (b + 0.5) * 2.0 * pi / count, z_m}));
        out.layer.push_back(l);
      }
    }
  }
  return out;
}
bool in_the_middle(int layer) {
  return layer >= edge_layers && layer < layers - edge_layers;
}

// Di Felice (1994), Int. J. Multiphase Flow 20, 153: on one bead F = 1/2 C_d rho (pi d^2 / 4) U^2
// eps^-chi, U the superficial slip, C_d = (0.63 + 4.8 / sqrt(Re))^2 (Dallavalle 1948) at
// Re = rho d U / mu, chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2).
double di_felice_force_N(double superficial_m_s, double voidage, double viscosity_Pa_s) {
  const double re = fluid_density_kg_m3 * bead_diameter_m * superficial_m_s / viscosity_Pa_s;
  const double a = 0.63 + 4.8 / std::sqrt(re);
  const double l = 1.5 - std::log10(re);
  const double chi = 3.7 - 0.65 * std::exp(-0.5 * l * l);
  return 0.5 * a * a * fluid_density_kg_m3 * pi * bead_radius_m * bead_radius_m * superficial_m_s *
         superficial_m_s * std::pow(voidage, -chi);
}
// The U at which that force is `force_N`, by bisection in log U (the force rises with U).
double superficial_at_force_m_s(double force_N, double voidage, double viscosity_Pa_s) {
  double lo = 1e-9, hi = 10.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = std::sqrt(lo * hi);
    (di_felice_force_N(mid, voidage, viscosity_Pa_s) < force_N ? lo : hi) = mid;
  }
  return std::sqrt(lo * hi);
}
// The single sphere's terminal speed, drag = buoyant weight at eps = 1 (Dallavalle's law).
double terminal_speed_m_s(double viscosity_Pa_s) {
  return superficial_at_force_m_s(buoyant_weight_N(), 1.0, viscosity_Pa_s);
}
// The suspension's settling speed in model A: drag = eps x buoyant weight (above), U = v_s.
double model_settling_speed_m_s(double voidage, double viscosity_Pa_s) {
  return superficial_at_force_m_s(voidage * buoyant_weight_N(), voidage, viscosity_Pa_s);
}
// Richardson & Zaki (1954), Trans. Instn Chem. Engrs 32, 35, without the wall's term (d/D -> 0:
// the free-slip walls here take no drag): n = 4.65 below Re_t 0.2, 4.35 Re_t^-0.03 to 1,
// 4.45 Re_t^-0.1 to 500, 2.39 above; Re_t = rho d u_t / mu.
double richardson_zaki_exponent(double re_t) {
  if (re_t < 0.2) return 4.65;
  if (re_t < 1.0) return 4.35 * std::pow(re_t, -0.03);
  if (re_t < 500.0) return 4.45 * std::pow(re_t, -0.1);
  return 2.39;
}

// A fluid and its coupling: the viscosity (the drag's; the grid has none, above), the coupling
// interval (under the beads' relaxation m / beta and about 1 / K or less) and the couplings run.
struct Regime {
  double viscosity_Pa_s = 0.0;
  double coupling_interval_s = 0.0;
  int couplings = 0;
};

struct Settling {
  double speed_m_s = 0.0;               // -v, down, at the end
  double speed_earlier_m_s = 0.0;       // ... at three quarters of the run
  double fall_m = 0.0;                  // how far the lattice fell
  double fluid_m_s = 0.0;               // mean u_z on the z-faces among the middle layers
  double fluid_spread = 0.0;            // their largest departure from it, of it
  double cross_flow = 0.0;              // the largest |u_r|, |u_theta| anywhere, of the mean u_z
  double pressure_gradient_Pa_m = 0.0;  // mean dp/dz on the same faces
  double drag_share = 0.0;              // the drag on a middle bead, of its buoyant weight (mean)
  double push_share = 0.0;              // its push -V dp/dz, the same
  // The premise: the voidage in the cells among the middle layers and at their beads, the
  // largest departure from the lattice's.
  double cell_voidage_spread = 0.0;
  double bead_voidage_spread = 0.0;
};

Settling settle(int q, const Regime& regime) {
  const AnnulusGrid grid = suspension_grid();
  AnnulusFlowSpec spec;
  spec.density_kg_m3 = fluid_density_kg_m3;
  spec.viscosity_Pa_s = 0.0;
  spec.bottom = EndWall::free_slip;
  spec.top = EndWall::free_slip;
  AnnulusFlow flow(grid, spec);
  BeadField field(grid, kernel_width_m);
  const Lattice lattice = suspension_lattice(q);
  const std::size_t count = lattice.position_m.size();
  const int faces = grid.face_count();
  const double mu = regime.viscosity_Pa_s, interval_s = regime.coupling_interval_s;
  const double volume_m3 = bead_volume_m3(), mass_kg = bead_density_kg_m3 * volume_m3;
  const double lattice_voidage = 1.0 - lattice_solid_fraction(q);
  int middle = 0;
  for (int l : lattice.layer) middle += in_the_middle(l) ? 1 : 0;
  const double middle_mass_kg = middle * mass_kg;

  const std::vector<double> radius_m(count, bead_radius_m);
  std::vector<Vec3> position_m(count), velocity_m_s(count), fluid_m_s(count), gradient_Pa_m(count);
  std::vector<Vec3> impulse_N_s(count);
  std::vector<double> voidage(count), beta_N_s_m(count);
  std::vector<double> implicit_N_s(static_cast<std::size_t>(faces), 0.0);
  std::vector<double> correction_N_s(implicit_N_s.size());
  double drop_m = 0.0, v_m_s = 0.0;  // the lattice's displacement and velocity along z
  Settling out;
  for (int c = 0; c < regime.couplings; ++c) {
    // 1. The lattice onto the grid where it is now; its voidage into the continuity.
    for (std::size_t b = 0; b < count; ++b) {
      position_m[b] = lattice.position_m[b] + Vec3{0.0, 0.0, drop_m};
      velocity_m_s[b] = Vec3{0.0, 0.0, v_m_s};
    }
    field.build(position_m, radius_m, velocity_m_s);
    field.voidage_at_beads(voidage);
    if (c == 0) {
      for (std::size_t b = 0; b < count; ++b) {
        beta_N_s_m[b] = drag_coefficient_N_s_m(DragLaw::di_felice, fluid_density_kg_m3, mu,
                                               bead_radius_m, 0.0, voidage[b]);
      }
    }
    flow.set_voidage(field.cell_voidage(), c > 0 ? interval_s : 0.0);
    std::fill(correction_N_s.begin(), correction_N_s.end(), 0.0);
    if (c > 0) field.add_reaction_forces_N(impulse_N_s, correction_N_s);
    for (std::size_t f = 0; f < correction_N_s.size(); ++f) correction_N_s[f] -= implicit_N_s[f];
    // The drag's rate and target per face, and the correction as a source, as the coupling
    // sets them.
    set_implicit_drag(field, position_m, velocity_m_s, beta_N_s_m, flow);
    set_exchange_source(correction_N_s, interval_s, flow);

    // 2. The fluid over the interval, in stable steps.
    const int substeps =
        std::max(1, static_cast<int>(std::ceil(interval_s / flow.stable_time_step_s())));
    const double h_s = interval_s / substeps;
    std::fill(implicit_N_s.begin(), implicit_N_s.end(), 0.0);
    for (int s = 0; s < substeps; ++s) {
      flow.step(h_s);
      const std::vector<double>& drag = flow.drag_momentum_kg_m_s();
      for (std::size_t f = 0; f < implicit_N_s.size(); ++f) implicit_N_s[f] += drag[f];
    }

    // 3. The fluid at the beads for the interval: its velocity and its pressure's gradient.
    field.fluid_velocity_at_beads(flow.velocity_m_s(), fluid_m_s);
    field.fluid_velocity_at_beads(flow.pressure_gradient_Pa_m(), gradient_Pa_m);

    // 4. Each bead's beta at its slip and voidage; the lattice, driven by its middle beads:
    // M dv/dt = A - B v, A the weights, pushes and beta u_z summed, B the betas, held over the
    // interval: v relaxes toward A / B at the rate B / M.
    double drive_N = 0.0, resistance_N_s_m = 0.0;
    for (std::size_t b = 0; b < count; ++b) {
      const Vec3 slip = fluid_m_s[b] - velocity_m_s[b];
      beta_N_s_m[b] = drag_coefficient_N_s_m(DragLaw::di_felice, fluid_density_kg_m3, mu,
                                             bead_radius_m, norm(slip), voidage[b]);
      if (!in_the_middle(lattice.layer[b])) continue;
      drive_N +=
          -buoyant_weight_N() - volume_m3 * gradient_Pa_m[b].z + beta_N_s_m[b] * fluid_m_s[b].z;
      resistance_N_s_m += beta_N_s_m[b];
    }
    const double rate_1_s = resistance_N_s_m / middle_mass_kg;
    const double terminal_m_s = drive_N / resistance_N_s_m;
    const double decay = std::exp(-rate_1_s * interval_s);
    const double step_m =
        terminal_m_s * interval_s + (v_m_s - terminal_m_s) * (1.0 - decay) / rate_1_s;
    v_m_s = terminal_m_s + (v_m_s - terminal_m_s) * decay;
    drop_m += step_m;
    for (std::size_t b = 0; b < count; ++b) {
      impulse_N_s[b] = (fluid_m_s[b] * interval_s - Vec3{0.0, 0.0, step_m}) * beta_N_s_m[b];
    }
    if (c + 1 == (3 * regime.couplings) / 4) out.speed_earlier_m_s = -v_m_s;
  }
  out.speed_m_s = -v_m_s;
  out.fall_m = -drop_m;

  // The middle layers as the last coupling had them (its samples are still at hand): their
  // beads; the cells and z-faces from the lowest's height to the highest's, all across.
  for (std::size_t b = 0; b < count; ++b) {
    if (!in_the_middle(lattice.layer[b])) continue;
    out.drag_share += beta_N_s_m[b] * (fluid_m_s[b].z - velocity_m_s[b].z) / buoyant_weight_N();
    out.push_share += -volume_m3 * gradient_Pa_m[b].z / buoyant_weight_N();
    out.bead_voidage_spread =
        std::max(out.bead_voidage_spread, std::abs(voidage[b] - lattice_voidage));
  }
  out.drag_share /= middle;
  out.push_share /= middle;
  const double z_low_m = position_m.front().z + edge_layers * layer_spacing_m;
  const double z_high_m = position_m.front().z + (layers - edge_layers - 1) * layer_spacing_m;
  for (int k = 0; k < grid.nz(); ++k) {
    const double z_m = grid.z_centre_m(k);
    if (z_m < z_low_m || z_m > z_high_m) continue;
    for (int j = 0; j < grid.ntheta(); ++j) {
      for (int i = 0; i < grid.nr(); ++i) {
        out.cell_voidage_spread =
            std::max(out.cell_voidage_spread,
                     std::abs(flow.cell_voidage()[grid.cell(i, j, k)] - lattice_voidage));
      }
    }
  }
  const std::vector<double>& u = flow.velocity_m_s();
  const std::vector<double> gradient = flow.pressure_gradient_Pa_m();
  std::vector<int> measured;
  for (int f = 0; f < faces; ++f) {
    const FaceIndex x = grid.face_index(f);
    if (x.kind != FaceKind::z) continue;
    const double z_m = grid.z_face_m(x.k);
    if (z_m >= z_low_m && z_m <= z_high_m) measured.push_back(f);
  }
  for (int f : measured) {
    out.fluid_m_s += u[f] / static_cast<double>(measured.size());
    out.pressure_gradient_Pa_m += gradient[f] / static_cast<double>(measured.size());
  }
  for (int f : measured) {
    out.fluid_spread = std::max(out.fluid_spread, std::abs(u[f] / out.fluid_m_s - 1.0));
  }
  for (int f = 0; f < faces; ++f) {
    if (grid.face_index(f).kind != FaceKind::z)
      out.cross_flow = std::max(out.cross_flow, std::abs(u[f] / out.fluid_m_s));
  }
  return out;
}

// The fractions 0.1 to 0.4 in turn, in a regime whose Re_t lies in (least, most): the premises,
// the model's own settling speed, Richardson and Zaki's.
void expect_richardson_and_zaki(const Regime& regime, double least_re_t, double most_re_t) {
  const double mu = regime.viscosity_Pa_s;
  // Richardson and Zaki's u_t is the sphere's own terminal speed: here Dallavalle's, the model's
  // (falling_sphere_test.cpp has the coupled sphere reach it); Schiller and Naumann's would be
  // 1.3 % lower at Re_t 0.022 and 7 to 8 % higher at 1.7 and 22, a matter of the single sphere.
  const double u_t = terminal_speed_m_s(mu);
  const double re_t = fluid_density_kg_m3 * bead_diameter_m * u_t / mu;
  const double n = richardson_zaki_exponent(re_t);
  ASSERT_GT(re_t, least_re_t);
  ASSERT_LT(re_t, most_re_t);
  for (int q = 1; q <= 4; ++q) {
    const double phi = lattice_solid_fraction(q), eps = 1.0 - phi;
    ASSERT_NEAR(phi, 0.1 * q, 1e-12);
    const Settling s = settle(q, regime);
    const double model_m_s = model_settling_speed_m_s(eps, mu);
    const double rz_m_s = u_t * std::pow(eps, n);
    // (1 - eps) v + eps u, of the beads' flux (v = -speed).
    const double flux = (-phi * s.speed_m_s + eps * s.fluid_m_s) / (phi * s.speed_m_s);
    const double excess_Pa_m =
        -phi * (bead_density_kg_m3 - fluid_density_kg_m3) * standard_gravity_m_s2;
    std::printf(
        "[measured] hindered settling, mu %.3g Pa s, phi %.1f: %.6e m/s down, Di Felice in model "
        "A %.6e (%+.2e; at 3/4 %+.2e; fell %.2f mm), Richardson-Zaki %.6e (u_t %.6e, Re_t "
        "%.4g, n %.4f: %+.4f); back-flow %.6e m/s (net flux %+.1e, across %.1e, off the mean "
        "%.1e), dp/dz %.6e Pa/m of the excess weight's %+.2e; a bead's drag %.6f of its "
        "buoyant weight, its push %.6f; voidage off the lattice's %.1e in the cells, %.1e at "
        "the beads\n",
        mu, phi, s.speed_m_s, model_m_s, s.speed_m_s / model_m_s - 1.0,
        s.speed_earlier_m_s / model_m_s - 1.0, 1e3 * s.fall_m, rz_m_s, u_t, re_t, n,
        s.speed_m_s / rz_m_s - 1.0, s.fluid_m_s, flux, s.cross_flow, s.fluid_spread,
        s.pressure_gradient_Pa_m, s.pressure_gradient_Pa_m / excess_Pa_m - 1.0, s.drag_share,
        s.push_share, s.cell_voidage_spread, s.bead_voidage_spread);
    // The premises: the middle layers a homogeneous suspension, the flow one-dimensional (round-
    // off; a flow sheared by no-slip cylinders would be off by tens of per cent).
    EXPECT_LT(s.cell_voidage_spread, 1e-12);
    EXPECT_LT(s.bead_voidage_spread, 1e-12);
    EXPECT_LT(s.fluid_spread, 1e-6);
    EXPECT_LT(s.cross_flow, 1e-6);
    // Settled: the emulation's slowest case (0.1) is 3e-5 from its end at three quarters.
    EXPECT_NEAR(s.speed_m_s / s.speed_earlier_m_s, 1.0, 1e-3);
    // (a) Model A with Di Felice's drag, as the closed form has it: exact once steady (the
    // emulation: within 1e-6). Without the push -V dp/dz the drag would carry the whole buoyant
    // weight, and the beads fall about 1/eps faster at low Re (11 % at 0.1, 67 % at 0.4); with
    // no back-flow (u = 0) the slip would be v, not v / eps, and the speed 1/eps higher too.
    EXPECT_NEAR(s.speed_m_s / model_m_s, 1.0, 1e-3);
    EXPECT_NEAR(flux, 0.0, 1e-3);
    EXPECT_NEAR(s.pressure_gradient_Pa_m / excess_Pa_m, 1.0, 1e-3);
    EXPECT_NEAR(s.drag_share, eps, 1e-3);
    EXPECT_NEAR(s.push_share, phi, 1e-3);
    // (b) Richardson and Zaki's hindered settling (the closed form's departures in the header).
    EXPECT_NEAR(s.speed_m_s / rz_m_s, 1.0, 0.10);
  }
}

TEST(HinderedSettling, InCreepingFlowTheSuspensionSettlesAtRichardsonAndZakisSpeed) {
  // 1 Pa s (a glycerol): Re_t 0.022, n 4.65. The beads relax in m / beta = 1.0 ms (0.1) to
  // 0.32 ms (0.4), the drag relaxes the fluid at K = 290 to 5100 1/s: 0.25 ms, 12 ms in all.
  expect_richardson_and_zaki({1.0, 2.5e-4, 48}, 0.0, 0.2);
}

TEST(HinderedSettling, NearReynoldsNumberOneTheSuspensionSettlesAtRichardsonAndZakisSpeed) {
  // 0.1 Pa s: Re_t 1.7, n 4.23 (Richardson and Zaki's 1 to 500). m / beta 7.7 to 3.0 ms, K up
  // to 550 1/s: 1.25 ms, 80 ms in all.
  expect_richardson_and_zaki({0.1, 1.25e-3, 64}, 1.0, 500.0);
}

TEST(HinderedSettling, AtReynoldsNumberTwentyTheSuspensionSettlesAtRichardsonAndZakisSpeed) {
  // 0.02 Pa s: Re_t 22, n 3.27. m / beta 22 to 13 ms, K up to 130 1/s: 2.5 ms, 0.2 s in all, in
  // which the lattice falls 5 to 20 mm of the 37 mm below it.
  expect_richardson_and_zaki({0.02, 2.5e-3, 80}, 10.0, 50.0);
}

}  // namespace
}  // namespace stirdem

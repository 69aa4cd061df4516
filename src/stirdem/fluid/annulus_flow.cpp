// SPDX-License-Identifier: MIT
#include "stirdem/fluid/annulus_flow.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace stirdem {

namespace {

// Which wall a strain row lies on: its stress there is the wall's traction.
enum WallTag { interior = 0, inner_wall = 1, outer_wall = 2, end_walls = 3 };

// Where a coordinate falls among nodes first + n h (n = 0..count-1) that lie between the
// walls `lower` and `upper`: nodes lo and hi, value (1 - t) v(lo) + t v(hi); lo = -1 and
// hi = count stand for the walls.
struct Bracket {
  int lo = 0;
  int hi = 0;
  double t = 0.0;
};

Bracket bracket(double x, double first, double h, int count, double lower, double upper) {
  const double last = first + (count - 1) * h;
  if (x <= first) {
    const double t = first > lower ? (x - lower) / (first - lower) : 1.0;
    return {-1, 0, std::clamp(t, 0.0, 1.0)};
  }
  if (x >= last) {
    const double t = upper > last ? (x - last) / (upper - last) : 0.0;
    return {count - 1, count, std::clamp(t, 0.0, 1.0)};
  }
  const double s = (x - first) / h;
  const int lo = std::min(static_cast<int>(std::floor(s)), count - 2);
  return {lo, lo + 1, s - lo};
}

Bracket periodic_bracket(const AnnulusGrid& g, double theta_rad, double first_rad) {
  const double s = (theta_rad - first_rad) / g.dtheta_rad();
  const int lo = static_cast<int>(std::floor(s));
  return {g.wrap_theta(lo), g.wrap_theta(lo + 1), s - lo};
}

// Integral of dr / r^3 from a to b: the resistance to the angular-momentum flux
// r^3 d(u_theta/r)/dr between two radii.
double inverse_cube_integral(double a_m, double b_m) {
  return 0.5 * (1.0 / (a_m * a_m) - 1.0 / (b_m * b_m));
}

}  // namespace

// The discrete strain rates, each a row: gamma_s = sum_f coeff u_f + wall_speed_coeff omega
// (normal strains S_rr, S_thth, S_zz at the cells' centres; engineering shear strains
// gamma = 2 S at the edges), with weights such that Phi = sum_s weight_s gamma_s^2, i.e.
// 2 mu V for a normal strain and mu V for a shear (2 mu S:S = 2 mu sum S_ii^2 + mu sum gamma^2).
// The walls' faces (always zero) are left out of the rows.
struct AnnulusFlow::StrainRows {
  std::vector<int> start{0};
  std::vector<int> face;
  std::vector<double> coeff;
  std::vector<double> force_coeff;  // coeff / (rho V_f), filled once the rows are complete
  std::vector<double> wall_speed_coeff;
  std::vector<double> weight;
  std::vector<int> tag;

  int size() const { return static_cast<int>(weight.size()); }
  void begin(double weight_value, int tag_value, double wall_coeff = 0.0) {
    weight.push_back(weight_value);
    tag.push_back(tag_value);
    wall_speed_coeff.push_back(wall_coeff);
    start.push_back(start.back());
  }
  void add(int face_id, double c) {
    face.push_back(face_id);
    coeff.push_back(c);
    ++start.back();
  }
  double strain(int s, const std::vector<double>& u, double omega_rad_s) const {
    double gamma = wall_speed_coeff[s] * omega_rad_s;
    for (int e = start[s]; e < start[s + 1]; ++e) gamma += coeff[e] * u[face[e]];
    return gamma;
  }

  void add_normal_strains(const AnnulusGrid& g, double mu);
  void add_r_theta_shears(const AnnulusGrid& g, const AnnulusFlowSpec& spec);
  void add_theta_z_shears(const AnnulusGrid& g, const AnnulusFlowSpec& spec);
  void add_r_z_shears(const AnnulusGrid& g, const AnnulusFlowSpec& spec);
};

// S_rr = du_r/dr, S_thth = (1/r) du_theta/dtheta + u_r/r, S_zz = du_z/dz at the centres
// (their sum is the discrete divergence).
void AnnulusFlow::StrainRows::add_normal_strains(const AnnulusGrid& g, double mu) {
  const double dr = g.dr_m(), dth = g.dtheta_rad(), dz = g.dz_m();
  for (int k = 0; k < g.nz(); ++k) {
    for (int j = 0; j < g.ntheta(); ++j) {
      for (int i = 0; i < g.nr(); ++i) {
        const double w = 2.0 * mu * g.cell_volume_m3(i);
        const double r = g.r_centre_m(i);
        begin(w, interior);
        if (i + 1 < g.nr()) add(g.r_face(i + 1, j, k), 1.0 / dr);
        if (i > 0) add(g.r_face(i, j, k), -1.0 / dr);
        begin(w, interior);
        add(g.theta_face(i, j + 1, k), 1.0 / (r * dth));
        add(g.theta_face(i, j, k), -1.0 / (r * dth));
        if (i + 1 < g.nr()) add(g.r_face(i + 1, j, k), 0.5 / r);
        if (i > 0) add(g.r_face(i, j, k), 0.5 / r);
        begin(w, interior);
        if (k + 1 < g.nz()) add(g.z_face(i, j, k + 1), 1.0 / dz);
        if (k > 0) add(g.z_face(i, j, k), -1.0 / dz);
      }
    }
  }
}

// gamma_rtheta = r d(u_theta/r)/dr + (1/r) du_r/dtheta on the r-faces' edges (r_face(i),
// theta_face(j)). The first term as w (u_b/r_b - u_a/r_a) with w = 1 / (r_e^2 I),
// I = int_a^b dr/r^3, and the edge's weight r_e^4 I dtheta dz (about r_e dr dtheta dz), so
// that the force on u_theta is the difference of the angular-momentum fluxes r_e^2 tau and
// both are exact for u_theta = A r + B/r. On the walls, u_theta is the wall's.
void AnnulusFlow::StrainRows::add_r_theta_shears(const AnnulusGrid& g,
                                                 const AnnulusFlowSpec& spec) {
  const double mu = spec.viscosity_Pa_s;
  const double dth = g.dtheta_rad(), dz = g.dz_m();
  for (int k = 0; k < g.nz(); ++k) {
    for (int j = 0; j < g.ntheta(); ++j) {
      for (int i = 0; i <= g.nr(); ++i) {
        const double ra = i == 0 ? g.r_inner_m() : g.r_centre_m(i - 1);
        const double rb = i == g.nr() ? g.r_outer_m() : g.r_centre_m(i);
        const double re = g.r_face_m(i);
        const double integral = inverse_cube_integral(ra, rb);
        const double w = 1.0 / (re * re * integral);
        const double volume = re * re * re * re * integral * dth * dz;
        // (Below the shaft's end the inner boundary takes no shear.)
        if (i == 0 && g.z_centre_m(k) < spec.shaft_from_z_m) continue;
        const int tag_value = i == 0 ? inner_wall : (i == g.nr() ? outer_wall : interior);
        // The inner wall's u_theta / r is omega.
        begin(mu * volume, tag_value, i == 0 ? -w : 0.0);
        if (i < g.nr()) add(g.theta_face(i, j, k), w / rb);
        if (i > 0) add(g.theta_face(i - 1, j, k), -w / ra);
        if (i > 0 && i < g.nr()) {
          add(g.r_face(i, j, k), 1.0 / (re * dth));
          add(g.r_face(i, j - 1, k), -1.0 / (re * dth));
        }
      }
    }
  }
}

// gamma_thetaz = du_theta/dz + (1/r) du_z/dtheta on the z-faces' edges (theta_face(j),
// z_face(k)); on a no-slip end u_theta = 0 half a cell away, on a free-slip end none.
void AnnulusFlow::StrainRows::add_theta_z_shears(const AnnulusGrid& g,
                                                 const AnnulusFlowSpec& spec) {
  const double mu = spec.viscosity_Pa_s;
  const double dr = g.dr_m(), dth = g.dtheta_rad(), dz = g.dz_m();
  for (int k = 0; k <= g.nz(); ++k) {
    const bool bottom = k == 0, top = k == g.nz();
    if ((bottom && spec.bottom == EndWall::free_slip) || (top && spec.top == EndWall::free_slip)) {
      continue;
    }
    const double dz_edge = (bottom || top) ? 0.5 * dz : dz;
    for (int j = 0; j < g.ntheta(); ++j) {
      for (int i = 0; i < g.nr(); ++i) {
        const double r = g.r_centre_m(i);
        begin(mu * r * dr * dth * dz_edge, (bottom || top) ? end_walls : interior);
        if (!top) add(g.theta_face(i, j, k), 1.0 / dz_edge);
        if (!bottom) add(g.theta_face(i, j, k - 1), -1.0 / dz_edge);
        if (!bottom && !top) {
          add(g.z_face(i, j, k), 1.0 / (r * dth));
          add(g.z_face(i, j - 1, k), -1.0 / (r * dth));
        }
      }
    }
  }
}

// gamma_rz = du_r/dz + du_z/dr on the edges (r_face(i), z_face(k)); the corners carry none.
void AnnulusFlow::StrainRows::add_r_z_shears(const AnnulusGrid& g, const AnnulusFlowSpec& spec) {
  const double mu = spec.viscosity_Pa_s;
  const double dr = g.dr_m(), dth = g.dtheta_rad(), dz = g.dz_m();
  for (int k = 0; k <= g.nz(); ++k) {
    const bool bottom = k == 0, top = k == g.nz();
    if ((bottom && spec.bottom == EndWall::free_slip) || (top && spec.top == EndWall::free_slip)) {
      continue;
    }
    const double dz_edge = (bottom || top) ? 0.5 * dz : dz;
    for (int j = 0; j < g.ntheta(); ++j) {
      for (int i = 0; i <= g.nr(); ++i) {
        const bool inner = i == 0, outer = i == g.nr();
        if ((inner || outer) && (bottom || top)) continue;
        if (inner && g.z_face_m(k) < spec.shaft_from_z_m) continue;
        const double dr_edge = (inner || outer) ? 0.5 * dr : dr;
        begin(mu * g.r_face_m(i) * dr_edge * dth * dz_edge, interior);
        if (!inner && !outer) {
          if (!top) add(g.r_face(i, j, k), 1.0 / dz_edge);
          if (!bottom) add(g.r_face(i, j, k - 1), -1.0 / dz_edge);
        }
        if (!bottom && !top) {
          if (!outer) add(g.z_face(i, j, k), 1.0 / dr_edge);
          if (!inner) add(g.z_face(i - 1, j, k), -1.0 / dr_edge);
        }
      }
    }
  }
}

// The pressure Poisson equation, -V div(eps_f grad phi) = -V (div(eps_f u*) + d eps/dt), in
// flux form (symmetric and positive once one cell is pinned): its pattern analysed once, its
// values factored again whenever the voidage is set.
struct AnnulusFlow::PressureSolver {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  Eigen::SparseMatrix<double> matrix;
  Eigen::VectorXd rhs;

  explicit PressureSolver(const AnnulusGrid& g) : rhs(g.cell_count()) {
    assemble(g, std::vector<double>(g.face_count(), 1.0));
    ldlt.analyzePattern(matrix);
    factor();
  }
  void factor() {
    ldlt.factorize(matrix);
    if (ldlt.info() != Eigen::Success) {
      throw std::runtime_error("AnnulusFlow: the pressure operator did not factor");
    }
  }
  void assemble(const AnnulusGrid& g, const std::vector<double>& face_voidage) {
    std::vector<Eigen::Triplet<double>> entries;
    auto link = [&](int a, int b, double conductance) {
      // Cell 0 is pinned (phi = 0): its row and column are the identity.
      if (a != 0) entries.emplace_back(a, a, conductance);
      if (b != 0) entries.emplace_back(b, b, conductance);
      if (a != 0 && b != 0) {
        entries.emplace_back(a, b, -conductance);
        entries.emplace_back(b, a, -conductance);
      }
    };
    const double dr = g.dr_m(), dth = g.dtheta_rad(), dz = g.dz_m();
    for (int k = 0; k < g.nz(); ++k) {
      for (int j = 0; j < g.ntheta(); ++j) {
        for (int i = 0; i < g.nr(); ++i) {
          const int c = g.cell(i, j, k);
          if (i + 1 < g.nr()) {
            link(c, g.cell(i + 1, j, k),
                 face_voidage[g.r_face(i + 1, j, k)] * g.r_face_area_m2(i + 1) / dr);
          }
          link(c, g.cell(i, j + 1, k),
               face_voidage[g.theta_face(i, j + 1, k)] * g.theta_face_area_m2() /
                   (g.r_centre_m(i) * dth));
          if (k + 1 < g.nz()) {
            link(c, g.cell(i, j, k + 1),
                 face_voidage[g.z_face(i, j, k + 1)] * g.z_face_area_m2(i) / dz);
          }
        }
      }
    }
    entries.emplace_back(0, 0, 1.0);
    matrix.resize(g.cell_count(), g.cell_count());
    matrix.setFromTriplets(entries.begin(), entries.end());
  }
};

AnnulusFlow::AnnulusFlow(const AnnulusGrid& grid, const AnnulusFlowSpec& spec)
    : grid_(grid), spec_(spec) {
  if (!(spec.density_kg_m3 > 0.0 && spec.viscosity_Pa_s >= 0.0)) {
    throw std::invalid_argument("AnnulusFlow: need density > 0 and viscosity >= 0");
  }
  const int n = grid_.face_count();
  velocity_m_s_.assign(n, 0.0);
  penal_1_s_.assign(n, 0.0);
  penal_target_m_s_.assign(n, 0.0);
  source_m_s2_.assign(n, 0.0);
  pressure_Pa_.assign(grid_.cell_count(), 0.0);
  cell_voidage_.assign(grid_.cell_count(), 1.0);
  face_voidage_.assign(n, 1.0);
  voidage_rate_1_s_.assign(grid_.cell_count(), 0.0);
  penal_momentum_kg_m_s_.assign(n, 0.0);
  drag_momentum_kg_m_s_.assign(n, 0.0);
  drag_1_s_.assign(n, 0.0);
  drag_target_m_s_.assign(n, 0.0);
  face_volume_m3_.resize(n);
  for (int f = 0; f < n; ++f) {
    face_volume_m3_[f] = grid_.face_volume_m3(f);
    if (!grid_.is_wall_face(f)) active_faces_.push_back(f);
  }
  strains_ = std::make_unique<StrainRows>();
  strains_->add_normal_strains(grid_, spec_.viscosity_Pa_s);
  strains_->add_r_theta_shears(grid_, spec_);
  strains_->add_theta_z_shears(grid_, spec_);
  strains_->add_r_z_shears(grid_, spec_);
  pressure_ = std::make_unique<PressureSolver>(grid_);
  StrainRows& rows = *strains_;
  rows.force_coeff.resize(rows.coeff.size());
  for (std::size_t e = 0; e < rows.coeff.size(); ++e) {
    rows.force_coeff[e] = rows.coeff[e] / (spec_.density_kg_m3 * face_volume_m3_[rows.face[e]]);
  }

  // Gershgorin: the viscous operator M^-1 D^T W D has its eigenvalues below the largest
  // row sum of its magnitudes.
  const StrainRows& s = *strains_;
  std::vector<double> row_sum(n, 0.0);
  for (int q = 0; q < s.size(); ++q) {
    double row_abs = 0.0;
    for (int e = s.start[q]; e < s.start[q + 1]; ++e) row_abs += std::abs(s.coeff[e]);
    for (int e = s.start[q]; e < s.start[q + 1]; ++e) {
      row_sum[s.face[e]] += s.weight[q] * std::abs(s.coeff[e]) * row_abs;
    }
  }
  for (int f : active_faces_) {
    viscous_rate_bound_1_s_ =
        std::max(viscous_rate_bound_1_s_, row_sum[f] / (spec_.density_kg_m3 * face_volume_m3_[f]));
  }
}

AnnulusFlow::~AnnulusFlow() = default;

// Minus the gradient of half the dissipation, per unit mass: a_f = -(1/(rho V_f)) sum_s
// weight_s gamma_s dgamma_s/du_f.
void AnnulusFlow::viscous_acceleration(const std::vector<double>& u, std::vector<double>& a) const {
  const StrainRows& s = *strains_;
  for (int q = 0; q < s.size(); ++q) {
    const double stress = s.weight[q] * s.strain(q, u, inner_speed_rad_s_);
    for (int e = s.start[q]; e < s.start[q + 1]; ++e) {
      a[s.face[e]] -= stress * s.force_coeff[e];
    }
  }
}

// Central fluxes of momentum through each face's control volume, divided by its volume, the
// theta-component's as angular momentum r u_theta; the centrifugal term on u_r. The mass flux
// through a control volume's side is the mean of the cells' face fluxes there, so that it is
// divergence-free whenever the cells are, and the carried value is the mean of the two
// neighbours' (for u_theta: r_s^2 times the mean angular velocity u_theta/r). Then the fluxes
// move kinetic energy and angular momentum about without changing either, and the
// centrifugal term hands u_r exactly the energy the angular-momentum fluxes take from
// u_theta as they move it in r (the discrete form of -u_r u_theta^2/r in the theta-equation;
// in the spirit of Morinishi, Vasilyev & Ogi, J. Comput. Phys. 197, 686, 2004). The walls
// carry no flux.
void AnnulusFlow::advective_acceleration(const std::vector<double>& u,
                                         std::vector<double>& a) const {
  const AnnulusGrid& g = grid_;
  const int nr = g.nr(), nt = g.ntheta(), nz = g.nz();
  const double dr = g.dr_m(), dth = g.dtheta_rad(), dz = g.dz_m();
  auto ur = [&](int i, int j, int k) { return u[g.r_face(i, j, k)]; };
  auto ut = [&](int i, int j, int k) { return u[g.theta_face(i, j, k)]; };
  auto uz = [&](int i, int j, int k) { return u[g.z_face(i, j, k)]; };
  auto omega = [&](int i, int j, int k) { return ut(i, j, k) / g.r_centre_m(i); };
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < nt; ++j) {
      // u_r on the r-faces inside: the control volume from centre i-1 to centre i.
      for (int i = 1; i < nr; ++i) {
        const double rf = g.r_face_m(i);
        auto radial_flux = [&](int c) {  // r u_r at the centre of cell c, per dtheta dz
          return 0.5 * (g.r_face_m(c) * ur(c, j, k) + g.r_face_m(c + 1) * ur(c + 1, j, k));
        };
        const double flux_r = (radial_flux(i) * 0.5 * (ur(i, j, k) + ur(i + 1, j, k)) -
                               radial_flux(i - 1) * 0.5 * (ur(i - 1, j, k) + ur(i, j, k))) *
                              dth * dz;
        const double v_plus = 0.5 * (ut(i - 1, j + 1, k) + ut(i, j + 1, k));
        const double v_minus = 0.5 * (ut(i - 1, j, k) + ut(i, j, k));
        const double flux_theta = (v_plus * 0.5 * (ur(i, j, k) + ur(i, j + 1, k)) -
                                   v_minus * 0.5 * (ur(i, j - 1, k) + ur(i, j, k))) *
                                  dr * dz;
        auto axial_flux = [&](int kf) {  // r u_z on z-face kf, per dr dtheta
          return 0.5 * (g.r_centre_m(i - 1) * uz(i - 1, j, kf) + g.r_centre_m(i) * uz(i, j, kf));
        };
        double flux_z = 0.0;
        if (k + 1 < nz) flux_z += axial_flux(k + 1) * 0.5 * (ur(i, j, k) + ur(i, j, k + 1));
        if (k > 0) flux_z -= axial_flux(k) * 0.5 * (ur(i, j, k - 1) + ur(i, j, k));
        flux_z *= dr * dth;
        // The centrifugal term: (1/(2 dr)) times the mean over the two theta-faces on each
        // side of omega^2 (r_f^2 - r_c^2) (about u_theta^2 / r).
        const double inner_ring = g.r_centre_m(i - 1), outer_ring = g.r_centre_m(i);
        double centrifugal = 0.0;
        for (int jt : {j, j + 1}) {
          const double wi = omega(i - 1, jt, k), wo = omega(i, jt, k);
          centrifugal += wi * wi * (rf * rf - inner_ring * inner_ring) +
                         wo * wo * (outer_ring * outer_ring - rf * rf);
        }
        centrifugal *= 0.25 / dr;
        a[g.r_face(i, j, k)] +=
            -(flux_r + flux_theta + flux_z) / (rf * dr * dth * dz) + centrifugal;
      }
      // u_theta: the control volume from the centre of cell j-1 to that of cell j; the flux
      // of r u_theta.
      for (int i = 0; i < nr; ++i) {
        const double r = g.r_centre_m(i);
        double flux_r = 0.0;
        if (i + 1 < nr) {
          const double rp = g.r_face_m(i + 1);
          flux_r += rp * 0.5 * (ur(i + 1, j - 1, k) + ur(i + 1, j, k)) * rp * rp * 0.5 *
                    (omega(i, j, k) + omega(i + 1, j, k));
        }
        if (i > 0) {
          const double rm = g.r_face_m(i);
          flux_r -= rm * 0.5 * (ur(i, j - 1, k) + ur(i, j, k)) * rm * rm * 0.5 *
                    (omega(i - 1, j, k) + omega(i, j, k));
        }
        flux_r *= dth * dz;
        const double v_plus = 0.5 * (ut(i, j, k) + ut(i, j + 1, k));
        const double v_minus = 0.5 * (ut(i, j - 1, k) + ut(i, j, k));
        const double flux_theta = r * (v_plus * v_plus - v_minus * v_minus) * dr * dz;
        double flux_z = 0.0;
        if (k + 1 < nz) {
          flux_z += 0.5 * (uz(i, j - 1, k + 1) + uz(i, j, k + 1)) * r * 0.5 *
                    (ut(i, j, k) + ut(i, j, k + 1));
        }
        if (k > 0) {
          flux_z -=
              0.5 * (uz(i, j - 1, k) + uz(i, j, k)) * r * 0.5 * (ut(i, j, k - 1) + ut(i, j, k));
        }
        flux_z *= r * dr * dth;
        a[g.theta_face(i, j, k)] -= (flux_r + flux_theta + flux_z) / (r * r * dr * dth * dz);
      }
      // u_z on the z-faces inside: the control volume from centre k-1 to centre k.
      if (k == 0) continue;
      for (int i = 0; i < nr; ++i) {
        const double r = g.r_centre_m(i);
        double flux_r = 0.0;
        if (i + 1 < nr) {
          flux_r += g.r_face_m(i + 1) * 0.5 * (ur(i + 1, j, k - 1) + ur(i + 1, j, k)) * 0.5 *
                    (uz(i, j, k) + uz(i + 1, j, k));
        }
        if (i > 0) {
          flux_r -= g.r_face_m(i) * 0.5 * (ur(i, j, k - 1) + ur(i, j, k)) * 0.5 *
                    (uz(i - 1, j, k) + uz(i, j, k));
        }
        flux_r *= dth * dz;
        const double flux_theta =
            (0.5 * (ut(i, j + 1, k - 1) + ut(i, j + 1, k)) * 0.5 * (uz(i, j, k) + uz(i, j + 1, k)) -
             0.5 * (ut(i, j, k - 1) + ut(i, j, k)) * 0.5 * (uz(i, j - 1, k) + uz(i, j, k))) *
            dr * dz;
        const double w_plus = 0.5 * (uz(i, j, k) + uz(i, j, k + 1));
        const double w_minus = 0.5 * (uz(i, j, k - 1) + uz(i, j, k));
        const double flux_z = (w_plus * w_plus - w_minus * w_minus) * r * dr * dth;
        a[g.z_face(i, j, k)] -= (flux_r + flux_theta + flux_z) / (r * dr * dth * dz);
      }
    }
  }
}

std::vector<double> AnnulusFlow::acceleration(const std::vector<double>& u) const {
  std::vector<double> a(u.size(), 0.0);
  viscous_acceleration(u, a);
  advective_acceleration(u, a);
  for (int f : active_faces_) a[f] += source_m_s2_[f];
  return a;
}

// One forward-Euler stage of the Runge-Kutta scheme with the penalisation implicit, blended
// with the step's start, then projected.
// The penalisation's change of the face, dt k (u_s - v), is its momentum given in the stage;
// `weight_in_step` the stage's weight in the step's result (1/6, 1/6, 2/3).
void AnnulusFlow::stage(const std::vector<double>& u_old, double weight_old,
                        const std::vector<double>& a, double dt, double weight_in_step,
                        std::vector<double>& u_stage) {
  for (int f : active_faces_) {
    const double k = penal_1_s_[f], kd = drag_1_s_[f];
    const double v =
        (u_stage[f] + dt * a[f] + dt * k * penal_target_m_s_[f] + dt * kd * drag_target_m_s_[f]) /
        (1.0 + dt * (k + kd));
    const double mass = weight_in_step * face_mass_kg(f) * dt;
    const double push = mass * k * (penal_target_m_s_[f] - v);
    penal_momentum_kg_m_s_[f] += push;
    penal_kinetic_J_ += push * 0.5 * (v + u_stage[f] + dt * a[f]);
    drag_momentum_kg_m_s_[f] += mass * kd * (drag_target_m_s_[f] - v);
    u_stage[f] = weight_old * u_old[f] + (1.0 - weight_old) * v;
  }
  project(u_stage, (1.0 - weight_old) * dt);
}

void AnnulusFlow::step(double time_step_s) {
  if (!(time_step_s > 0.0)) throw std::invalid_argument("AnnulusFlow::step: need dt > 0");
  // Shu & Osher (1988): u1 = u + dt L(u); u2 = 3/4 u + 1/4 (u1 + dt L(u1));
  // u' = 1/3 u + 2/3 (u2 + dt L(u2)), each stage projected.
  std::fill(penal_momentum_kg_m_s_.begin(), penal_momentum_kg_m_s_.end(), 0.0);
  std::fill(drag_momentum_kg_m_s_.begin(), drag_momentum_kg_m_s_.end(), 0.0);
  penal_kinetic_J_ = 0.0;
  const std::vector<double> u0 = velocity_m_s_;
  std::vector<double> u1 = u0;
  stage(u0, 0.0, acceleration(u0), time_step_s, 1.0 / 6.0, u1);
  std::vector<double> u2 = u1;
  stage(u0, 0.75, acceleration(u1), time_step_s, 1.0 / 6.0, u2);
  std::vector<double>& u3 = velocity_m_s_;
  u3 = u2;
  stage(u0, 1.0 / 3.0, acceleration(u2), time_step_s, 2.0 / 3.0, u3);
  time_s_ += time_step_s;
}

std::vector<double> AnnulusFlow::divergence_1_s(const std::vector<double>& u) const {
  const AnnulusGrid& g = grid_;
  std::vector<double> div(g.cell_count());
  for (int k = 0; k < g.nz(); ++k) {
    for (int j = 0; j < g.ntheta(); ++j) {
      for (int i = 0; i < g.nr(); ++i) {
        auto flux = [&](int f) { return face_voidage_[f] * u[f]; };
        const double outflow =
            g.r_face_area_m2(i + 1) * flux(g.r_face(i + 1, j, k)) -
            g.r_face_area_m2(i) * flux(g.r_face(i, j, k)) +
            g.theta_face_area_m2() *
                (flux(g.theta_face(i, j + 1, k)) - flux(g.theta_face(i, j, k))) +
            g.z_face_area_m2(i) * (flux(g.z_face(i, j, k + 1)) - flux(g.z_face(i, j, k)));
        const int c = g.cell(i, j, k);
        div[c] = outflow / g.cell_volume_m3(i) + voidage_rate_1_s_[c];
      }
    }
  }
  return div;
}

// Solves -V div(eps_f grad phi) = -V (div(eps_f u) + d eps/dt), then u <- u - grad phi; the
// pressure is rho phi / dt.
void AnnulusFlow::project(std::vector<double>& u, double dt_effective_s) {
  const AnnulusGrid& g = grid_;
  const std::vector<double> div = divergence_1_s(u);
  Eigen::VectorXd& rhs = pressure_->rhs;
  double mean = 0.0;
  for (int c = 0; c < g.cell_count(); ++c) {
    rhs[c] = -div[c] * g.cell_volume_m3(c % g.nr());
    mean += rhs[c];
  }
  // The walls are closed: the outflows sum to zero but for round-off (and for a rate of the
  // voidage whose sum is not zero: beads that came or went), which would otherwise all land in
  // the pinned cell.
  mean /= g.cell_count();
  for (int c = 0; c < g.cell_count(); ++c) rhs[c] -= mean;
  rhs[0] = 0.0;
  const Eigen::VectorXd phi = pressure_->ldlt.solve(rhs);
  const double dr = g.dr_m(), dth = g.dtheta_rad(), dz = g.dz_m();
  for (int k = 0; k < g.nz(); ++k) {
    for (int j = 0; j < g.ntheta(); ++j) {
      for (int i = 0; i < g.nr(); ++i) {
        const double p = phi[g.cell(i, j, k)];
        if (i > 0) u[g.r_face(i, j, k)] -= (p - phi[g.cell(i - 1, j, k)]) / dr;
        u[g.theta_face(i, j, k)] -= (p - phi[g.cell(i, j - 1, k)]) / (g.r_centre_m(i) * dth);
        if (k > 0) u[g.z_face(i, j, k)] -= (p - phi[g.cell(i, j, k - 1)]) / dz;
      }
    }
  }
  if (dt_effective_s > 0.0) {
    for (int c = 0; c < g.cell_count(); ++c) {
      pressure_Pa_[c] = spec_.density_kg_m3 * phi[c] / dt_effective_s;
    }
  }
}

void AnnulusFlow::project() {
  for (int f = 0; f < grid_.face_count(); ++f) {
    if (grid_.is_wall_face(f)) velocity_m_s_[f] = 0.0;
  }
  project(velocity_m_s_, 0.0);
}

double AnnulusFlow::stable_time_step_s(double safety) const {
  const AnnulusGrid& g = grid_;
  double rate_r = 0.0, rate_theta = std::abs(inner_speed_rad_s_) / g.dtheta_rad(), rate_z = 0.0;
  for (int f : active_faces_) {
    const FaceIndex x = g.face_index(f);
    const double v = std::abs(velocity_m_s_[f]);
    if (x.kind == FaceKind::r) rate_r = std::max(rate_r, v / g.dr_m());
    if (x.kind == FaceKind::theta) {
      rate_theta = std::max(rate_theta, v / (g.r_centre_m(x.i) * g.dtheta_rad()));
    }
    if (x.kind == FaceKind::z) rate_z = std::max(rate_z, v / g.dz_m());
  }
  // The three-stage scheme is stable to |lambda dt| = sqrt(3) on the imaginary axis
  // (advection) and to 2.51 on the negative real axis (diffusion).
  const double rate =
      (rate_r + rate_theta + rate_z) / std::sqrt(3.0) + viscous_rate_bound_1_s_ / 2.51;
  return rate > 0.0 ? safety / rate : std::numeric_limits<double>::infinity();
}

// The torque on the wall from the shear stresses of its rows: minus the angular momentum
// the rows' forces give the fluid's u_theta faces, sum r_f weight gamma dgamma/du_f.
double AnnulusFlow::wall_torque(int tag) const {
  const StrainRows& s = *strains_;
  double torque = 0.0;
  for (int q = 0; q < s.size(); ++q) {
    if (s.tag[q] != tag) continue;
    const double stress = s.weight[q] * s.strain(q, velocity_m_s_, inner_speed_rad_s_);
    for (int e = s.start[q]; e < s.start[q + 1]; ++e) {
      const FaceIndex f = grid_.face_index(s.face[e]);
      if (f.kind == FaceKind::theta) torque += grid_.r_centre_m(f.i) * stress * s.coeff[e];
    }
  }
  return torque;
}

double AnnulusFlow::inner_wall_torque_N_m() const {
  return -wall_torque(inner_wall);
}
double AnnulusFlow::outer_wall_torque_N_m() const {
  return wall_torque(outer_wall);
}
double AnnulusFlow::end_walls_torque_N_m() const {
  return wall_torque(end_walls);
}

double AnnulusFlow::kinetic_energy_J() const {
  double sum = 0.0;
  for (int f : active_faces_) sum += face_mass_kg(f) * velocity_m_s_[f] * velocity_m_s_[f];
  return 0.5 * sum;
}

void AnnulusFlow::set_voidage(std::span<const double> cell_voidage, double interval_s) {
  const AnnulusGrid& g = grid_;
  if (cell_voidage.size() != cell_voidage_.size()) {
    throw std::invalid_argument("AnnulusFlow::set_voidage: one value per cell");
  }
  for (int c = 0; c < g.cell_count(); ++c) {
    voidage_rate_1_s_[c] =
        interval_s > 0.0 ? (cell_voidage[c] - cell_voidage_[c]) / interval_s : 0.0;
    cell_voidage_[c] = cell_voidage[c];
  }
  // A face's: the mean of the two cells it parts; a wall face's, its cell's.
  for (int f = 0; f < g.face_count(); ++f) {
    const FaceIndex x = g.face_index(f);
    double a = 0.0, b = 0.0;
    switch (x.kind) {
      case FaceKind::r:
        a = cell_voidage_[g.cell(std::max(x.i - 1, 0), x.j, x.k)];
        b = cell_voidage_[g.cell(std::min(x.i, g.nr() - 1), x.j, x.k)];
        break;
      case FaceKind::theta:
        a = cell_voidage_[g.cell(x.i, x.j - 1, x.k)];
        b = cell_voidage_[g.cell(x.i, x.j, x.k)];
        break;
      case FaceKind::z:
        a = cell_voidage_[g.cell(x.i, x.j, std::max(x.k - 1, 0))];
        b = cell_voidage_[g.cell(x.i, x.j, std::min(x.k, g.nz() - 1))];
        break;
    }
    face_voidage_[f] = 0.5 * (a + b);
  }
  pressure_->assemble(g, face_voidage_);
  pressure_->factor();
}

std::vector<double> AnnulusFlow::pressure_gradient_Pa_m() const {
  const AnnulusGrid& g = grid_;
  std::vector<double> grad(g.face_count(), 0.0);
  const std::vector<double>& p = pressure_Pa_;
  for (int k = 0; k < g.nz(); ++k) {
    for (int j = 0; j < g.ntheta(); ++j) {
      for (int i = 0; i < g.nr(); ++i) {
        const double here = p[g.cell(i, j, k)];
        if (i > 0) grad[g.r_face(i, j, k)] = (here - p[g.cell(i - 1, j, k)]) / g.dr_m();
        grad[g.theta_face(i, j, k)] =
            (here - p[g.cell(i, j - 1, k)]) / (g.r_centre_m(i) * g.dtheta_rad());
        if (k > 0) grad[g.z_face(i, j, k)] = (here - p[g.cell(i, j, k - 1)]) / g.dz_m();
      }
    }
  }
  return grad;
}

double AnnulusFlow::viscous_dissipation_W() const {
  const StrainRows& s = *strains_;
  double sum = 0.0;
  for (int q = 0; q < s.size(); ++q) {
    const double gamma = s.strain(q, velocity_m_s_, inner_speed_rad_s_);
    sum += s.weight[q] * gamma * gamma;
  }
  return sum;
}

double AnnulusFlow::max_divergence_1_s() const {
  double most = 0.0;
  for (double d : divergence_1_s(velocity_m_s_)) most = std::max(most, std::abs(d));
  return most;
}

// One component at (r, theta, z): trilinear among its nodes, the walls' values at the walls
// (no slip: the wall's velocity; free slip: the tangential component's nearest value).
double AnnulusFlow::component_at(FaceKind kind, double r_m, double theta_rad, double z_m) const {
  const AnnulusGrid& g = grid_;
  const int nr = g.nr(), nz = g.nz();
  const double r1 = g.r_inner_m(), r2 = g.r_outer_m(), h = g.height_m();
  const bool r_on_faces = kind == FaceKind::r, z_on_faces = kind == FaceKind::z;
  const Bracket br = r_on_faces ? bracket(r_m, r1, g.dr_m(), nr + 1, r1, r2)
                                : bracket(r_m, g.r_centre_m(0), g.dr_m(), nr, r1, r2);
  const Bracket bt =
      periodic_bracket(g, theta_rad, kind == FaceKind::theta ? 0.0 : 0.5 * g.dtheta_rad());
  const Bracket bz = z_on_faces ? bracket(z_m, 0.0, g.dz_m(), nz + 1, 0.0, h)
                                : bracket(z_m, g.z_centre_m(0), g.dz_m(), nz, 0.0, h);
  auto value = [&](int i, int j, int k) {
    const int r_count = r_on_faces ? nr + 1 : nr;
    const int z_count = z_on_faces ? nz + 1 : nz;
    if (i < 0 || i >= r_count) {
      if (kind == FaceKind::theta && i < 0) {
        if (g.z_centre_m(std::clamp(k, 0, nz - 1)) >= spec_.shaft_from_z_m)
          return inner_speed_rad_s_ * r1;
        i = 0;  // (free slip below the shaft's end: the nearest value)
      } else {
        return 0.0;
      }
      return 0.0;
    }
    if (k < 0 || k >= z_count) {
      const EndWall wall = k < 0 ? spec_.bottom : spec_.top;
      if (kind == FaceKind::z || wall == EndWall::no_slip) return 0.0;
      k = k < 0 ? 0 : nz - 1;
    }
    switch (kind) {
      case FaceKind::r:
        return velocity_m_s_[g.r_face(i, j, k)];
      case FaceKind::theta:
        return velocity_m_s_[g.theta_face(i, j, k)];
      case FaceKind::z:
        break;
    }
    return velocity_m_s_[g.z_face(i, j, k)];
  };
  double sum = 0.0;
  for (int a = 0; a < 2; ++a) {
    const double wr = a == 0 ? 1.0 - br.t : br.t;
    for (int b = 0; b < 2; ++b) {
      const double wt = b == 0 ? 1.0 - bt.t : bt.t;
      for (int c = 0; c < 2; ++c) {
        const double wz = c == 0 ? 1.0 - bz.t : bz.t;
        const double w = wr * wt * wz;
        if (w != 0.0) {
          sum += w * value(a == 0 ? br.lo : br.hi, b == 0 ? bt.lo : bt.hi, c == 0 ? bz.lo : bz.hi);
        }
      }
    }
  }
  return sum;
}

Vec3 AnnulusFlow::velocity_at(const Vec3& x_m) const {
  const CylindricalPoint p = to_cylindrical(x_m);
  const double r = std::clamp(p.r_m, grid_.r_inner_m(), grid_.r_outer_m());
  const double z = std::clamp(p.z_m, 0.0, grid_.height_m());
  const double u_r = component_at(FaceKind::r, r, p.theta_rad, z);
  const double u_theta = component_at(FaceKind::theta, r, p.theta_rad, z);
  const double u_z = component_at(FaceKind::z, r, p.theta_rad, z);
  const double c = std::cos(p.theta_rad), s = std::sin(p.theta_rad);
  return {u_r * c - u_theta * s, u_r * s + u_theta * c, u_z};
}

double AnnulusFlow::u_theta_at(double r_m, double z_m) const {
  const double r = std::clamp(r_m, grid_.r_inner_m(), grid_.r_outer_m());
  const double z = std::clamp(z_m, 0.0, grid_.height_m());
  double sum = 0.0;
  for (int j = 0; j < grid_.ntheta(); ++j) {
    sum += component_at(FaceKind::theta, r, grid_.theta_face_rad(j), z);
  }
  return sum / grid_.ntheta();
}

}  // namespace stirdem

// SPDX-License-Identifier: MIT
#include "stirdem/fluid/bead_field.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "stirdem/core/constants.hpp"

namespace stirdem {

namespace {

// The raised cosine's integral from -h to s: (1 + s/h + sin(pi s/h)/pi) / 2 inside the
// support (the antiderivative of (1 + cos(pi s/h)) / (2h)).
double kernel_cdf(double s, double h) {
  if (s <= -h) return 0.0;
  if (s >= h) return 1.0;
  return 0.5 + 0.5 * s / h + std::sin(pi * s / h) / (2.0 * pi);
}

// The kernel centred at x over [a, b].
double kernel_integral(double x, double h, double a, double b) {
  return kernel_cdf(b - x, h) - kernel_cdf(a - x, h);
}

void normalise(BeadField::Weights1D& w) {
  double sum = 0.0;
  for (double v : w.weight) sum += v;
  for (double& v : w.weight) v /= sum;
}

// One bounded direction [lo, hi] of n cells of width d; the intervals m = 0..count-1 are
// [lo + (m + shift) d, lo + (m + 1 + shift) d] cut to [lo, hi]: the cells for shift 0,
// count n; the staggered faces' control volumes (half ones at the walls) for shift -1/2,
// count n + 1. The kernel's parts beyond lo and hi mirrored back in.
void bounded_weights(double x, double h, double lo, double hi, double d, int count, double shift,
                     BeadField::Weights1D& out) {
  out.clear();
  const int first = std::max(0, static_cast<int>(std::floor((x - h - lo) / d - shift)));
  const int last = std::min(count - 1, static_cast<int>(std::floor((x + h - lo) / d - shift)));
  for (int m = first; m <= last; ++m) {
    const double a = std::max(lo, lo + (m + shift) * d);
    const double b = std::min(hi, lo + (m + 1 + shift) * d);
    const double w = kernel_integral(x, h, a, b) +
                     kernel_integral(x, h, 2.0 * lo - b, 2.0 * lo - a) +
                     kernel_integral(x, h, 2.0 * hi - b, 2.0 * hi - a);
    out.index.push_back(m);
    out.weight.push_back(w);
  }
  normalise(out);
}

// The periodic theta: intervals [(m + shift) d, (m + 1 + shift) d], m unwrapped (the grid
// wraps it); a kernel spanning the whole circle lists one interval twice, which the linear
// sums take in their stride.
void periodic_weights(double x, double h, double d, double shift, BeadField::Weights1D& out) {
  out.clear();
  const int first = static_cast<int>(std::floor((x - h) / d - shift));
  const int last = static_cast<int>(std::floor((x + h) / d - shift));
  for (int m = first; m <= last; ++m) {
    out.index.push_back(m);
    out.weight.push_back(kernel_integral(x, h, (m + shift) * d, (m + 1 + shift) * d));
  }
  normalise(out);
}

// The normal component's wall faces 0 and count - 1 carry no flow: their weight to the
// next face in.
void fold_wall_faces(const BeadField::Weights1D& faces, int count, BeadField::Weights1D& out) {
  out.clear();
  for (std::size_t n = 0; n < faces.index.size(); ++n) {
    const int m = std::clamp(faces.index[n], 1, count - 2);
    out.index.push_back(m);
    out.weight.push_back(faces.weight[n]);
  }
}

// The volume of a sphere, 4/3 pi r^3.
double sphere_volume_m3(double radius_m) {
  return 4.0 / 3.0 * pi * radius_m * radius_m * radius_m;
}

}  // namespace

BeadField::BeadField(const AnnulusGrid& grid, double kernel_width_m)
    : grid_(grid), kernel_width_m_(kernel_width_m) {
  if (!(kernel_width_m > 0.0) || grid.nr() < 2 || grid.nz() < 2) {
    throw std::invalid_argument("BeadField: need kernel_width_m > 0, nr >= 2, nz >= 2");
  }
  face_volume_m3_.resize(grid.face_count());
  for (int f = 0; f < grid.face_count(); ++f) face_volume_m3_[f] = grid.face_volume_m3(f);
  const int nt = grid.ntheta();
  cos_theta_centre_.resize(nt);
  sin_theta_centre_.resize(nt);
  cos_theta_face_.resize(nt);
  sin_theta_face_.resize(nt);
  for (int j = 0; j < nt; ++j) {
    cos_theta_centre_[j] = std::cos(grid.theta_centre_rad(j));
    sin_theta_centre_[j] = std::sin(grid.theta_centre_rad(j));
    cos_theta_face_[j] = std::cos(grid.theta_face_rad(j));
    sin_theta_face_[j] = std::sin(grid.theta_face_rad(j));
  }
}

BeadField::Bead BeadField::bead_at(const Vec3& x_m) const {
  CylindricalPoint p = to_cylindrical(x_m);
  p.r_m = std::clamp(p.r_m, grid_.r_inner_m(), grid_.r_outer_m());
  p.z_m = std::clamp(p.z_m, 0.0, grid_.height_m());
  return {p, std::cos(p.theta_rad), std::sin(p.theta_rad)};
}

void BeadField::stencil(const CylindricalPoint& p, Stencil& s) const {
  const AnnulusGrid& g = grid_;
  const double h = kernel_width_m_;
  bounded_weights(p.r_m, h, g.r_inner_m(), g.r_outer_m(), g.dr_m(), g.nr(), 0.0, s.r_cell);
  bounded_weights(p.r_m, h, g.r_inner_m(), g.r_outer_m(), g.dr_m(), g.nr() + 1, -0.5, s.r_face);
  fold_wall_faces(s.r_face, g.nr() + 1, s.r_face_momentum);
  // The arc length h at the bead's radius, at most the whole circle.
  const double h_theta = std::min(h / p.r_m, pi);
  periodic_weights(p.theta_rad, h_theta, g.dtheta_rad(), 0.0, s.theta_cell);
  periodic_weights(p.theta_rad, h_theta, g.dtheta_rad(), -0.5, s.theta_face);
  bounded_weights(p.z_m, h, 0.0, g.height_m(), g.dz_m(), g.nz(), 0.0, s.z_cell);
  bounded_weights(p.z_m, h, 0.0, g.height_m(), g.dz_m(), g.nz() + 1, -0.5, s.z_face);
  fold_wall_faces(s.z_face, g.nz() + 1, s.z_face_momentum);
}

void BeadField::build(std::span<const Vec3> position_m, std::span<const double> radius_m,
                      std::span<const Vec3> velocity_m_s) {
  if (radius_m.size() != position_m.size() || velocity_m_s.size() != position_m.size()) {
    throw std::invalid_argument("BeadField::build: spans of different sizes");
  }
  const AnnulusGrid& g = grid_;
  bead_.resize(position_m.size());
  // Accumulated as the solids' volume (cells, faces) and volume times velocity (faces).
  cell_solid_fraction_.assign(g.cell_count(), 0.0);
  face_solid_fraction_.assign(g.face_count(), 0.0);
  face_solid_velocity_m_s_.assign(g.face_count(), 0.0);
  std::vector<double>& cell_volume = cell_solid_fraction_;
  std::vector<double>& face_volume = face_solid_fraction_;
  std::vector<double>& face_momentum = face_solid_velocity_m_s_;
  Stencil s;
  for (std::size_t b = 0; b < position_m.size(); ++b) {
    bead_[b] = bead_at(position_m[b]);
    stencil(bead_[b].at, s);
    const double volume_m3 = sphere_volume_m3(radius_m[b]);
    const Vec3& v = velocity_m_s[b];
    for (std::size_t kk = 0; kk < s.z_cell.index.size(); ++kk) {
      const int k = s.z_cell.index[kk];
      const double wk = volume_m3 * s.z_cell.weight[kk];
      for (std::size_t jj = 0; jj < s.theta_cell.index.size(); ++jj) {
        const int j = s.theta_cell.index[jj];
        const double wjk = wk * s.theta_cell.weight[jj];
        for (std::size_t ii = 0; ii < s.r_cell.index.size(); ++ii) {
          cell_volume[g.cell(s.r_cell.index[ii], j, k)] += wjk * s.r_cell.weight[ii];
        }
        // The r-faces at this cell's theta: u_r = v . e_r(theta_j).
        const int jw = g.wrap_theta(j);
        const double v_r = v.x * cos_theta_centre_[jw] + v.y * sin_theta_centre_[jw];
        for (std::size_t ii = 0; ii < s.r_face.index.size(); ++ii) {
          const int f = g.r_face(s.r_face.index[ii], j, k);
          const double w = wjk * s.r_face.weight[ii];
          face_volume[f] += w;
          face_momentum[f] += w * v_r;
        }
      }
      // The theta-faces: u_theta = v . e_theta(theta_face_j).
      for (std::size_t jj = 0; jj < s.theta_face.index.size(); ++jj) {
        const int j = s.theta_face.index[jj];
        const int jw = g.wrap_theta(j);
        const double wjk = wk * s.theta_face.weight[jj];
        const double v_theta = -v.x * sin_theta_face_[jw] + v.y * cos_theta_face_[jw];
        for (std::size_t ii = 0; ii < s.r_cell.index.size(); ++ii) {
          const int f = g.theta_face(s.r_cell.index[ii], j, k);
          const double w = wjk * s.r_cell.weight[ii];
          face_volume[f] += w;
          face_momentum[f] += w * v_theta;
        }
      }
    }
    for (std::size_t kk = 0; kk < s.z_face.index.size(); ++kk) {
      const int k = s.z_face.index[kk];
      const double wk = volume_m3 * s.z_face.weight[kk];
      for (std::size_t jj = 0; jj < s.theta_cell.index.size(); ++jj) {
        const int j = s.theta_cell.index[jj];
        const double wjk = wk * s.theta_cell.weight[jj];
        for (std::size_t ii = 0; ii < s.r_cell.index.size(); ++ii) {
          const int f = g.z_face(s.r_cell.index[ii], j, k);
          const double w = wjk * s.r_cell.weight[ii];
          face_volume[f] += w;
          face_momentum[f] += w * v.z;
        }
      }
    }
  }
  cell_voidage_.resize(g.cell_count());
  for (int k = 0; k < g.nz(); ++k) {
    for (int j = 0; j < g.ntheta(); ++j) {
      for (int i = 0; i < g.nr(); ++i) {
        const int c = g.cell(i, j, k);
        cell_solid_fraction_[c] = cell_volume[c] / g.cell_volume_m3(i);
        cell_voidage_[c] = std::max(1.0 - cell_solid_fraction_[c], kLeastVoidage);
      }
    }
  }
  for (int f = 0; f < g.face_count(); ++f) {
    const double volume_m3 = face_volume[f];
    face_solid_velocity_m_s_[f] = volume_m3 > 0.0 ? face_momentum[f] / volume_m3 : 0.0;
    face_solid_fraction_[f] = volume_m3 / face_volume_m3_[f];
  }
}

double BeadField::solid_volume_m3() const {
  double sum = 0.0;
  for (int k = 0; k < grid_.nz(); ++k) {
    for (int j = 0; j < grid_.ntheta(); ++j) {
      for (int i = 0; i < grid_.nr(); ++i) {
        sum += cell_solid_fraction_[grid_.cell(i, j, k)] * grid_.cell_volume_m3(i);
      }
    }
  }
  return sum;
}

// Each velocity face a bead's momentum weights reach, with its weight: f(face, kind, weight,
// i), i the face's radial index (a theta-face's weight is still to be divided by its radius).
// The spreading of forces and the reading of velocities both walk it, so that they are each
// other's transpose.
template <class F>
void BeadField::for_each_momentum_face(const Stencil& s, F&& f) const {
  const AnnulusGrid& g = grid_;
  for (std::size_t kk = 0; kk < s.z_cell.index.size(); ++kk) {
    const int k = s.z_cell.index[kk];
    const double wk = s.z_cell.weight[kk];
    for (std::size_t jj = 0; jj < s.theta_cell.index.size(); ++jj) {
      const int j = s.theta_cell.index[jj];
      const double wjk = wk * s.theta_cell.weight[jj];
      for (std::size_t ii = 0; ii < s.r_face_momentum.index.size(); ++ii) {
        const int i = s.r_face_momentum.index[ii];
        f(g.r_face(i, j, k), FaceKind::r, wjk * s.r_face_momentum.weight[ii], i);
      }
    }
    for (std::size_t jj = 0; jj < s.theta_face.index.size(); ++jj) {
      const int j = s.theta_face.index[jj];
      const double wjk = wk * s.theta_face.weight[jj];
      for (std::size_t ii = 0; ii < s.r_cell.index.size(); ++ii) {
        const int i = s.r_cell.index[ii];
        f(g.theta_face(i, j, k), FaceKind::theta, wjk * s.r_cell.weight[ii], i);
      }
    }
  }
  for (std::size_t kk = 0; kk < s.z_face_momentum.index.size(); ++kk) {
    const int k = s.z_face_momentum.index[kk];
    const double wk = s.z_face_momentum.weight[kk];
    for (std::size_t jj = 0; jj < s.theta_cell.index.size(); ++jj) {
      const int j = s.theta_cell.index[jj];
      const double wjk = wk * s.theta_cell.weight[jj];
      for (std::size_t ii = 0; ii < s.r_cell.index.size(); ++ii) {
        const int i = s.r_cell.index[ii];
        f(g.z_face(i, j, k), FaceKind::z, wjk * s.r_cell.weight[ii], i);
      }
    }
  }
}

void BeadField::add_reaction_forces_N(std::span<const Vec3> force_on_bead_N,
                                      std::span<double> face_force_N) const {
  if (force_on_bead_N.size() != bead_.size() ||
      face_force_N.size() != static_cast<std::size_t>(grid_.face_count())) {
    throw std::invalid_argument("BeadField::add_reaction_forces_N: wrong sizes");
  }
  Stencil s;
  for (std::size_t b = 0; b < bead_.size(); ++b) {
    const Bead& bead = bead_[b];
    stencil(bead.at, s);
    const Vec3& F = force_on_bead_N[b];
    // The bead's force in its own cylindrical components, negated: the fluid's share; its
    // azimuthal part as the torque kept (face f takes w_f T / r_f).
    const double f_r = -(F.x * bead.cos_theta + F.y * bead.sin_theta);
    const double torque_N_m = -bead.at.r_m * (-F.x * bead.sin_theta + F.y * bead.cos_theta);
    for_each_momentum_face(s, [&](int face, FaceKind kind, double w, int i) {
      if (kind == FaceKind::r)
        face_force_N[face] += w * f_r;
      else if (kind == FaceKind::theta)
        face_force_N[face] += w * torque_N_m / grid_.r_centre_m(i);
      else
        face_force_N[face] -= w * F.z;
    });
  }
}

void BeadField::fluid_velocity_at_beads(std::span<const double> face_velocity_m_s,
                                        std::span<Vec3> velocity_m_s) const {
  if (velocity_m_s.size() != bead_.size() ||
      face_velocity_m_s.size() != static_cast<std::size_t>(grid_.face_count())) {
    throw std::invalid_argument("BeadField::fluid_velocity_at_beads: wrong sizes");
  }
  Stencil s;
  for (std::size_t b = 0; b < bead_.size(); ++b) {
    const Bead& bead = bead_[b];
    stencil(bead.at, s);
    // (The angular velocity u_theta / r: the transpose of the torque's spreading.)
    double u_r = 0.0, omega_rad_s = 0.0, u_z = 0.0;
    for_each_momentum_face(s, [&](int face, FaceKind kind, double w, int i) {
      if (kind == FaceKind::r)
        u_r += w * face_velocity_m_s[face];
      else if (kind == FaceKind::theta)
        omega_rad_s += w * face_velocity_m_s[face] / grid_.r_centre_m(i);
      else
        u_z += w * face_velocity_m_s[face];
    });
    const double u_theta = bead.at.r_m * omega_rad_s;
    velocity_m_s[b] = {u_r * bead.cos_theta - u_theta * bead.sin_theta,
                       u_r * bead.sin_theta + u_theta * bead.cos_theta, u_z};
  }
}

void BeadField::voidage_at_beads(std::span<double> voidage) const {
  if (voidage.size() != bead_.size()) {
    throw std::invalid_argument("BeadField::voidage_at_beads: wrong size");
  }
  Stencil s;
  for (std::size_t b = 0; b < bead_.size(); ++b) {
    stencil(bead_[b].at, s);
    double sum = 0.0;
    for (std::size_t kk = 0; kk < s.z_cell.index.size(); ++kk) {
      for (std::size_t jj = 0; jj < s.theta_cell.index.size(); ++jj) {
        const double wjk = s.z_cell.weight[kk] * s.theta_cell.weight[jj];
        for (std::size_t ii = 0; ii < s.r_cell.index.size(); ++ii) {
          sum += wjk * s.r_cell.weight[ii] *
                 cell_voidage_[grid_.cell(s.r_cell.index[ii], s.theta_cell.index[jj],
                                          s.z_cell.index[kk])];
        }
      }
    }
    voidage[b] = sum;
  }
}

}  // namespace stirdem

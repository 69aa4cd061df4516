// SPDX-License-Identifier: MIT
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "stirdem/contact/contact_kind.hpp"
#include "stirdem/contact/energy_channels.hpp"
#include "stirdem/core/constants.hpp"
#include "stirdem/core/vec3.hpp"
#include "stirdem/engine/simulation.hpp"

namespace stirdem {

// A grid of cylindrical cells about an axis: r from 0 to r_max, theta over the full turn
// (one cell: axisymmetric), and the axial coordinate from z_min to z_max. Points beyond the
// grid are counted in its edge cells (contact points lie on the walls, at r = r_max).
class CylindricalGrid {
 public:
  CylindricalGrid(Vec3 axis_point_m, Vec3 axis, double r_max_m, double z_min_m, double z_max_m,
                  double cell_r_m, double cell_z_m, int theta_cells);

  std::size_t r_cells() const { return nr_; }
  std::size_t theta_cells() const { return nt_; }
  std::size_t z_cells() const { return nz_; }
  std::size_t size() const { return nr_ * nt_ * nz_; }
  // Cell index of (ir, it, iz), r fastest: the order of VTK's cell data.
  std::size_t index(std::size_t ir, std::size_t it, std::size_t iz) const {
    return ir + nr_ * (it + nt_ * iz);
  }
  double r_edge_m(std::size_t k) const { return static_cast<double>(k) * dr_; }
  double theta_edge_rad(std::size_t k) const { return static_cast<double>(k) * dtheta_; }
  double z_edge_m(std::size_t k) const { return z_min_ + static_cast<double>(k) * dz_; }
  double volume_m3(std::size_t cell) const;

  struct Local {
    double r_m, theta_rad, z_m;  // theta in [0, 2 pi) from the grid's first radial direction
    Vec3 radial, tangential;     // unit vectors there (tangential = axis x radial)
  };
  // (theta only where asked for or where the grid has more than one theta cell)
  Local local(const Vec3& x, bool with_theta = false) const;
  bool same_axis(const CylindricalGrid& o) const {
    return origin_ == o.origin_ && axis_ == o.axis_ && e1_ == o.e1_;
  }
  // The cell of a point, its angle turned back by `frame_angle_rad` (a rotating frame).
  std::size_t cell_of(const Local& l, double frame_angle_rad) const;
  // f(cell, fraction) for each cell that a kernel of size `size_m` centred at l reaches, with
  // the fraction of its weight there: the product of its fractions between each pair of cell
  // faces in r, z and theta (arc length r dtheta), so that they add up to 1 (edge cells take
  // what lies beyond the grid). The sphere's fractions (size: its radius) are its volume's,
  // exact between parallel planes; the Gaussian's (size: its width w, cut at 3 w) its integral
  // over the cell (coarse graining, Weinhart et al. 2012).
  enum class Kernel { sphere, gaussian };
  template <class F>
  void spread(const Local& l, double frame_angle_rad, Kernel kernel, double size_m, F&& f) const;

  const Vec3& axis() const { return axis_; }

 private:
  Vec3 origin_, axis_, e1_, e2_;
  double dr_, dz_, dtheta_, z_min_;
  double inv_dr_, inv_dz_, inv_dtheta_;
  std::size_t nr_, nt_, nz_;
};

namespace detail {
// A unit vector normal to the unit vector a: the x axis where a is the z axis, so that angles
// about z are the usual ones.
inline Vec3 unit_normal_to(const Vec3& a) {
  const Vec3 t = std::abs(a.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  return normalized(t - a * dot(t, a));
}
// How many cells of about `cell_m` a length holds (at least one).
inline std::size_t cells_across(double length_m, double cell_m) {
  return static_cast<std::size_t>(std::max(1.0, std::round(length_m / cell_m)));
}
// The cell of a coordinate in cell widths, points beyond the ends in the end cells.
inline std::size_t clamp_index(double u, std::size_t n) {
  if (!(u > 0.0)) return 0;
  return std::min(static_cast<std::size_t>(u), n - 1);
}
// The fraction of a sphere's volume below the plane at x from its centre (spherical cap).
inline double sphere_below(double x, double radius) {
  const double h = std::clamp(x + radius, 0.0, 2.0 * radius);
  return h * h * (3.0 * radius - h) / (4.0 * radius * radius * radius);
}
// The fraction of a Gaussian of width w, cut at 3 w, below x from its centre.
inline double gaussian_below(double x, double w) {
  const double cut = std::erf(3.0 / std::sqrt(2.0));
  const double u = std::clamp(x / w, -3.0, 3.0);
  return 0.5 * (1.0 + std::erf(u / std::sqrt(2.0)) / cut);
}
// f(index, fraction) for the cells of width w (n of them from 0) that [c - reach, c + reach]
// reaches; below(x) is the kernel's fraction below x from its centre.
template <class Below, class F>
void spread_1d(double c, double reach, double w, std::size_t n, bool periodic, Below&& below_of,
               F&& f) {
  const auto lo = static_cast<long>(std::floor((c - reach) / w));
  const auto hi = static_cast<long>(std::floor((c + reach) / w));
  const auto last = static_cast<long>(n) - 1;
  for (long k = lo; k <= hi; ++k) {
    const double below = k == lo ? 0.0 : below_of(static_cast<double>(k) * w - c);
    const double above = k == hi ? 1.0 : below_of(static_cast<double>(k + 1) * w - c);
    long cell = k;
    if (periodic)
      cell = ((k % (last + 1)) + last + 1) % (last + 1);
    else
      cell = std::clamp(k, 0L, last);
    f(static_cast<std::size_t>(cell), above - below);
  }
}
}  // namespace detail

template <class F>
void CylindricalGrid::spread(const Local& l, double frame_angle_rad, Kernel kernel, double size_m,
                             F&& f) const {
  double theta = l.theta_rad - frame_angle_rad;
  theta -= 2.0 * pi * std::floor(theta / (2.0 * pi));
  const bool sphere = kernel == Kernel::sphere;
  const double reach = sphere ? size_m : 3.0 * size_m;
  auto below = [sphere](double size) {
    return [sphere, size](double x) {
      return sphere ? detail::sphere_below(x, size) : detail::gaussian_below(x, size);
    };
  };
  // The fractions across r and around the axis, worked out once (not for every z cell).
  thread_local std::vector<std::pair<std::size_t, double>> across, around;
  across.clear();
  around.clear();
  detail::spread_1d(l.r_m, reach, dr_, nr_, false, below(size_m),
                    [](std::size_t ir, double wr) { across.emplace_back(ir, wr); });
  if (nt_ == 1) {
    around.emplace_back(0, 1.0);
  } else {
    // Around the axis the kernel's size is an angle: its size over r (at least the size).
    const double arc = size_m / std::max(l.r_m, size_m);
    detail::spread_1d(theta, reach / size_m * arc, dtheta_, nt_, true, below(arc),
                      [](std::size_t it, double wt) { around.emplace_back(it, wt); });
  }
  detail::spread_1d(l.z_m - z_min_, reach, dz_, nz_, false, below(size_m),
                    [&](std::size_t iz, double wz) {
                      for (const auto& [it, wt] : around)
                        for (const auto& [ir, wr] : across) f(index(ir, it, iz), wz * wr * wt);
                    });
}

// What each cell of a field accumulates over the window.
struct FieldCell {
  EventEnergies channel_J;  // dissipated at contact points in the cell, by loss channel
  std::array<double, kContactKindCount> loss_by_kind_J{};
  double impacts = 0.0;  // contacts begun
  // Particle samples summed over the samples: their volume in the cell (each sphere spread
  // over the cells it reaches); and of those whose centre is in the cell, the count, velocity
  // in (r, theta, z) components, theta velocity relative to the frame's rotation, squared
  // speed.
  double particles = 0.0;
  double volume_m3 = 0.0;
  Vec3 velocity_m_s;
  double relative_theta_velocity_m_s = 0.0;
  double speed2_m2_s2 = 0.0;
};

// One frame's field: its grid, and whether it turns with a group (the stirrer's frame, theta
// counted from the group's first radial direction at angle zero).
struct FieldFrame {
  std::string_view name;  // "lab" or "stirrer"
  CylindricalGrid grid;
  int group = -1;  // -1: the lab frame
  std::vector<FieldCell> cells;
};

// Time-averaged fields over a sampling window, in the lab frame and in a rotating group's
// frame: the energy of each contact is placed at its contact point whenever the simulation
// places it (simple binning), the particles are sampled every `state_interval_s` by their
// centres. Needs the simulation to record its contact increments.
class FieldRecorder {
 public:
  // `gaussian_width_m` > 0: coarse graining, every quantity spread with a Gaussian of that
  // width instead of binned in one cell (the volume by the Gaussian too).
  FieldRecorder(const Simulation& sim, std::vector<FieldFrame> frames, double state_interval_s,
                double gaussian_width_m = 0.0);
  void on_step(const Simulation& sim);        // add_contacts, then sample_if_due
  void add_contacts(const Simulation& sim);   // the step's increments
  void sample_if_due(const Simulation& sim);  // the particles, every state interval

  double window_s() const { return end_s_ - start_s_; }
  std::uint64_t state_samples() const { return samples_; }
  const std::vector<FieldFrame>& frames() const { return frames_; }

  // What it has summed so far, as bytes (a checkpoint), and back into one made for the same
  // case (std::runtime_error when the bytes do not fit it).
  void save(ByteWriter& out) const;
  void load(ByteReader& in);
  // Takes out what `earlier` (this recorder's own state at an earlier step, from save() and
  // load()) had summed: the window then starts where that state ended (recorder_window.cpp).
  void drop_before(const FieldRecorder& earlier);

 private:
  void sample_particles(const Simulation& sim);
  std::vector<double> frame_angles(const Simulation& sim) const;
  // Point k's local coordinates and its cell in each frame (slot k * frames + f).
  void place(std::size_t k, const Vec3& x, const std::vector<double>& angle);

  std::vector<FieldFrame> frames_;
  double gaussian_width_m_;
  bool with_theta_ = false;
  std::vector<std::uint32_t> cell_index_;
  std::vector<CylindricalGrid::Local> locals_;
  std::vector<double> group_speed_rad_s_;
  double state_interval_s_;
  double start_s_, end_s_, next_sample_s_;
  std::uint64_t samples_ = 0;
};

// The value of each reported quantity of a cell, per unit volume and time where it is a rate:
// the names are the column names of fields/*.csv and the arrays of fields/*.vtr.
struct FieldQuantity {
  std::string name;
  std::vector<double> values;  // one per cell
};
std::vector<FieldQuantity> field_quantities(const FieldRecorder& r, const FieldFrame& f);

}  // namespace stirdem

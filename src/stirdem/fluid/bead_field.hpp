// SPDX-License-Identifier: MIT
#pragma once

// The beads as the fluid sees them (unresolved CFD-DEM): their volume, velocity and forces
// smoothed onto an AnnulusGrid's cells and faces, and the fluid's velocity and voidage
// smoothed back onto the beads with the same weights.
//
// The kernel: separable in (r, arc length, z), in each direction the raised cosine
//   K(s) = (1 + cos(pi s / h)) / (2 h) for |s| < h, else 0,
// of half-width h = kernel_width_m (full width at half maximum h, standard deviation
// 0.36 h): a compact stand-in for the Gaussian filter of Capecelatro & Desjardins (2013),
// J. Comput. Phys. 238, 1-31. In theta the half-width is the arc length h at the bead's
// radius, h / r_b radians (at most pi). A bead's weight on a cell is the kernel's integral
// over the cell's extent in each direction (not its value at the centre), so a bead's
// weights vary smoothly as it moves and cells may be narrower or wider than the kernel.
// Choose h of a few bead diameters (and at least about a cell, or the fields follow each
// bead from cell to cell).
//
// The walls: the kernel's part beyond a wall (the shaft, the chamber's wall, the bottom, the
// top) is folded back into the chamber (mirrored about the wall), then each direction's
// weights are renormalised to sum to 1 (which covers a kernel wider than the gap, reflected
// more than once), so each bead's weights over the cells sum to exactly 1 and the mapped
// solid volume is the beads' volume. A bead whose centre lies outside the chamber (a bead
// pressed into a wall) is smoothed from the nearest point inside.
//
// The faces: the same kernel over each face's staggered control volume (AnnulusGrid's
// face_volume_m3: from one cell's centre to the next), so the solids' volume is conserved on
// each component's faces as well. The normal component's wall faces (u_r on the cylinders,
// u_z on the ends) carry no flow; for forces and the interpolated fluid velocity their
// weight goes to the next face in, so that no force is lost into a wall.
//
// Forces and velocities, the same weights both ways (so the exchange conserves momentum and
// its power is the same on both sides): a bead's force is split into its cylindrical
// components at the bead's own theta. The radial and axial components go to the r- and
// z-faces with the weights w_f; the azimuthal one as a torque: face f gets
// w_f F_theta r_b / r_f, so that the torque about the axis is exactly the bead's. Back, a
// bead's fluid velocity is u_r = sum w_f u_f over r-faces, u_theta = r_b sum w_f u_f / r_f
// over theta-faces (the angular velocity interpolated: exact for a solid-body rotation),
// u_z = sum w_f u_f over z-faces, in the bead's e_r, e_theta, e_z. The momentum conserved
// exactly is that along z, the torque about z and the sum of the radial components; the
// Cartesian x and y momentum only up to the turn of e_r and e_theta across the kernel.

#include <span>
#include <vector>

#include "stirdem/core/vec3.hpp"
#include "stirdem/fluid/annulus_grid.hpp"

namespace stirdem {

class BeadField {
 public:
  // The least voidage 1 - phi a cell reports (1 - 0.74, the densest packing, as VoidageGrid):
  // a cell a kernel overfills cannot make a drag law blow up.
  static constexpr double kLeastVoidage = 0.26;

  // Needs nr >= 2 and nz >= 2 (an interior r- and z-face to take the normal forces) and
  // kernel_width_m > 0.
  BeadField(const AnnulusGrid& grid, double kernel_width_m);

  const AnnulusGrid& grid() const { return grid_; }
  double kernel_width_m() const { return kernel_width_m_; }

  // Maps the beads (Cartesian positions, the chamber's axis the z axis) onto the grid; the
  // later calls refer to these beads, in this order.
  void build(std::span<const Vec3> position_m, std::span<const double> radius_m,
             std::span<const Vec3> velocity_m_s);
  int bead_count() const { return static_cast<int>(bead_.size()); }

  // Per cell: the solids' volume fraction phi, and the voidage max(1 - phi, kLeastVoidage).
  const std::vector<double>& cell_solid_fraction() const { return cell_solid_fraction_; }
  const std::vector<double>& cell_voidage() const { return cell_voidage_; }
  // Per face (flat numbering): the solids' volume fraction over its control volume, and the
  // solids' volume-averaged velocity component (each bead's velocity along the face's
  // direction at the face's theta); zero where no solids are.
  const std::vector<double>& face_solid_fraction() const { return face_solid_fraction_; }
  const std::vector<double>& face_solid_velocity_m_s() const { return face_solid_velocity_m_s_; }
  // The solids' volume on the cells: sum of phi times the cell's volume.
  double solid_volume_m3() const;

  // Adds to face_force_N (per face, flat numbering) the reaction of the forces the fluid
  // exerts on the beads: minus each bead's force, along each face's component. A source
  // acceleration for AnnulusFlow is then face_force / (density face_volume_m3).
  void add_reaction_forces_N(std::span<const Vec3> force_on_bead_N,
                             std::span<double> face_force_N) const;
  // The fluid's velocity (Cartesian) at each bead from the faces' velocity components.
  void fluid_velocity_at_beads(std::span<const double> face_velocity_m_s,
                               std::span<Vec3> velocity_m_s) const;
  // The voidage at each bead: the cells' voidage with the bead's cell weights.
  void voidage_at_beads(std::span<double> voidage) const;

  // One direction's weights of one bead: the indices (unwrapped onto the grid) and weights
  // summing to 1. Public for the tests and for reuse; the scratch holds no state between
  // beads.
  struct Weights1D {
    std::vector<int> index;
    std::vector<double> weight;
    void clear() {
      index.clear();
      weight.clear();
    }
  };
  // A bead's weights in each direction, over the cells and over the staggered faces; in the
  // `_momentum` ones the wall faces' weight moved to the next face in.
  struct Stencil {
    Weights1D r_cell, r_face, r_face_momentum;
    Weights1D theta_cell, theta_face;
    Weights1D z_cell, z_face, z_face_momentum;
  };
  void stencil(const CylindricalPoint& p, Stencil& s) const;

 private:
  struct Bead {
    CylindricalPoint at;  // clamped into the chamber
    double cos_theta = 1.0;
    double sin_theta = 0.0;
  };
  Bead bead_at(const Vec3& x_m) const;
  template <class F>
  void for_each_momentum_face(const Stencil& s, F&& f) const;

  AnnulusGrid grid_;
  double kernel_width_m_ = 0.0;
  std::vector<double> face_volume_m3_;
  std::vector<double> cos_theta_centre_, sin_theta_centre_, cos_theta_face_, sin_theta_face_;
  std::vector<Bead> bead_;
  std::vector<double> cell_solid_fraction_, cell_voidage_;
  std::vector<double> face_solid_fraction_, face_solid_velocity_m_s_;
};

}  // namespace stirdem

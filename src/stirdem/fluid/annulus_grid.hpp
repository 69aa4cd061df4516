// SPDX-License-Identifier: MIT
#pragma once

#include <cmath>
#include <stdexcept>

#include "stirdem/core/constants.hpp"
#include "stirdem/core/vec3.hpp"

namespace stirdem {

// The chamber's annulus between the shaft's surface and the wall, its axis the z axis.
struct AnnulusGridSpec {
  double r_inner_m = 0.0;  // the shaft's surface
  double r_outer_m = 0.0;  // the chamber's wall
  double height_m = 0.0;   // z from 0 (bottom) to height_m (top)
  int nr = 0;
  int ntheta = 0;
  int nz = 0;
};

// A point in the chamber's cylindrical coordinates.
struct CylindricalPoint {
  double r_m = 0.0;
  double theta_rad = 0.0;
  double z_m = 0.0;
};

inline CylindricalPoint to_cylindrical(const Vec3& x_m) {
  double theta = std::atan2(x_m.y, x_m.x);
  if (theta < 0.0) theta += 2.0 * pi;
  return {std::hypot(x_m.x, x_m.y), theta, x_m.z};
}

inline Vec3 to_cartesian(const CylindricalPoint& p) {
  return {p.r_m * std::cos(p.theta_rad), p.r_m * std::sin(p.theta_rad), p.z_m};
}

// Which velocity component a face carries: u_r on r-faces, u_theta on theta-faces, u_z on
// z-faces.
enum class FaceKind { r, theta, z };

// A face's component and its indices: r-faces i = 0..nr (i = 0 and nr on the walls), j and k
// of the cell; theta-faces j = 0..ntheta-1 at theta = j dtheta, between cells j-1 and j;
// z-faces k = 0..nz (k = 0 and nz on the ends).
struct FaceIndex {
  FaceKind kind = FaceKind::r;
  int i = 0;
  int j = 0;
  int k = 0;
};

// A staggered (MAC) finite-volume grid of the annulus, uniform in r, theta (periodic over
// 2 pi) and z: the pressure at the cells' centres, each velocity component on its faces. The
// faces have one flat numbering, r-faces first, then theta-faces, then z-faces, so that a
// velocity field is one vector.
class AnnulusGrid {
 public:
  explicit AnnulusGrid(const AnnulusGridSpec& spec) : spec_(spec) {
    if (!(spec.r_inner_m > 0.0 && spec.r_outer_m > spec.r_inner_m && spec.height_m > 0.0) ||
        spec.nr < 1 || spec.ntheta < 3 || spec.nz < 1) {
      throw std::invalid_argument(
          "AnnulusGrid: need 0 < r_inner < r_outer, height > 0, nr >= 1, "
          "ntheta >= 3, nz >= 1");
    }
  }

  const AnnulusGridSpec& spec() const { return spec_; }
  int nr() const { return spec_.nr; }
  int ntheta() const { return spec_.ntheta; }
  int nz() const { return spec_.nz; }
  double r_inner_m() const { return spec_.r_inner_m; }
  double r_outer_m() const { return spec_.r_outer_m; }
  double height_m() const { return spec_.height_m; }
  double dr_m() const { return (spec_.r_outer_m - spec_.r_inner_m) / spec_.nr; }
  double dtheta_rad() const { return 2.0 * pi / spec_.ntheta; }
  double dz_m() const { return spec_.height_m / spec_.nz; }

  int wrap_theta(int j) const { return ((j % spec_.ntheta) + spec_.ntheta) % spec_.ntheta; }

  // Positions of the cells' centres and of the faces along each direction.
  double r_centre_m(int i) const { return spec_.r_inner_m + (i + 0.5) * dr_m(); }
  double r_face_m(int i) const { return spec_.r_inner_m + i * dr_m(); }
  double theta_centre_rad(int j) const { return (j + 0.5) * dtheta_rad(); }
  double theta_face_rad(int j) const { return j * dtheta_rad(); }
  double z_centre_m(int k) const { return (k + 0.5) * dz_m(); }
  double z_face_m(int k) const { return k * dz_m(); }

  int cell_count() const { return spec_.nr * spec_.ntheta * spec_.nz; }
  int cell(int i, int j, int k) const { return (k * spec_.ntheta + wrap_theta(j)) * spec_.nr + i; }
  CylindricalPoint cell_centre(int i, int j, int k) const {
    return {r_centre_m(i), theta_centre_rad(j), z_centre_m(k)};
  }
  double cell_volume_m3(int i) const { return r_centre_m(i) * dr_m() * dtheta_rad() * dz_m(); }

  // The faces' areas: an r-face at radius r_face_m(i), a theta-face, a z-face of ring i.
  double r_face_area_m2(int i) const { return r_face_m(i) * dtheta_rad() * dz_m(); }
  double theta_face_area_m2() const { return dr_m() * dz_m(); }
  double z_face_area_m2(int i) const { return r_centre_m(i) * dr_m() * dtheta_rad(); }

  int r_face_count() const { return (spec_.nr + 1) * spec_.ntheta * spec_.nz; }
  int theta_face_count() const { return cell_count(); }
  int z_face_count() const { return spec_.nr * spec_.ntheta * (spec_.nz + 1); }
  int face_count() const { return r_face_count() + theta_face_count() + z_face_count(); }

  int r_face(int i, int j, int k) const {
    return (k * spec_.ntheta + wrap_theta(j)) * (spec_.nr + 1) + i;
  }
  int theta_face(int i, int j, int k) const { return r_face_count() + cell(i, j, k); }
  int z_face(int i, int j, int k) const {
    return r_face_count() + theta_face_count() + (k * spec_.ntheta + wrap_theta(j)) * spec_.nr + i;
  }

  FaceIndex face_index(int id) const {
    const int nt = spec_.ntheta;
    if (id < r_face_count()) {
      const int n = spec_.nr + 1;
      return {FaceKind::r, id % n, (id / n) % nt, id / (n * nt)};
    }
    id -= r_face_count();
    const FaceKind kind = id < theta_face_count() ? FaceKind::theta : FaceKind::z;
    if (kind == FaceKind::z) id -= theta_face_count();
    return {kind, id % spec_.nr, (id / spec_.nr) % nt, id / (spec_.nr * nt)};
  }

  // The faces on the walls carry no flow through them: u_r = 0 on the cylinders, u_z = 0 on
  // the ends.
  bool is_wall_face(int id) const {
    const FaceIndex f = face_index(id);
    if (f.kind == FaceKind::r) return f.i == 0 || f.i == spec_.nr;
    if (f.kind == FaceKind::z) return f.k == 0 || f.k == spec_.nz;
    return false;
  }

  CylindricalPoint face_centre(int id) const {
    const FaceIndex f = face_index(id);
    switch (f.kind) {
      case FaceKind::r:
        return {r_face_m(f.i), theta_centre_rad(f.j), z_centre_m(f.k)};
      case FaceKind::theta:
        return {r_centre_m(f.i), theta_face_rad(f.j), z_centre_m(f.k)};
      case FaceKind::z:
        break;
    }
    return {r_centre_m(f.i), theta_centre_rad(f.j), z_face_m(f.k)};
  }

  // The volume of a face's staggered control volume (from the centre of one cell to the
  // centre of the next; half of it on a wall): the weight of its velocity in the kinetic
  // energy and in the projection.
  double face_volume_m3(int id) const {
    const FaceIndex f = face_index(id);
    const double base = dr_m() * dtheta_rad() * dz_m();
    switch (f.kind) {
      case FaceKind::r:
        return r_face_m(f.i) * base * ((f.i == 0 || f.i == spec_.nr) ? 0.5 : 1.0);
      case FaceKind::theta:
        return r_centre_m(f.i) * base;
      case FaceKind::z:
        break;
    }
    return r_centre_m(f.i) * base * ((f.k == 0 || f.k == spec_.nz) ? 0.5 : 1.0);
  }

  double volume_m3() const {
    const double r1 = spec_.r_inner_m, r2 = spec_.r_outer_m;
    return pi * (r2 * r2 - r1 * r1) * spec_.height_m;
  }

 private:
  AnnulusGridSpec spec_;
};

}  // namespace stirdem

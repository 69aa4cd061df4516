// SPDX-License-Identifier: MIT
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "stirdem/analyze/fields.hpp"
#include "stirdem/contact/energy_channels.hpp"
#include "stirdem/core/vec3.hpp"
#include "stirdem/engine/simulation.hpp"
#include "stirdem/geometry/shape.hpp"
#include "stirdem/particles/charge.hpp"
#include "stirdem/particles/material.hpp"

namespace stirdem {

// What a bead or a surface cell accumulates for the wear models over the window: the losses
// by channel, the Archard sum (max(F_n, 0) |v_slip| dt, N m), the impact energies of the
// contacts begun (1/2 m* v_n^2 and 1/2 m* |v_t|^2; the shear ones above the threshold
// apart) and their count.
struct WearSums {
  EventEnergies channel_J;
  double archard_N_m = 0.0;
  double impact_normal_J = 0.0;
  double impact_shear_J = 0.0;
  double impact_shear_above_J = 0.0;  // of the impacts whose shear impact energy > threshold
  double impacts = 0.0;

  double normal_J() const { return channel_J.sum(LossMode::normal); }
  double shear_J() const { return channel_J.sum(LossMode::shear); }
  // Adds `share` of an increment (a bead of a bead-bead contact takes half of its energies
  // and all of its Archard sum: each of two sliding bodies wears under the full load).
  void add(const ContactIncrement& inc, double share, double threshold_J);
};

// A surface's map in its own coordinates: (u, v) cells over the surface, in the frame of the
// shape's group at angle zero (a stirrer surface's map turns with it).
//   plane normal to the axis (floor, lid): u = r from the axis, v = theta about it;
//   cylinder shell (chamber wall): u = z along its axis, v = theta about it;
//   capsule, finite cylinder (pins, shaft): u = s along its axis from its start, v = phi
//     about it, phi = 0 facing the way the surface moves (the leading face) or, for a shape on
//     the axis, from the axis frame's first radial direction. A capsule's rows run over its
//     caps too (a spherical zone has the area 2 pi R ds, as the side); a finite cylinder's flat
//     ends are one row each (first and last).
class SurfaceMap {
 public:
  // polar: a plane's rings and sectors; wall: a shell's rows and sectors; along: a pin's rows
  // and sectors; facets: a mesh's triangles, one cell each.
  enum class Layout { polar, wall, along, facets };
  // `axis_point_m`, `axis`: the mill's axis (a plane's map is polar about it); `extent_m`: how
  // far a plane's or a shell's map reaches (the chamber's radius, its height).
  SurfaceMap(std::size_t shape_index, const Shape& shape, const ShapeGroup* group,
             Vec3 axis_point_m, Vec3 axis, double extent_m, double cell_m, int around_cells);

  std::size_t shape_index() const { return shape_index_; }
  const std::string& name() const { return name_; }
  Layout layout() const { return layout_; }
  std::size_t u_cells() const { return nu_; }
  std::size_t v_cells() const { return nv_; }
  std::size_t size() const { return nu_ * nv_; }
  int material() const { return material_; }
  // True when v = 0 is the face that leads as the group turns (a pin).
  bool from_leading_face() const { return leading_face_; }
  // The cell of a world contact point, its group at `angle_rad`; or with the cosine and sine
  // of minus that angle (worked out once for many points).
  std::size_t cell_of(const Vec3& world_point_m, double angle_rad) const {
    return cell_of(world_point_m, std::cos(angle_rad), -std::sin(angle_rad));
  }
  std::size_t cell_of(const Vec3& world_point_m, double cos_back, double sin_back) const;
  double area_m2(std::size_t cell) const;
  // The cell's coordinates, lower and upper (u in m, v in rad), and for a flat-ended
  // cylinder's first and last rows the face they stand for.
  double u_lo(std::size_t cell) const;
  double u_hi(std::size_t cell) const;
  double v_lo(std::size_t cell) const;
  double v_hi(std::size_t cell) const;
  std::string part(std::size_t cell) const;  // "side", "start_face", "end_face", "face"
  // The cell's corners on the surface, in the group's frame at angle zero (for drawing): four,
  // or three for a sector of a flat end or of a polar map's first ring.
  std::vector<Vec3> corners_m(std::size_t cell) const;
  const std::vector<WearSums>& cells() const { return cells_; }
  std::vector<WearSums>& cells() { return cells_; }

 private:
  Vec3 body_point(const Vec3& world_point_m, double cos_back, double sin_back) const;
  Vec3 on_surface(double u, double v) const;  // a point of the surface at (u, v)
  std::size_t u_index(std::size_t cell) const { return cell / nv_; }

  std::size_t shape_index_;
  std::string name_;
  Layout layout_;
  int material_ = 0;
  const ShapeGroup* group_;
  bool flat_ends_ = false;
  const ContactMesh* mesh_ = nullptr;  // (a facets map's)
  bool leading_face_ = false;
  bool mirrored_half_ = false;    // a pin through the axis: its far half moves the other way
  double s_axis_m_ = 0.0;         // where along it the axis crosses
  Vec3 origin_, axis_, e1_, e2_;  // the map's frame: origin, axis, radial directions
  double radius_m_ = 0.0, length_m_ = 0.0, du_ = 0.0, dv_ = 0.0, u0_ = 0.0;
  std::size_t nu_ = 1, nv_ = 1;
  std::vector<WearSums> cells_;
};

// Per-bead and per-surface-cell wear sums over a sampling window, from the contact
// increments (the simulation must record them).
class WearRecorder {
 public:
  WearRecorder(const Simulation& sim, std::vector<SurfaceMap> maps, double shear_threshold_J);
  void on_step(const Simulation& sim);

  double window_s() const { return end_s_ - start_s_; }
  // By particle id.
  const std::vector<WearSums>& beads() const { return beads_; }
  const std::vector<SurfaceMap>& maps() const { return maps_; }
  // The map of shape s, or null.
  const SurfaceMap* map_of_shape(std::size_t s) const;
  double shear_threshold_J() const { return threshold_J_; }

  // What it has summed so far, as bytes (a checkpoint), and back into one made for the same
  // case (std::runtime_error when the bytes do not fit it).
  void save(ByteWriter& out) const;
  void load(ByteReader& in);
  // Takes out what `earlier` (this recorder's own state at an earlier step, from save() and
  // load()) had summed: the window then starts where that state ended (recorder_window.cpp).
  void drop_before(const WearRecorder& earlier);

 private:
  std::vector<SurfaceMap> maps_;
  std::vector<int> map_of_shape_;  // by shape index, -1: none
  std::vector<WearSums> beads_;
  static constexpr std::uint32_t kNoCell = 0xffffffffu;
  std::vector<std::uint32_t> map_cell_;  // this step's, by increment
  double threshold_J_;
  double start_s_, end_s_;
};

// The rates of a bead's (or a class's) sums over the window, in W (the Archard rate in N m/s,
// the impacts per second): the wear models' drivers.
struct WearRates {
  double normal_W = 0.0;
  double shear_W = 0.0;
  double rolling_W = 0.0;
  double archard_W = 0.0;
  double impact_normal_W = 0.0;
  double impact_shear_W = 0.0;
  double impact_shear_above_W = 0.0;
  double impacts_1_s = 0.0;

  static WearRates of(const WearSums& s, double window_s);
  WearRates& operator+=(const WearRates& o);
  WearRates operator/(double n) const;
};

// The beads of one species and size class: their count, initial mass and summed rates.
struct BeadClass {
  std::size_t species = 0;
  std::size_t size_class = 0;
  std::string name;  // "<species> <class>"
  std::size_t beads = 0;
  double mass_kg = 0.0;
  double mean_diameter_m = 0.0;
  WearRates total;
};

// Who each bead is, by particle id (species, size class, diameter, mass).
struct BeadIdentity {
  std::size_t species = 0;
  std::size_t size_class = 0;
  double diameter_m = 0.0;
  double mass_kg = 0.0;
  int material = 0;
};
std::vector<BeadIdentity> bead_identities(const ParticleStore& p,
                                          const std::vector<Species>& species);
std::vector<BeadClass> bead_classes(const WearRecorder& r, const std::vector<BeadIdentity>& beads,
                                    const std::vector<Species>& species);

// A surface map's quantities per cell, per m2 and s: impacts, normal, shear and total
// dissipated power, the Archard rate (N m/s per m2) and, where the surface's material has K
// and H, its wear depth rate K / H x that (m/s), and the shear impact power.
std::vector<FieldQuantity> surface_quantities(const WearRecorder& r, const SurfaceMap& map,
                                              const Material& material);

// A wear-prone zone: a surface cell among the top `fraction` of all mapped cells by shear
// power density.
struct WearZone {
  std::string surface;
  std::size_t cell = 0;
  std::string part;
  double u_lo = 0.0, u_hi = 0.0, v_lo_rad = 0.0, v_hi_rad = 0.0;
  double shear_W_m2 = 0.0;
  double shear_W = 0.0;
};
std::vector<WearZone> wear_prone_zones(const WearRecorder& r, double fraction);

}  // namespace stirdem

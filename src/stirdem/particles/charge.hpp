// SPDX-License-Identifier: MIT
#pragma once

#include <random>
#include <string>
#include <vector>

#include "stirdem/core/vec3.hpp"
#include "stirdem/geometry/shape.hpp"

namespace stirdem {

enum class SpeciesRole { media, feed };

// The sizes of a species: diameters uniform in [min, max] by number, or listed diameters with
// their mass fractions.
struct SizeDistribution {
  bool listed = false;
  double min_diameter_m = 0.0;
  double max_diameter_m = 0.0;
  std::vector<double> diameters_m;
  std::vector<double> mass_fractions;  // sum to 1

  double largest_m() const;
  double smallest_m() const;
  // Size classes for the spectra: each listed diameter, or the whole range.
  std::size_t class_count() const { return listed ? diameters_m.size() : 1; }
  std::size_t class_of(double diameter_m) const;
  std::string class_name(std::size_t k) const;
};

struct Species {
  std::string name;
  SpeciesRole role = SpeciesRole::media;
  int material = 0;
  double density_kg_m3 = 0.0;
  SizeDistribution sizes;
  double mass_kg = 0.0;  // 0 when given by count
  long long count = 0;
  // The solid fraction of the species' bed (its bulk density over its density), for a charge
  // given as a filling degree and for the filling degree `check` reports.
  double bulk_solid_fraction = 0.6;
};

// The diameters of one species' particles: listed sizes in numbers that give each its mass
// fraction of the mass; uniform sizes drawn until the mass is reached (or `count` of them).
std::vector<double> draw_diameters(const Species& s, std::mt19937_64& rng);

// Places spheres of the given diameters (largest first works best) without overlap, in
// horizontal triangular layers from the box's bottom up, within the box and clear of every
// shape (a chamber's wall, floor and lid among them). A layer's spacing is the largest diameter
// placed in it (times 1.001); a layer of the same spacing as the one below nests into it
// (hexagonal close packing), one of another spacing sits on top of it. Returns one position
// per diameter, or fewer when the region is full.
std::vector<Vec3> layered_packing(const std::vector<double>& diameters_m, const Vec3& lo_m,
                                  const Vec3& hi_m, const std::vector<PlacedShape>& shapes);

}  // namespace stirdem

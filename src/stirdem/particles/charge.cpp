// SPDX-License-Identifier: MIT
#include "stirdem/particles/charge.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "stirdem/core/constants.hpp"

namespace stirdem {

double SizeDistribution::largest_m() const {
  return listed ? *std::max_element(diameters_m.begin(), diameters_m.end()) : max_diameter_m;
}

double SizeDistribution::smallest_m() const {
  return listed ? *std::min_element(diameters_m.begin(), diameters_m.end()) : min_diameter_m;
}

std::size_t SizeDistribution::class_of(double diameter_m) const {
  if (!listed) return 0;
  std::size_t best = 0;
  for (std::size_t k = 1; k < diameters_m.size(); ++k)
    if (std::abs(diameters_m[k] - diameter_m) < std::abs(diameters_m[best] - diameter_m)) best = k;
  return best;
}

std::string SizeDistribution::class_name(std::size_t k) const {
  if (listed) return fmt::format("{:g} mm", 1e3 * diameters_m[k]);
  return fmt::format("{:g}-{:g} mm", 1e3 * min_diameter_m, 1e3 * max_diameter_m);
}

std::vector<double> draw_diameters(const Species& s, std::mt19937_64& rng) {
  std::vector<double> out;
  auto mass_of = [&](double d) { return s.density_kg_m3 * pi / 6.0 * d * d * d; };
  if (s.sizes.listed) {
    const auto& d = s.sizes.diameters_m;
    if (s.count > 0) {
      // By count: the numbers that give the mass fractions, scaled to the count (a size's
      // number goes with its mass fraction over d^3; the density cancels).
      double weights = 0.0;
      for (std::size_t k = 0; k < d.size(); ++k)
        weights += s.sizes.mass_fractions[k] / (d[k] * d[k] * d[k]);
      for (std::size_t k = 0; k < d.size(); ++k) {
        const auto n = static_cast<long long>(
            std::llround(s.count * (s.sizes.mass_fractions[k] / (d[k] * d[k] * d[k])) / weights));
        out.insert(out.end(), static_cast<std::size_t>(n), d[k]);
      }
    } else {
      for (std::size_t k = 0; k < d.size(); ++k) {
        const auto n = static_cast<long long>(
            std::llround(s.mass_kg * s.sizes.mass_fractions[k] / mass_of(d[k])));
        out.insert(out.end(), static_cast<std::size_t>(n), d[k]);
      }
    }
    return out;
  }
  std::uniform_real_distribution<double> u(s.sizes.min_diameter_m, s.sizes.max_diameter_m);
  if (s.count > 0) {
    for (long long k = 0; k < s.count; ++k) out.push_back(u(rng));
    return out;
  }
  // Draw until the next particle would overshoot the mass by more than it undershoots.
  double mass = 0.0;
  for (;;) {
    const double d = u(rng);
    const double m = mass_of(d);
    if (mass + 0.5 * m > s.mass_kg) break;
    out.push_back(d);
    mass += m;
  }
  return out;
}

namespace {

// The sites of one triangular layer at height z with spacing a, shifted by (sx, sy), whose
// spheres of diameter a fit in the box's x and y and clear the shapes.
std::vector<Vec3> layer_sites(double z, double a, double sx, double sy, const Vec3& lo,
                              const Vec3& hi, const std::vector<PlacedShape>& shapes) {
  const double row = a * std::sqrt(3.0) / 2.0;
  const double half = 0.5 * a;
  std::vector<Vec3> sites;
  // (The lattice is anchored at the origin, on a vertical chamber's axis.)
  const int j0 = static_cast<int>(std::floor(lo.y / row)) - 2;
  const int j1 = static_cast<int>(std::ceil(hi.y / row)) + 2;
  const int i0 = static_cast<int>(std::floor(lo.x / a)) - 2;
  const int i1 = static_cast<int>(std::ceil(hi.x / a)) + 2;
  for (int j = j0; j <= j1; ++j) {
    const double y = j * row + sy;
    const double offset = (j % 2 != 0 ? 0.5 * a : 0.0) + sx;
    for (int i = i0; i <= i1; ++i) {
      const Vec3 p{i * a + offset, y, z};
      if (p.x - half < lo.x || p.x + half > hi.x || p.y - half < lo.y || p.y + half > hi.y)
        continue;
      bool clear = true;
      for (const PlacedShape& s : shapes)
        if (s.query(p).distance_m < half) {
          clear = false;
          break;
        }
      if (clear) sites.push_back(p);
    }
  }
  return sites;
}

}  // namespace

std::vector<Vec3> layered_packing(const std::vector<double>& diameters_m, const Vec3& lo_m,
                                  const Vec3& hi_m, const std::vector<PlacedShape>& shapes) {
  std::vector<Vec3> out;
  double z = lo_m.z;
  double previous_spacing = 0.0;
  int nested = 0;
  std::size_t next = 0;
  while (next < diameters_m.size()) {
    const double a = 1.001 * diameters_m[next];
    // Nest into the layer below when it has the same spacing (ABAB stacking), else stack.
    const bool nest = std::abs(a - previous_spacing) < 1e-12 * a;
    const double centre = previous_spacing == 0.0 ? z + 0.5 * a
                          : nest                  ? z + a * std::sqrt(2.0 / 3.0)
                                                  : z + 0.5 * (previous_spacing + a);
    if (centre + 0.5 * a > hi_m.z) break;
    nested = nest ? nested + 1 : 0;
    const double sx = (nested % 2) * 0.5 * a;
    const double sy = (nested % 2) * a * std::sqrt(3.0) / 6.0;
    const std::vector<Vec3> sites = layer_sites(centre, a, sx, sy, lo_m, hi_m, shapes);
    // Fill this layer with the next particles no larger than its spacing allows.
    for (const Vec3& site : sites) {
      if (next >= diameters_m.size() || 1.001 * diameters_m[next] > a) break;
      out.push_back(site);
      ++next;
    }
    z = centre;
    previous_spacing = a;
  }
  return out;
}

}  // namespace stirdem

// SPDX-License-Identifier: MIT
#include "stirdem/analyze/sampling_recorders.hpp"

#include <variant>

namespace stirdem {

std::vector<FieldFrame> mill_field_frames(const MillCase& c) {
  const FieldOptions& f = c.fields;
  const double radius = 0.5 * c.mill.chamber_diameter_m;
  auto grid = [&](int theta_cells) {
    return CylindricalGrid({0, 0, 0}, c.mill.axis(), radius, 0.0, c.mill.chamber_height_m,
                           f.cell_r_m, f.cell_z_m, theta_cells);
  };
  return {{"lab", grid(f.theta_cells), -1, {}},
          {"stirrer", grid(f.stirrer_theta_cells), c.stirrer_group, {}}};
}

std::vector<SurfaceMap> mill_surface_maps(const MillCase& c) {
  std::vector<SurfaceMap> maps;
  for (std::size_t s = 0; s < c.setup.shapes.size(); ++s) {
    const Shape& shape = c.setup.shapes[s];
    const ShapeGroup* group =
        shape.group >= 0 ? &c.setup.groups[static_cast<std::size_t>(shape.group)] : nullptr;
    const double extent = std::holds_alternative<Plane>(shape.geometry)
                              ? 0.5 * c.mill.chamber_diameter_m
                              : c.mill.chamber_height_m;
    maps.emplace_back(s, shape, group, Vec3{0, 0, 0}, c.mill.axis(), extent, c.wear.surface_cell_m,
                      c.wear.around_cells);
  }
  return maps;
}

}  // namespace stirdem

// SPDX-License-Identifier: MIT
#include "stirdem/analyze/wear_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "stirdem/analyze/owned_bins.hpp"
#include "stirdem/core/constants.hpp"

namespace stirdem {

namespace {

double angle_in_turn(double a) {
  a = std::fmod(a, 2.0 * pi);
  return a < 0.0 ? a + 2.0 * pi : a;
}

}  // namespace

void WearSums::add(const ContactIncrement& inc, double share, double threshold_J) {
  for (std::size_t k = 0; k < kEventChannelCount; ++k) channel_J.J[k] += share * inc.energy_J.J[k];
  archard_N_m += inc.archard_N_m;
  if (!inc.impact) return;
  impacts += 1.0;
  impact_normal_J += share * inc.impact_normal_J;
  impact_shear_J += share * inc.impact_shear_J;
  if (inc.impact_shear_J > threshold_J) impact_shear_above_J += share * inc.impact_shear_J;
}

SurfaceMap::SurfaceMap(std::size_t shape_index, const Shape& shape, const ShapeGroup* group,
                       Vec3 axis_point_m, Vec3 axis, double extent_m, double cell_m,
                       int around_cells)
    : shape_index_(shape_index),
      name_(shape.name),
      material_(shape.material),
      group_(group),
      nv_(static_cast<std::size_t>(std::max(1, around_cells))) {
  axis = normalized(axis);
  auto cells = [cell_m](double length) { return detail::cells_across(length, cell_m); };
  std::visit(
      [&](const auto& g) {
        using G = std::decay_t<decltype(g)>;
        if constexpr (std::is_same_v<G, Plane>) {
          layout_ = Layout::polar;
          axis_ = g.normal;
          const double along = dot(axis, g.normal);
          origin_ = std::abs(along) > 1e-12
                        ? axis_point_m + axis * (dot(g.point_m - axis_point_m, g.normal) / along)
                        : g.point_m;
          nu_ = cells(extent_m);
          du_ = extent_m / static_cast<double>(nu_);
        } else if constexpr (std::is_same_v<G, MeshShape>) {
          layout_ = Layout::facets;
          mesh_ = g.mesh.get();
          axis_ = axis;
          nu_ = mesh_->facets();
          du_ = 1.0;
        } else if constexpr (std::is_same_v<G, CylinderShell>) {
          layout_ = Layout::wall;
          axis_ = g.axis;
          origin_ = g.axis_point_m;
          radius_m_ = g.radius_m;
          nu_ = cells(extent_m);
          du_ = extent_m / static_cast<double>(nu_);
        } else {
          layout_ = Layout::along;
          flat_ends_ = std::is_same_v<G, FiniteCylinder>;
          const Vec3 d = g.end_m - g.start_m;
          length_m_ = norm(d);
          axis_ = d / length_m_;
          origin_ = g.start_m;
          radius_m_ = g.radius_m;
          u0_ = flat_ends_ ? 0.0 : -radius_m_;
          const double side = length_m_ + (flat_ends_ ? 0.0 : 2.0 * radius_m_);
          const std::size_t rows = cells(side);
          du_ = side / static_cast<double>(rows);
          nu_ = rows + (flat_ends_ ? 2 : 0);
        }
      },
      shape.geometry);
  e1_ = detail::unit_normal_to(axis_);
  if (layout_ == Layout::facets) nv_ = 1;
  if (layout_ == Layout::along && group != nullptr && group->is_moving() &&
      norm(cross(group->axis, axis_)) > 1e-9) {
    // A pin: phi = 0 on the face that leads as the group turns.
    const double sense = group->angular_speed_rad_s > 0.0 ? 1.0 : -1.0;
    e1_ = normalized(cross(group->axis, axis_)) * sense;
    leading_face_ = true;
    const Vec3 to_axis = group->axis_point_m - origin_;
    const Vec3 across = cross(group->axis, axis_);
    if (std::abs(dot(to_axis, normalized(across))) < 1e-9 * std::max(1.0, length_m_)) {
      s_axis_m_ = dot(to_axis, axis_) - dot(to_axis, group->axis) * dot(group->axis, axis_);
      mirrored_half_ = s_axis_m_ > 0.0 && s_axis_m_ < length_m_;
    }
  }
  e2_ = cross(axis_, e1_);
  dv_ = 2.0 * pi / static_cast<double>(nv_);
  cells_.assign(size(), WearSums{});
}

Vec3 SurfaceMap::body_point(const Vec3& x, double cos_back, double sin_back) const {
  if (group_ == nullptr || (cos_back == 1.0 && sin_back == 0.0)) return x;
  return group_->axis_point_m +
         rotate_about(x - group_->axis_point_m, group_->axis, cos_back, sin_back);
}

std::size_t SurfaceMap::cell_of(const Vec3& world_point_m, double cos_back, double sin_back) const {
  if (layout_ == Layout::facets)
    return mesh_->query(body_point(world_point_m, cos_back, sin_back)).facet;
  const Vec3 d = body_point(world_point_m, cos_back, sin_back) - origin_;
  const double along = dot(d, axis_);
  const Vec3 across = d - axis_ * along;
  double v = std::atan2(dot(across, e2_), dot(across, e1_));
  std::size_t iu = 0;
  switch (layout_) {
    case Layout::polar:
      iu = detail::clamp_index(norm(across) / du_, nu_);
      break;
    case Layout::wall:
      iu = detail::clamp_index(along / du_, nu_);
      break;
    case Layout::facets:
      break;
    case Layout::along:
      if (mirrored_half_ && along < s_axis_m_) v = pi - v;
      if (flat_ends_) {
        // The face or the side, whichever is nearer: a contact point lies inside the overlap,
        // so one on an end face is just inside the end, not beyond it.
        const double to_side = radius_m_ - norm(across);
        if (std::min(along, length_m_ - along) < to_side)
          iu = along < 0.5 * length_m_ ? 0 : nu_ - 1;
        else
          iu = 1 + detail::clamp_index(along / du_, nu_ - 2);
      } else
        iu = detail::clamp_index((along - u0_) / du_, nu_);
      break;
  }
  return iu * nv_ + detail::clamp_index(angle_in_turn(v) / dv_, nv_);
}

std::string SurfaceMap::part(std::size_t cell) const {
  if (layout_ == Layout::polar) return "face";
  if (layout_ == Layout::facets) return "facet";
  if (flat_ends_ && u_index(cell) == 0) return "start_face";
  if (flat_ends_ && u_index(cell) == nu_ - 1) return "end_face";
  return "side";
}

double SurfaceMap::u_lo(std::size_t cell) const {
  const std::size_t iu = u_index(cell);
  if (!flat_ends_) return u0_ + static_cast<double>(iu) * du_;
  if (iu == 0) return 0.0;
  if (iu == nu_ - 1) return length_m_;
  return static_cast<double>(iu - 1) * du_;
}

double SurfaceMap::u_hi(std::size_t cell) const {
  const std::size_t iu = u_index(cell);
  if (flat_ends_ && (iu == 0 || iu == nu_ - 1)) return u_lo(cell);
  return u_lo(cell) + du_;
}

double SurfaceMap::v_lo(std::size_t cell) const {
  return static_cast<double>(cell % nv_) * dv_;
}
double SurfaceMap::v_hi(std::size_t cell) const {
  return v_lo(cell) + dv_;
}

double SurfaceMap::area_m2(std::size_t cell) const {
  switch (layout_) {
    case Layout::polar: {
      const double r0 = u_lo(cell), r1 = u_hi(cell);
      return 0.5 * (r1 * r1 - r0 * r0) * dv_;
    }
    case Layout::wall:
      return radius_m_ * du_ * dv_;
    case Layout::along:
      return part(cell) == "side" ? radius_m_ * du_ * dv_ : 0.5 * radius_m_ * radius_m_ * dv_;
    case Layout::facets: {
      const auto& t = mesh_->triangles()[cell];
      const std::vector<Vec3>& x = mesh_->vertices_m();
      return 0.5 * norm(cross(x[t[1]] - x[t[0]], x[t[2]] - x[t[0]]));
    }
  }
  return 0.0;
}

Vec3 SurfaceMap::on_surface(double u, double v) const {
  const Vec3 radial = e1_ * std::cos(v) + e2_ * std::sin(v);
  switch (layout_) {
    case Layout::polar:
      return origin_ + radial * u;
    case Layout::wall:
      return origin_ + axis_ * u + radial * radius_m_;
    case Layout::facets:
      return origin_;
    case Layout::along: {
      const double w = mirrored_half_ && u < s_axis_m_ ? pi - v : v;
      const Vec3 r = e1_ * std::cos(w) + e2_ * std::sin(w);
      // A capsule's caps: the zone at u lies on the sphere about the nearer end.
      const double beyond = u < 0.0 ? -u : u > length_m_ ? u - length_m_ : 0.0;
      const double ring = std::sqrt(std::max(0.0, radius_m_ * radius_m_ - beyond * beyond));
      return origin_ + axis_ * u + r * ring;
    }
  }
  return origin_;
}

std::vector<Vec3> SurfaceMap::corners_m(std::size_t cell) const {
  if (layout_ == Layout::facets) {
    const auto& t = mesh_->triangles()[cell];
    const std::vector<Vec3>& x = mesh_->vertices_m();
    return {x[t[0]], x[t[1]], x[t[2]]};
  }
  const double v0 = v_lo(cell), v1 = v_hi(cell);
  const std::string p = part(cell);
  if (p == "start_face" || p == "end_face") {
    const double u = u_lo(cell);
    return {origin_ + axis_ * u, on_surface(u, v0), on_surface(u, v1)};
  }
  const double u0 = u_lo(cell), u1 = u_hi(cell);
  if (layout_ == Layout::polar && u0 == 0.0)
    return {origin_, on_surface(u1, v0), on_surface(u1, v1)};
  return {on_surface(u0, v0), on_surface(u1, v0), on_surface(u1, v1), on_surface(u0, v1)};
}

WearRecorder::WearRecorder(const Simulation& sim, std::vector<SurfaceMap> maps,
                           double shear_threshold_J)
    : maps_(std::move(maps)),
      map_of_shape_(sim.setup().shapes.size(), -1),
      threshold_J_(shear_threshold_J),
      start_s_(sim.time_s()),
      end_s_(sim.time_s()) {
  for (std::size_t k = 0; k < maps_.size(); ++k)
    map_of_shape_.at(maps_[k].shape_index()) = static_cast<int>(k);
  std::uint32_t ids = 0;
  for (std::uint32_t id : sim.particles().id) ids = std::max(ids, id + 1);
  beads_.assign(ids, WearSums{});
}

const SurfaceMap* WearRecorder::map_of_shape(std::size_t s) const {
  return map_of_shape_[s] < 0 ? nullptr : &maps_[static_cast<std::size_t>(map_of_shape_[s])];
}

void WearRecorder::on_step(const Simulation& sim) {
  end_s_ = sim.time_s();
  // Each group turned back by its angle, once for the step.
  std::vector<std::pair<double, double>> back;
  for (double a : sim.group_angles_rad()) back.emplace_back(std::cos(a), -std::sin(a));
  const std::span<const ContactIncrement> incs = sim.step_increments();
  map_cell_.resize(incs.size());
  place_then_add(
      sim.settings().threads, incs.size(),
      [&](std::size_t k) {
        const ContactIncrement& inc = incs[k];
        map_cell_[k] = kNoCell;
        if (inc.kind == ContactKind::bead_bead || map_of_shape_[inc.partner] < 0) return;
        const SurfaceMap& map = maps_[static_cast<std::size_t>(map_of_shape_[inc.partner])];
        const int group = sim.setup().shapes[inc.partner].group;
        const auto [c, s] = group < 0 ? std::pair(1.0, 0.0) : back[static_cast<std::size_t>(group)];
        map_cell_[k] = static_cast<std::uint32_t>(map.cell_of(inc.point_m, c, s));
      },
      [&](auto&& owns) {
        for (std::size_t k = 0; k < incs.size(); ++k) {
          const ContactIncrement& inc = incs[k];
          const bool pair = inc.kind == ContactKind::bead_bead;
          const double share = pair ? 0.5 : 1.0;
          if (owns(inc.particle_id)) beads_[inc.particle_id].add(inc, share, threshold_J_);
          if (pair && owns(inc.partner)) beads_[inc.partner].add(inc, share, threshold_J_);
          if (map_cell_[k] != kNoCell && owns(map_cell_[k]))
            maps_[static_cast<std::size_t>(map_of_shape_[inc.partner])].cells()[map_cell_[k]].add(
                inc, 1.0, threshold_J_);
        }
      });
}

WearRates WearRates::of(const WearSums& s, double window_s) {
  const double w = window_s > 0.0 ? 1.0 / window_s : 0.0;
  return {s.normal_J() * w,           s.shear_J() * w,       s.channel_J[Channel::rolling] * w,
          s.archard_N_m * w,          s.impact_normal_J * w, s.impact_shear_J * w,
          s.impact_shear_above_J * w, s.impacts * w};
}

WearRates& WearRates::operator+=(const WearRates& o) {
  normal_W += o.normal_W;
  shear_W += o.shear_W;
  rolling_W += o.rolling_W;
  archard_W += o.archard_W;
  impact_normal_W += o.impact_normal_W;
  impact_shear_W += o.impact_shear_W;
  impact_shear_above_W += o.impact_shear_above_W;
  impacts_1_s += o.impacts_1_s;
  return *this;
}

WearRates WearRates::operator/(double n) const {
  return {normal_W / n,
          shear_W / n,
          rolling_W / n,
          archard_W / n,
          impact_normal_W / n,
          impact_shear_W / n,
          impact_shear_above_W / n,
          impacts_1_s / n};
}

std::vector<BeadIdentity> bead_identities(const ParticleStore& p,
                                          const std::vector<Species>& species) {
  std::uint32_t ids = 0;
  for (std::uint32_t id : p.id) ids = std::max(ids, id + 1);
  std::vector<BeadIdentity> out(ids);
  for (std::size_t i = 0; i < p.size(); ++i) {
    BeadIdentity& b = out[p.id[i]];
    b.material = p.material[i];
    b.diameter_m = 2.0 * p.radius_m[i];
    b.mass_kg = p.mass_kg[i];
    for (std::size_t k = 0; k < species.size(); ++k)
      if (species[k].material == p.material[i]) {
        b.species = k;
        b.size_class = species[k].sizes.class_of(b.diameter_m);
      }
  }
  return out;
}

std::vector<BeadClass> bead_classes(const WearRecorder& r, const std::vector<BeadIdentity>& beads,
                                    const std::vector<Species>& species) {
  std::vector<BeadClass> classes;
  std::vector<std::vector<std::size_t>> index(species.size());
  for (std::size_t k = 0; k < species.size(); ++k)
    for (std::size_t c = 0; c < species[k].sizes.class_count(); ++c) {
      index[k].push_back(classes.size());
      classes.push_back(
          {k, c, species[k].name + " " + species[k].sizes.class_name(c), 0, 0.0, 0.0, {}});
    }
  for (std::size_t id = 0; id < beads.size(); ++id) {
    BeadClass& c = classes[index[beads[id].species][beads[id].size_class]];
    ++c.beads;
    c.mass_kg += beads[id].mass_kg;
    c.mean_diameter_m += beads[id].diameter_m;
    c.total += WearRates::of(r.beads()[id], r.window_s());
  }
  for (BeadClass& c : classes)
    if (c.beads > 0) c.mean_diameter_m /= static_cast<double>(c.beads);
  return classes;
}

std::vector<FieldQuantity> surface_quantities(const WearRecorder& r, const SurfaceMap& map,
                                              const Material& material) {
  std::vector<FieldQuantity> q;
  auto add = [&](std::string name, auto&& value) {
    FieldQuantity f{std::move(name), std::vector<double>(map.size())};
    for (std::size_t k = 0; k < map.size(); ++k) {
      const double per = 1.0 / (map.area_m2(k) * r.window_s());
      f.values[k] = r.window_s() > 0.0 ? value(map.cells()[k]) * per : 0.0;
    }
    q.push_back(std::move(f));
  };
  add("impacts_1_m2_s", [](const WearSums& s) { return s.impacts; });
  add("normal_W_m2", [](const WearSums& s) { return s.normal_J(); });
  add("shear_W_m2", [](const WearSums& s) { return s.shear_J(); });
  add("dissipation_W_m2", [](const WearSums& s) { return s.channel_J.sum(ChannelRole::loss); });
  add("archard_W_m2", [](const WearSums& s) { return s.archard_N_m; });
  add("shear_impact_W_m2", [](const WearSums& s) { return s.impact_shear_J; });
  if (material.hardness_Pa > 0.0 && material.archard_coefficient > 0.0) {
    // Archard: dV/dt per m2 = K / H x F_n |v_slip| per m2 (the depth worn per second).
    const double k_over_h = material.archard_coefficient / material.hardness_Pa;
    add("archard_wear_m_s", [k_over_h](const WearSums& s) { return k_over_h * s.archard_N_m; });
  }
  return q;
}

std::vector<WearZone> wear_prone_zones(const WearRecorder& r, double fraction) {
  std::vector<WearZone> all;
  for (const SurfaceMap& m : r.maps())
    for (std::size_t k = 0; k < m.size(); ++k) {
      const double shear_W = r.window_s() > 0.0 ? m.cells()[k].shear_J() / r.window_s() : 0.0;
      all.push_back({m.name(), k, m.part(k), m.u_lo(k), m.u_hi(k), m.v_lo(k), m.v_hi(k),
                     shear_W / m.area_m2(k), shear_W});
    }
  const auto keep = static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(all.size())));
  std::partial_sort(
      all.begin(), all.begin() + static_cast<std::ptrdiff_t>(std::min(keep, all.size())), all.end(),
      [](const WearZone& a, const WearZone& b) { return a.shear_W_m2 > b.shear_W_m2; });
  all.resize(std::min(keep, all.size()));
  std::erase_if(all, [](const WearZone& z) { return !(z.shear_W > 0.0); });
  return all;
}

}  // namespace stirdem

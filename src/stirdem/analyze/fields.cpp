// SPDX-License-Identifier: MIT
#include "stirdem/analyze/fields.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "stirdem/analyze/owned_bins.hpp"
#include "stirdem/core/constants.hpp"

namespace stirdem {

CylindricalGrid::CylindricalGrid(Vec3 axis_point_m, Vec3 axis, double r_max_m, double z_min_m,
                                 double z_max_m, double cell_r_m, double cell_z_m, int theta_cells)
    : origin_(axis_point_m),
      axis_(normalized(axis)),
      z_min_(z_min_m),
      nr_(detail::cells_across(r_max_m, cell_r_m)),
      nt_(static_cast<std::size_t>(std::max(1, theta_cells))),
      nz_(detail::cells_across(z_max_m - z_min_m, cell_z_m)) {
  if (!(r_max_m > 0.0) || !(z_max_m > z_min_m))
    throw std::invalid_argument("a field grid needs a radius and a height");
  // The radial reference: the x axis where the axis is z (so theta is the usual angle).
  e1_ = detail::unit_normal_to(axis_);
  e2_ = cross(axis_, e1_);
  dr_ = r_max_m / static_cast<double>(nr_);
  dz_ = (z_max_m - z_min_m) / static_cast<double>(nz_);
  dtheta_ = 2.0 * pi / static_cast<double>(nt_);
  inv_dr_ = 1.0 / dr_;
  inv_dz_ = 1.0 / dz_;
  inv_dtheta_ = 1.0 / dtheta_;
}

double CylindricalGrid::volume_m3(std::size_t cell) const {
  const std::size_t ir = cell % nr_;
  const double r0 = r_edge_m(ir), r1 = r_edge_m(ir + 1);
  return 0.5 * (r1 * r1 - r0 * r0) * dtheta_ * dz_;
}

CylindricalGrid::Local CylindricalGrid::local(const Vec3& x, bool with_theta) const {
  const Vec3 d = x - origin_;
  Local l;
  l.z_m = dot(d, axis_);
  const Vec3 across = d - axis_ * l.z_m;
  l.r_m = norm(across);
  l.radial = l.r_m > 0.0 ? across / l.r_m : e1_;
  l.tangential = cross(axis_, l.radial);
  l.theta_rad = (with_theta || nt_ > 1) ? std::atan2(dot(across, e2_), dot(across, e1_)) : 0.0;
  return l;
}

std::size_t CylindricalGrid::cell_of(const Local& l, double frame_angle_rad) const {
  const std::size_t ir = detail::clamp_index(l.r_m * inv_dr_, nr_);
  const std::size_t iz = detail::clamp_index((l.z_m - z_min_) * inv_dz_, nz_);
  std::size_t it = 0;
  if (nt_ > 1) {
    const double turns = (l.theta_rad - frame_angle_rad) * (0.5 / pi);
    it = detail::clamp_index((turns - std::floor(turns)) * static_cast<double>(nt_), nt_);
  }
  return index(ir, it, iz);
}

FieldRecorder::FieldRecorder(const Simulation& sim, std::vector<FieldFrame> frames,
                             double state_interval_s, double gaussian_width_m)
    : frames_(std::move(frames)),
      gaussian_width_m_(gaussian_width_m),
      state_interval_s_(state_interval_s),
      start_s_(sim.time_s()),
      end_s_(sim.time_s()),
      next_sample_s_(sim.time_s() + state_interval_s) {
  for (FieldFrame& f : frames_) {
    if (!f.grid.same_axis(frames_.front().grid))
      throw std::invalid_argument("the frames of a field recorder share one axis");
    with_theta_ = with_theta_ || f.grid.theta_cells() > 1;
    f.cells.assign(f.grid.size(), FieldCell{});
    group_speed_rad_s_.push_back(
        f.group < 0 ? 0.0
                    : sim.setup().groups[static_cast<std::size_t>(f.group)].angular_speed_rad_s);
  }
}

std::vector<double> FieldRecorder::frame_angles(const Simulation& sim) const {
  std::vector<double> angle(frames_.size(), 0.0);
  for (std::size_t f = 0; f < frames_.size(); ++f)
    if (frames_[f].group >= 0)
      angle[f] = sim.group_angles_rad()[static_cast<std::size_t>(frames_[f].group)];
  return angle;
}

void FieldRecorder::place(std::size_t k, const Vec3& x, const std::vector<double>& angle) {
  const std::size_t nf = frames_.size();
  locals_[k] = frames_.front().grid.local(x, with_theta_);
  for (std::size_t f = 0; f < nf; ++f)
    cell_index_[k * nf + f] =
        static_cast<std::uint32_t>(frames_[f].grid.cell_of(locals_[k], angle[f]));
}

void FieldRecorder::on_step(const Simulation& sim) {
  add_contacts(sim);
  sample_if_due(sim);
}

void FieldRecorder::sample_if_due(const Simulation& sim) {
  if (sim.time_s() >= next_sample_s_ - 1e-6 * state_interval_s_) {  // (the clock rounds)
    sample_particles(sim);
    next_sample_s_ += state_interval_s_;
  }
}

void FieldRecorder::add_contacts(const Simulation& sim) {
  end_s_ = sim.time_s();
  const std::span<const ContactIncrement> incs = sim.step_increments();
  const std::size_t nf = frames_.size();
  const std::vector<double> angle = frame_angles(sim);
  cell_index_.resize(incs.size() * nf);
  locals_.resize(incs.size());
  place_then_add(
      sim.settings().threads, incs.size(), [&](std::size_t k) { place(k, incs[k].point_m, angle); },
      [&](auto&& owns) {
        for (std::size_t k = 0; k < incs.size(); ++k) {
          const ContactIncrement& inc = incs[k];
          auto add = [&](FieldCell& c, double weight) {
            for (std::size_t ch = 0; ch < kEventChannelCount; ++ch)
              c.channel_J.J[ch] += weight * inc.energy_J.J[ch];
            c.loss_by_kind_J[index_of(inc.kind)] += weight * inc.energy_J.sum(ChannelRole::loss);
            if (inc.impact) c.impacts += weight;
          };
          for (std::size_t f = 0; f < nf; ++f) {
            if (gaussian_width_m_ > 0.0) {
              frames_[f].grid.spread(locals_[k], angle[f], CylindricalGrid::Kernel::gaussian,
                                     gaussian_width_m_, [&](std::size_t cell, double weight) {
                                       if (owns(cell)) add(frames_[f].cells[cell], weight);
                                     });
              continue;
            }
            const std::uint32_t cell = cell_index_[k * nf + f];
            if (owns(cell)) add(frames_[f].cells[cell], 1.0);
          }
        }
      });
}

void FieldRecorder::sample_particles(const Simulation& sim) {
  ++samples_;
  const ParticleStore& p = sim.particles();
  const std::size_t nf = frames_.size();
  const std::vector<double> angle = frame_angles(sim);
  cell_index_.resize(p.size() * nf);
  locals_.resize(p.size());
  // (Each frame's sums on one thread: the spreading is the costly part, done once.)
  place_then_add_by_part(
      sim.settings().threads, p.size(), nf,
      [&](std::size_t i) { place(i, p.position_m[i], angle); },
      [&](std::size_t k) {
        FieldFrame& f = frames_[k];
        const double omega = group_speed_rad_s_[k];
        for (std::size_t i = 0; i < p.size(); ++i) {
          const CylindricalGrid::Local& l = locals_[i];
          const double r_i = p.radius_m[i];
          const double volume = 4.0 / 3.0 * pi * r_i * r_i * r_i;
          const Vec3& v = p.velocity_m_s[i];
          const Vec3 cyl{dot(v, l.radial), dot(v, l.tangential), dot(v, f.grid.axis())};
          auto add = [&](FieldCell& c, double weight, bool with_volume) {
            if (with_volume) c.volume_m3 += weight * volume;
            c.particles += weight;
            c.velocity_m_s += cyl * weight;
            c.relative_theta_velocity_m_s += weight * (cyl.y - omega * l.r_m);
            c.speed2_m2_s2 += weight * norm2(v);
          };
          if (gaussian_width_m_ > 0.0) {
            f.grid.spread(
                l, angle[k], CylindricalGrid::Kernel::gaussian, gaussian_width_m_,
                [&](std::size_t cell, double weight) { add(f.cells[cell], weight, true); });
            continue;
          }
          // Binned: the velocities by the centre's cell, the volume spread over the sphere's.
          f.grid.spread(l, angle[k], CylindricalGrid::Kernel::sphere, r_i,
                        [&](std::size_t cell, double fraction) {
                          f.cells[cell].volume_m3 += fraction * volume;
                        });
          add(f.cells[cell_index_[i * nf + k]], 1.0, false);
        }
      });
}

std::vector<FieldQuantity> field_quantities(const FieldRecorder& r, const FieldFrame& f) {
  const std::size_t n = f.cells.size();
  const double window_s = r.window_s();
  const auto samples = static_cast<double>(r.state_samples());
  std::vector<FieldQuantity> q;
  auto add = [&](std::string name, auto&& value) {
    FieldQuantity fq{std::move(name), std::vector<double>(n)};
    for (std::size_t k = 0; k < n; ++k) fq.values[k] = value(f.cells[k], f.grid.volume_m3(k));
    q.push_back(std::move(fq));
  };
  auto rate = [&](double amount, double volume_m3) {
    return window_s > 0.0 ? amount / (volume_m3 * window_s) : 0.0;
  };
  add("dissipation_W_m3",
      [&](const FieldCell& c, double v) { return rate(c.channel_J.sum(ChannelRole::loss), v); });
  for (const ChannelInfo& ch : kEventChannels)
    add(std::string(ch.name) + "_W_m3",
        [&](const FieldCell& c, double v) { return rate(c.channel_J[ch.channel], v); });
  for (LossMode mode : {LossMode::normal, LossMode::shear})
    add(mode == LossMode::normal ? "normal_W_m3" : "shear_W_m3",
        [&](const FieldCell& c, double v) { return rate(c.channel_J.sum(mode), v); });
  for (const ContactKindInfo& kind : kContactKinds)
    add(std::string(kind.name) + "_dissipation_W_m3", [&](const FieldCell& c, double v) {
      return rate(c.loss_by_kind_J[index_of(kind.kind)], v);
    });
  add("collisions_1_m3_s", [&](const FieldCell& c, double v) { return rate(c.impacts, v); });
  add("solid_fraction", [&](const FieldCell& c, double v) {
    return samples > 0 ? c.volume_m3 / (v * samples) : 0.0;
  });
  auto mean = [](double sum, double count) { return count > 0.0 ? sum / count : 0.0; };
  add("velocity_r_m_s",
      [&](const FieldCell& c, double) { return mean(c.velocity_m_s.x, c.particles); });
  add("velocity_theta_m_s",
      [&](const FieldCell& c, double) { return mean(c.velocity_m_s.y, c.particles); });
  add("velocity_z_m_s",
      [&](const FieldCell& c, double) { return mean(c.velocity_m_s.z, c.particles); });
  if (f.group >= 0)
    add("velocity_theta_relative_m_s", [&](const FieldCell& c, double) {
      return mean(c.relative_theta_velocity_m_s, c.particles);
    });
  // Granular temperature T = (<|v|^2> - |<v>|^2) / 3, about the cell's mean velocity.
  add("granular_temperature_m2_s2", [&](const FieldCell& c, double) {
    if (c.particles < 2.0) return 0.0;
    const Vec3 m = c.velocity_m_s / c.particles;
    return std::max(0.0, (c.speed2_m2_s2 / c.particles - norm2(m)) / 3.0);
  });
  add("particle_samples", [&](const FieldCell& c, double) { return c.particles; });
  return q;
}

}  // namespace stirdem

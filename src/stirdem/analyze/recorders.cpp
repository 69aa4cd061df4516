// SPDX-License-Identifier: MIT
#include "stirdem/analyze/recorders.hpp"

#include <algorithm>

namespace stirdem {

const char* contact_kind_name(ContactKind kind) {
  switch (kind) {
    case ContactKind::bead_bead:
      return "bead_bead";
    case ContactKind::bead_wall:
      return "bead_wall";
    case ContactKind::bead_moving_shape:
      return "bead_moving_shape";
  }
  return "unknown";
}

TrajectoryRecorder::TrajectoryRecorder(const std::filesystem::path& path, double interval_s)
    : schedule_(interval_s),
      csv_(path, {"time_s", "id", "x_m", "y_m", "z_m", "vx_m_s", "vy_m_s", "vz_m_s", "wx_rad_s",
                  "wy_rad_s", "wz_rad_s", "radius_m"}) {}

void TrajectoryRecorder::on_step(const Simulation& sim, bool force) {
  if (!schedule_.due(sim.time_s()) && !force) return;
  const ParticleStore& p = sim.particles();
  // Rows in stable-id order, whatever order the store is in.
  std::vector<std::uint32_t> by_id(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) by_id[i] = static_cast<std::uint32_t>(i);
  std::sort(by_id.begin(), by_id.end(), [&](auto a, auto b) { return p.id[a] < p.id[b]; });
  for (std::uint32_t i : by_id) {
    const Vec3& x = p.position_m[i];
    const Vec3& v = p.velocity_m_s[i];
    const Vec3& w = p.angular_velocity_rad_s[i];
    csv_.add(sim.time_s()).add(static_cast<long long>(p.id[i]));
    csv_.add(x.x).add(x.y).add(x.z).add(v.x).add(v.y).add(v.z).add(w.x).add(w.y).add(w.z);
    csv_.add(p.radius_m[i]);
    csv_.end_row();
  }
}

namespace {
std::vector<std::string> energy_header(const Simulation& sim) {
  std::vector<std::string> h{"time_s",
                             "kinetic_translational_J",
                             "kinetic_rotational_J",
                             "gravitational_J",
                             "elastic_normal_J",
                             "elastic_tangential_J",
                             "elastic_rolling_J",
                             "work_in_J",
                             "normal_damping_J",
                             "tangential_damping_J",
                             "sliding_J",
                             "rolling_J",
                             "stiffness_work_J",
                             "balance_residual_J"};
  for (const ShapeGroup& g : sim.setup().groups) {
    h.push_back(g.name + "_torque_N_m");
    h.push_back(g.name + "_power_W");
  }
  return h;
}
}  // namespace

EnergyRecorder::EnergyRecorder(const std::filesystem::path& path, const Simulation& sim,
                               double interval_s)
    : schedule_(interval_s), csv_(path, energy_header(sim)), start_(sim.ledger()) {}

void EnergyRecorder::on_step(const Simulation& sim, bool force) {
  if (!schedule_.due(sim.time_s()) && !force) return;
  const EnergyLedger& l = sim.ledger();
  csv_.add(sim.time_s());
  csv_.add(l.kinetic_translational_J).add(l.kinetic_rotational_J).add(l.gravitational_J);
  csv_.add(l.normal_elastic_J).add(l.tangential_elastic_J).add(l.rolling_elastic_J);
  csv_.add(l.work_in_J()).add(l.normal_damping_J).add(l.tangential_damping_J).add(l.sliding_J);
  csv_.add(l.rolling_J).add(l.stiffness_work_J).add(balance_residual_J(start_, l));
  for (const GroupLoad& load : sim.group_loads()) csv_.add(load.torque_N_m).add(load.power_W);
  csv_.end_row();
}

EventRecorder::EventRecorder(const std::filesystem::path& path)
    : csv_(path,
           {"kind", "particle_id", "partner", "material_i", "material_j", "radius_i_m",
            "radius_j_m", "start_time_s", "duration_s", "impact_speed_m_s", "rebound_speed_m_s",
            "max_overlap_m", "max_normal_force_N", "max_strain_energy_J", "normal_damping_J",
            "tangential_damping_J", "sliding_J", "rolling_J", "ended_by_separation"}) {}

void EventRecorder::on_step(const Simulation& sim) {
  for (const ContactEvent& e : sim.step_events()) {
    ++counts_[static_cast<int>(e.kind)];
    csv_.add(contact_kind_name(e.kind)).add(static_cast<long long>(e.particle_id));
    csv_.add(static_cast<long long>(e.partner));
    csv_.add(sim.setup().materials[static_cast<std::size_t>(e.material_i)].name);
    csv_.add(sim.setup().materials[static_cast<std::size_t>(e.material_j)].name);
    csv_.add(e.radius_i_m).add(e.radius_j_m).add(e.start_time_s).add(e.duration_s);
    csv_.add(e.impact_speed_m_s).add(e.rebound_speed_m_s).add(e.max_overlap_m);
    csv_.add(e.max_normal_force_N).add(e.max_strain_energy_J).add(e.normal_damping_J);
    csv_.add(e.tangential_damping_J).add(e.sliding_J).add(e.rolling_J);
    csv_.add(static_cast<long long>(e.ended_by_separation ? 1 : 0));
    csv_.end_row();
  }
}

}  // namespace stirdem

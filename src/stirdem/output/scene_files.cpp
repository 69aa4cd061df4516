// SPDX-License-Identifier: MIT
#include "stirdem/output/scene_files.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "stirdem/output/summary_json.hpp"

namespace stirdem {

TrajectoryWriter::TrajectoryWriter(const std::filesystem::path& path, double interval_s)
    : schedule_(interval_s),
      csv_(path, {"time_s", "id", "x_m", "y_m", "z_m", "vx_m_s", "vy_m_s", "vz_m_s", "wx_rad_s",
                  "wy_rad_s", "wz_rad_s", "radius_m"}) {}

void TrajectoryWriter::on_step(const Simulation& sim, bool force) {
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
  std::vector<std::string> h{"time_s"};
  for (const StoreInfo& s : kStores) h.push_back(std::string(s.name) + "_J");
  h.push_back("work_in_J");
  for (const ChannelInfo& c : kChannels) h.push_back(std::string(c.name) + "_J");
  h.push_back("balance_residual_J");
  for (const ShapeGroup& g : sim.setup().groups) {
    h.push_back(g.name + "_torque_N_m");
    h.push_back(g.name + "_power_W");
  }
  return h;
}
}  // namespace

EnergyWriter::EnergyWriter(const std::filesystem::path& path, const Simulation& sim,
                           double interval_s)
    : schedule_(interval_s), csv_(path, energy_header(sim)), start_(sim.ledger()) {}

void EnergyWriter::on_step(const Simulation& sim, bool force) {
  if (!schedule_.due(sim.time_s()) && !force) return;
  const EnergyLedger& l = sim.ledger();
  csv_.add(sim.time_s());
  for (double e : l.stored) csv_.add(e);
  csv_.add(l.work_in_J());
  for (double e : l.channel_J.J) csv_.add(e);
  csv_.add(balance_residual_J(start_, l));
  for (const GroupLoad& load : sim.group_loads()) csv_.add(load.torque_N_m).add(load.power_W);
  csv_.end_row();
}

namespace {
std::vector<std::string> event_header() {
  std::vector<std::string> h{"kind",
                             "particle_id",
                             "partner",
                             "material_i",
                             "material_j",
                             "radius_i_m",
                             "radius_j_m",
                             "start_time_s",
                             "duration_s",
                             "impact_speed_m_s",
                             "rebound_speed_m_s",
                             "max_overlap_m",
                             "max_normal_force_N",
                             "max_strain_energy_J"};
  for (std::size_t k = 0; k < kEventChannelCount; ++k)
    h.push_back(std::string(kChannels[k].name) + "_J");
  h.push_back("ended_by_separation");
  return h;
}
}  // namespace

EventWriter::EventWriter(const std::filesystem::path& path) : csv_(path, event_header()) {}

void EventWriter::on_step(const Simulation& sim) {
  for (const ContactEvent& e : sim.step_events()) {
    ++counts_[index_of(e.kind)];
    csv_.add(std::string(name_of(e.kind))).add(static_cast<long long>(e.particle_id));
    csv_.add(static_cast<long long>(e.partner));
    csv_.add(sim.setup().materials[static_cast<std::size_t>(e.material_i)].name);
    csv_.add(sim.setup().materials[static_cast<std::size_t>(e.material_j)].name);
    csv_.add(e.radius_i_m).add(e.radius_j_m).add(e.start_time_s).add(e.duration_s);
    csv_.add(e.impact_speed_m_s).add(e.rebound_speed_m_s).add(e.max_overlap_m);
    csv_.add(e.max_normal_force_N).add(e.max_strain_energy_J);
    for (double j : e.energy_J.J) csv_.add(j);
    csv_.add(static_cast<long long>(e.ended_by_separation ? 1 : 0));
    csv_.end_row();
  }
}

std::string scene_summary_json(const RunSummary& s, const SceneSetup& setup) {
  using nlohmann::json;
  const EnergyLedger& a = s.start;
  const EnergyLedger& b = s.end;
  json group_work = json::object();
  for (std::size_t g = 0; g < setup.groups.size(); ++g)
    group_work[setup.groups[g].name] = b.group_work_J[g] - a.group_work_J[g];
  const BalanceTerms t = balance_terms(a, b);
  json energy = {{"work_in_J", t.work_in_J}, {"work_in_by_group_J", group_work}};
  const ChannelEnergies change = b.channel_J - a.channel_J;
  for (const ChannelInfo& c : kChannels) energy[std::string(c.name) + "_J"] = change[c.channel];
  energy["dissipated_J"] = t.dissipated_J;
  energy["kinetic_start_J"] = a.kinetic_J();
  energy["kinetic_end_J"] = b.kinetic_J();
  energy["kinetic_change_J"] = t.kinetic_change_J;
  energy["potential_change_J"] = t.potential_change_J;
  energy["elastic_change_J"] = t.elastic_change_J;
  energy["stored_change_J"] = t.stored_change_J;
  energy["energy_balance_error_J"] = t.residual_J;
  energy["energy_balance_error_rel"] = s.energy_balance_error_rel();
  const json j = {
      {"case", s.case_source},
      {"complete", s.complete},
      {"stopped_by", s.stopped_by},
      {"particles", s.particles},
      {"threads", s.threads},
      {"time_step_s", s.time_step_s},
      {"steps_per_contact", s.steps_per_contact},
      {"shortest_contact_s", s.shortest_contact_s},
      {"limiting_pair", s.limiting_pair},
      {"steps", s.steps},
      {"simulated_time_s", s.simulated_time_s},
      {"wall_time_s", s.wall_time_s},
      {"particle_steps_per_second", s.particle_steps_per_second()},
      {"neighbor_builds", s.neighbor_builds},
      {"phase_share", phase_share_json(s.phases)},
      {"energy", energy},
      {"dissipation_by_kind_J", kinds_json(channels_by_kind(a, b, setup), 1.0)},
      {"surfaces", surfaces_json(surface_flows(a, b, setup), 1.0, "J")},
      {"events", by_kind_json(s.events)},
  };
  return j.dump(2) + "\n";
}

}  // namespace stirdem

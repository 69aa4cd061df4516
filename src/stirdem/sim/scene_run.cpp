// SPDX-License-Identifier: MIT
#include "stirdem/sim/scene_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

#include "stirdem/analyze/recorders.hpp"

namespace stirdem {

double RunSummary::energy_balance_error_rel() const {
  const double scale =
      std::max({std::abs(end.work_in_J() - start.work_in_J()),
                end.dissipated_J() - start.dissipated_J(), start.kinetic_J(), 1e-300});
  return balance_residual_J(start, end) / scale;
}

RunSummary run_scene(const SceneCase& c, RunDirectory& out, const std::atomic<bool>& stop,
                     const ProgressCallback& progress) {
  using Clock = std::chrono::steady_clock;
  out.write_text("case.resolved.toml", resolved_case_toml(c));

  Simulation sim(c.setup, c.settings);
  for (const ParticleInit& p : c.particles) sim.add_particle(p);
  sim.initialize();
  check_initial_overlaps(c, sim, max_initial_overlap_fraction);

  TrajectoryRecorder trajectory(out.staged("trajectory.csv"), c.trajectory_interval_s);
  EnergyRecorder energy(out.staged("energy.csv"), sim, c.energy_interval_s);
  EventRecorder events(out.staged("contacts.csv"));
  trajectory.on_step(sim);
  energy.on_step(sim);

  RunSummary s;
  s.case_source = c.source;
  s.particles = sim.particles().size();
  s.threads = c.settings.threads;
  s.time_step_s = c.settings.time_step_s;
  s.steps_per_contact = c.steps_per_contact;
  s.shortest_contact_s = c.time_step_limit.shortest_contact_s;
  s.limiting_pair = c.time_step_limit.limiting_pair;
  s.start = sim.ledger();

  const auto steps =
      static_cast<std::uint64_t>(std::ceil(c.duration_s / c.settings.time_step_s - 1e-9));
  const auto t0 = Clock::now();
  auto last_report = t0;
  for (std::uint64_t k = 0; k < steps; ++k) {
    if (stop.load(std::memory_order_relaxed)) {
      s.complete = false;
      s.stopped_by = "signal";
      break;
    }
    sim.step();
    trajectory.on_step(sim);
    energy.on_step(sim);
    events.on_step(sim);
    const auto now = Clock::now();
    if (progress && now - last_report > std::chrono::milliseconds(500)) {
      const double wall = std::chrono::duration<double>(now - t0).count();
      const double rate = static_cast<double>(k + 1) / wall;
      progress(
          {"scene", sim.time_s(), c.duration_s, rate, static_cast<double>(steps - k - 1) / rate});
      last_report = now;
    }
  }
  s.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  // The last state is always recorded, and contacts still open are logged as such.
  trajectory.on_step(sim, true);
  energy.on_step(sim, true);
  sim.close_open_contacts();
  events.on_step(sim);

  s.steps = sim.step_count();
  s.simulated_time_s = sim.time_s();
  s.neighbor_builds = sim.neighbor_builds();
  s.phases = sim.phase_times();
  s.end = sim.ledger();
  for (int k = 0; k < 3; ++k) s.events[k] = events.count(static_cast<ContactKind>(k));
  out.write_text("summary.json", summary_json(s, c.setup.groups));
  return s;
}

std::string summary_json(const RunSummary& s, const std::vector<ShapeGroup>& groups) {
  using nlohmann::json;
  const EnergyLedger& a = s.start;
  const EnergyLedger& b = s.end;
  const double total = s.phases.total();
  auto share = [&](double t) { return total > 0.0 ? t / total : 0.0; };
  json group_work = json::object();
  for (std::size_t g = 0; g < groups.size(); ++g)
    group_work[groups[g].name] = b.group_work_J[g] - a.group_work_J[g];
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
      {"phase_share",
       {{"neighbor", share(s.phases.neighbor_s)},
        {"bead_bead_contacts", share(s.phases.pair_contacts_s)},
        {"bead_wall_contacts", share(s.phases.wall_contacts_s)},
        {"integration", share(s.phases.integration_s)}}},
      {"energy",
       {{"work_in_J", b.work_in_J() - a.work_in_J()},
        {"work_in_by_group_J", group_work},
        {"normal_damping_J", b.normal_damping_J - a.normal_damping_J},
        {"tangential_damping_J", b.tangential_damping_J - a.tangential_damping_J},
        {"sliding_J", b.sliding_J - a.sliding_J},
        {"rolling_J", b.rolling_J - a.rolling_J},
        {"dissipated_J", b.dissipated_J() - a.dissipated_J()},
        {"stiffness_work_J", b.stiffness_work_J - a.stiffness_work_J},
        {"kinetic_start_J", a.kinetic_J()},
        {"kinetic_end_J", b.kinetic_J()},
        {"stored_change_J", b.stored_J() - a.stored_J()},
        {"energy_balance_error_J", balance_residual_J(a, b)},
        {"energy_balance_error_rel", s.energy_balance_error_rel()}}},
      {"events",
       {{"bead_bead", s.events[0]},
        {"bead_wall", s.events[1]},
        {"bead_moving_shape", s.events[2]}}},
  };
  return j.dump(2) + "\n";
}

}  // namespace stirdem

// SPDX-License-Identifier: MIT
#include "stirdem/app/scene_job.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "stirdem/app/watchdog.hpp"
#include "stirdem/output/scene_files.hpp"

namespace stirdem {

void check_initial_overlaps(const SceneCase& c, const Simulation& sim, double max_fraction) {
  const Simulation::Overlap o = sim.deepest_overlap();
  if (o.fraction <= max_fraction) return;
  const std::string partner = o.with_shape
                                  ? fmt::format("shape \"{}\"", c.setup.shapes[o.partner].name)
                                  : fmt::format("particle[{}]", o.partner);
  throw InputError(fmt::format(
      "{}: particle[{}] starts {:.0f} % of its radius inside {} (at most {:.0f} % is accepted)",
      c.source, o.particle_id, 100 * o.fraction, partner, 100 * max_fraction));
}

Simulation build_scene(const SceneCase& c) {
  Simulation sim(c.setup, c.settings);
  for (const ParticleInit& p : c.particles) sim.add_particle(p);
  sim.initialize();
  check_initial_overlaps(c, sim, max_initial_overlap_fraction);
  return sim;
}

RunSummary run_scene(const SceneCase& c, RunDirectory& out, const std::atomic<bool>& stop,
                     const ProgressCallback& progress) {
  using Clock = std::chrono::steady_clock;
  out.write_text("case.resolved.toml", resolved_case_toml(c));

  Simulation sim = build_scene(c);
  TrajectoryWriter trajectory(out.staged("trajectory.csv"), c.trajectory_interval_s);
  EnergyWriter energy(out.staged("energy.csv"), sim, c.energy_interval_s);
  EventWriter events(out.staged("contacts.csv"));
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
  BalanceWatch balance(sim);
  for (std::uint64_t k = 0; k < steps; ++k) {
    if (stop.load(std::memory_order_relaxed)) {
      s.complete = false;
      s.stopped_by = "signal";
      break;
    }
    sim.step();
    auto why = watchdog(sim);
    if (!why && c.bounds_m) why = outside_bounds(sim, c.bounds_m->first, c.bounds_m->second);
    if (why || (why = balance.check(sim))) {
      s.complete = false;
      s.stopped_by = "watchdog: " + *why;
      break;
    }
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
  s.events = events.counts();
  out.write_text("summary.json", scene_summary_json(s, sim.setup()));
  return s;
}

}  // namespace stirdem

// SPDX-License-Identifier: MIT
#include "stirdem/app/mill_job.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>

#include "stirdem/analyze/sampling_recorders.hpp"
#include "stirdem/analyze/schedule.hpp"
#include "stirdem/analyze/statistics.hpp"
#include "stirdem/app/watchdog.hpp"
#include "stirdem/core/error.hpp"
#include "stirdem/output/field_files.hpp"
#include "stirdem/output/mill_files.hpp"
#include "stirdem/output/vtk_frames.hpp"

namespace stirdem {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Steps the simulation for `duration_s` (a whole number of steps), calling on_step after each
// step, which returns false to end the stage there. Returns false when stopped early (by a
// signal, or by the watchdog: then `blew_up` says why). The stage's times go into `stages`.
template <class OnStep>
bool run_stage(Simulation& sim, const PinMill& mill, const std::string& stage, double duration_s,
               const std::atomic<bool>& stop, const ProgressCallback& progress,
               std::string& blew_up, std::vector<StageTime>& stages, OnStep&& on_step) {
  const double dt = sim.settings().time_step_s;
  const auto steps = static_cast<std::uint64_t>(std::ceil(duration_s / dt - 1e-9));
  const auto t0 = Clock::now();
  const double start_s = sim.time_s();
  const PhaseTimes phases_before = sim.phase_times();
  auto last = t0;
  BalanceWatch balance(sim);
  bool running = true;
  std::uint64_t k = 0;
  for (; k < steps; ++k) {
    if (stop.load(std::memory_order_relaxed)) {
      running = false;
      break;
    }
    sim.step();
    if (auto why = watchdog(sim);
        why || (why = outside_chamber(sim, mill)) || (why = balance.check(sim))) {
      blew_up = *why;
      running = false;
      ++k;
      break;
    }
    if (!on_step()) {
      ++k;
      break;
    }
    const auto now = Clock::now();
    if (progress && now - last > std::chrono::milliseconds(1000)) {
      const double rate = static_cast<double>(k + 1) / seconds_since(t0);
      progress({stage, static_cast<double>(k + 1) * dt, duration_s, rate,
                static_cast<double>(steps - k - 1) / rate});
      last = now;
    }
  }
  stages.push_back(
      {stage, sim.time_s() - start_s, seconds_since(t0), k, dt, sim.phase_times() - phases_before});
  return running;
}

// The simulation of a mill case at `factor` times its stiffness with the step `time_step_s`:
// empty, or holding the particles of `from` (in id order, so that ids stay), at its clock, its
// stirrer's angle and speed.
std::unique_ptr<Simulation> mill_simulation(const MillCase& c, double factor, double time_step_s,
                                            const Simulation* from) {
  SceneSetup setup = c.setup;
  if (factor != 1.0) setup.contacts = c.setup.contacts.with_stiffness_times(factor);
  if (from) setup.groups = from->setup().groups;
  SimulationSettings settings = c.settings;
  settings.time_step_s = time_step_s;
  auto sim = std::make_unique<Simulation>(std::move(setup), settings);
  if (!from) return sim;
  const ParticleStore& p = from->particles();
  std::vector<std::size_t> by_id(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) by_id[p.id[i]] = i;
  for (std::size_t i : by_id)
    sim->add_particle({p.position_m[i], p.velocity_m_s[i], p.angular_velocity_rad_s[i],
                       p.radius_m[i], p.material[i]});
  sim->resume_at(from->time_s(), from->group_angles_rad());
  sim->initialize();
  return sim;
}

// Writes the fields and the wear files of the sampling window; their figures where matplotlib
// draws them (a run is not lost for a figure: the reason goes into the summary).
void write_recorded(RunDirectory& out, const Simulation& sim, const MillCase& c,
                    const SamplingRecorders& recorders, MillRunSummary& s) {
  const std::optional<FieldRecorder>& fields = recorders.fields();
  const std::optional<WearRecorder>& wear = recorders.wear();
  if (wear) {
    write_bead_wear(out.staged("wear"), *wear, sim.particles(), c.species, c.setup.materials);
    write_surface_maps(out.staged("surfaces"), *wear, c.setup.materials);
    s.wear_recorded = true;
    s.bead_classes = bead_classes(*wear, bead_identities(sim.particles(), c.species), c.species);
    s.wear_zones = wear_prone_zones(*wear, 0.05);
  }
  if (fields) write_fields(out.staged("fields"), *fields);
  try {
    if (fields) draw_field_maps(out.staged("fields"), *fields);
    if (wear) draw_surface_maps(out.staged("surfaces"), *wear);
  } catch (const std::runtime_error& e) {
    s.figures_error = e.what();
  }
}

}  // namespace

void fill_mill(Simulation& sim, const MillCase& c) {
  struct Item {
    double diameter_m;
    int material;
  };
  std::vector<Item> items;
  for (std::size_t k = 0; k < c.species.size(); ++k)
    for (double d : c.diameters_m[k]) items.push_back({d, c.species[k].material});
  // A random order, then largest first (stable, so equal sizes stay mixed across species).
  std::mt19937_64 rng(c.seed + 1);
  std::shuffle(items.begin(), items.end(), rng);
  std::stable_sort(items.begin(), items.end(),
                   [](const Item& a, const Item& b) { return a.diameter_m > b.diameter_m; });
  std::vector<double> diameters;
  for (const Item& it : items) diameters.push_back(it.diameter_m);

  std::vector<PlacedShape> shapes;
  for (const Shape& s : c.setup.shapes)
    shapes.emplace_back(
        s, s.group >= 0 ? &c.setup.groups[static_cast<std::size_t>(s.group)] : nullptr);
  const std::vector<Vec3> sites = layered_packing(diameters, 0.5 * c.mill.chamber_diameter_m, 0.0,
                                                  c.mill.chamber_height_m, shapes);
  if (sites.size() < items.size())
    throw InputError(fmt::format(
        "{}: cannot place the charge: {} of its {} particles fit in the chamber, clear of the "
        "stirrer, in loose layers (fewer or smaller particles, or a larger chamber)",
        c.source, sites.size(), items.size()));
  for (std::size_t k = 0; k < items.size(); ++k)
    sim.add_particle({sites[k], {}, {}, 0.5 * items[k].diameter_m, items[k].material});
}

std::size_t check_mill_fill(const MillCase& c) {
  Simulation sim(c.setup, c.settings);
  fill_mill(sim, c);
  return sim.particles().size();
}

MillRunSummary run_mill(const MillCase& c, RunDirectory& out, const std::atomic<bool>& stop,
                        const ProgressCallback& progress) {
  const auto t_start = Clock::now();
  out.write_text("case.resolved.toml", resolved_case_toml(c));
  MillRunSummary s;
  s.case_source = c.source;
  s.threads = c.settings.threads;
  s.media_mass_kg = c.media_mass_kg();
  s.time_step_s = c.settings.time_step_s;
  s.steps_per_contact = c.steps_per_contact;
  s.speed_rpm = c.mill.speed_rpm;
  s.tip_speed_m_s = c.mill.tip_speed_m_s();
  const Preparation& prep = c.preparation;
  s.soft_stiffness_factor = prep.soft ? prep.stiffness_factor : 1.0;

  std::unique_ptr<Simulation> sim =
      prep.soft ? mill_simulation(c, prep.stiffness_factor, prep.time_step_s, nullptr)
                : mill_simulation(c, 1.0, c.settings.time_step_s, nullptr);
  std::string blew_up;
  auto stage = [&](const std::string& name, double duration_s, auto&& on_step) {
    s.last_stage = name;
    return run_stage(*sim, c.mill, name, duration_s, stop, progress, blew_up, s.stages, on_step);
  };
  const double omega =
      c.setup.groups[static_cast<std::size_t>(c.stirrer_group)].angular_speed_rad_s;
  sim->set_group_speed(c.stirrer_group, 0.0);
  s.last_stage = "fill";
  fill_mill(*sim, c);
  s.particles = sim->particles().size();
  sim->initialize();

  // Settle under gravity with the stirrer at rest, until the mean kinetic energy per particle
  // is below the threshold (after at least the time a particle takes to fall one diameter).
  const double min_settle_s = 0.05;
  const auto n = static_cast<double>(s.particles);
  const double t0 = sim->time_s();
  bool running = stage("settle", c.settle_max_s, [&] {
    if (sim->step_count() % 50 != 0 || sim->time_s() - t0 < min_settle_s) return true;
    s.settled = sim->ledger().kinetic_J() / n < c.settle_kinetic_J;
    return !s.settled;
  });
  s.settle_s = sim->time_s() - t0;

  // The soft preparation's stirring, then the rise to the case's stiffness.
  if (running && prep.soft) {
    sim->set_group_speed(c.stirrer_group, omega);
    running = stage("soft spin-up", prep.stir_s, [] { return true; });
    for (double factor : prep.rise_factors()) {
      if (!running) break;
      sim = mill_simulation(
          c, factor, c.settings.time_step_s * c.setup.contacts.duration_factor(factor), sim.get());
      running = stage(fmt::format("rise to {:.3g} x stiffness", factor),
                      static_cast<double>(prep.rise_steps) * sim->settings().time_step_s,
                      [] { return true; });
    }
    if (running) sim = mill_simulation(c, 1.0, c.settings.time_step_s, sim.get());
  }

  // The spin-up at the case's stiffness: until the power has settled (MSER-5 on the power of
  // intervals a quarter of the power.csv interval), at least min_spin_up_s.
  double sampled_s = 0.0;
  if (running) {
    sim->set_group_speed(c.stirrer_group, omega);
    const double start = sim->time_s();
    const bool fixed = c.min_spin_up_s == c.spin_up_s;
    s.spin_up_end = fixed ? "fixed" : "most";
    PowerSampler detector(*sim, c.stirrer_group, 0.25 * c.power_interval_s);
    std::vector<double> power_W;
    running = stage("spin-up", c.spin_up_s, [&] {
      if (fixed || !detector.on_step(*sim)) return true;
      power_W.push_back(detector.samples().back().power_W);
      if (sim->time_s() - start + 1e-12 < c.min_spin_up_s || !mser_truncation(power_W)) return true;
      s.spin_up_end = "settled power (MSER-5)";
      return false;
    });
    s.spin_up_s = sim->time_s() - start;
  }
  SamplingRecorders recorders(*sim, c);
  if (running) {
    const std::filesystem::path frames = out.staged("frames");
    if (c.frame_interval_s > 0.0) std::filesystem::create_directories(frames);
    Schedule frame_schedule(c.frame_interval_s > 0.0 ? c.frame_interval_s : 1e300);
    int frame = 0;
    const double start = sim->time_s();
    frame_schedule.due(start);
    if (c.frame_interval_s > 0.0)
      write_vtk_frame(frames / fmt::format("frame_{:06d}.vtk", frame++), *sim);
    // Sampling ends at the most, or, with a target, at the first power interval after the
    // least at which the standard error of the mean power is at most the target (and the
    // blocking has at least 32 intervals to work on).
    const bool fixed = c.target_sem_rel == 0.0;
    s.sampling_end = c.min_sampling_s == c.sampling_s ? "fixed" : "most";
    std::size_t checked = 0;
    const std::vector<PowerSample>& samples = recorders.power().samples();
    running = stage("sampling", c.sampling_s, [&] {
      recorders.on_step(*sim);
      if (c.frame_interval_s > 0.0 && frame_schedule.due(sim->time_s()))
        write_vtk_frame(frames / fmt::format("frame_{:06d}.vtk", frame++), *sim);
      if (fixed || samples.size() == checked) return true;
      checked = samples.size();
      if (sim->time_s() - start + 1e-12 < c.min_sampling_s || samples.size() < 32) return true;
      std::vector<double> power_W;
      for (const PowerSample& p : samples) power_W.push_back(p.power_W);
      const SeriesStatistics st = series_statistics(power_W);
      if (!(st.standard_error <= c.target_sem_rel * std::abs(st.mean))) return true;
      s.sampling_end = "target standard error";
      return false;
    });
    s.sampling_wall_time_s = s.stages.back().wall_s;
    sampled_s = sim->time_s() - start;
    recorders.close(*sim);
  }
  s.complete = running;
  if (!running) s.stopped_by = blew_up.empty() ? "signal" : "watchdog: " + blew_up;
  s.sampling_s = sampled_s;
  for (const StageTime& st : s.stages) {
    s.steps += st.steps;
    s.phases += st.phases;
  }
  const std::vector<PowerSample>& samples = recorders.power().samples();
  summarize_sampling(s, recorders.power().window_start(), sim->ledger(), sim->setup(),
                     c.stirrer_group, samples, recorders.spectra());

  write_power_csv(out.staged("power.csv"), samples, sim->setup());
  write_spectra_csv(out.staged("spectra.csv"), recorders.spectra(), sampled_s);
  std::filesystem::create_directories(out.staged("legacy"));
  write_legacy_spectrum(out.staged("legacy") / "spectrum.csv", recorders.spectra());
  LegacyReportHeader legacy{0.0, 1e300, c.mill.speed_rpm, c.class_width_J, c.power_interval_s};
  for (const Species& sp : c.species)
    if (sp.role == SpeciesRole::media) {
      legacy.largest_bead_m = std::max(legacy.largest_bead_m, sp.sizes.largest_m());
      legacy.smallest_bead_m = std::min(legacy.smallest_bead_m, sp.sizes.smallest_m());
    }
  out.write_text("legacy/detailed.txt", legacy_detailed_text(legacy, samples));
  write_recorded(out, *sim, c, recorders, s);
  s.wall_time_s = seconds_since(t_start);
  out.write_text("summary.json", mill_summary_json(s));
  return s;
}

}  // namespace stirdem

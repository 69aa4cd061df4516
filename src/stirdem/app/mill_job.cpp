// SPDX-License-Identifier: MIT
#include "stirdem/app/mill_job.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>

#include "stirdem/analyze/sampling_recorders.hpp"
#include "stirdem/analyze/schedule.hpp"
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

// Steps the simulation for `duration_s`, calling on_step after each step; returns false when
// stopped early (by a signal, or by the watchdog: then `blew_up` says why).
template <class OnStep>
bool run_stage(Simulation& sim, const PinMill& mill, const std::string& stage, double duration_s,
               const std::atomic<bool>& stop, const ProgressCallback& progress,
               std::string& blew_up, OnStep&& on_step) {
  const double dt = sim.settings().time_step_s;
  const auto steps = static_cast<std::uint64_t>(std::ceil(duration_s / dt - 1e-9));
  const auto t0 = Clock::now();
  auto last = t0;
  BalanceWatch balance(sim);
  for (std::uint64_t k = 0; k < steps; ++k) {
    if (stop.load(std::memory_order_relaxed)) return false;
    sim.step();
    if (auto why = watchdog(sim);
        why || (why = outside_chamber(sim, mill)) || (why = balance.check(sim))) {
      blew_up = *why;
      return false;
    }
    if (!on_step()) return true;
    const auto now = Clock::now();
    if (progress && now - last > std::chrono::milliseconds(1000)) {
      const double rate = static_cast<double>(k + 1) / seconds_since(t0);
      progress({stage, static_cast<double>(k + 1) * dt, duration_s, rate,
                static_cast<double>(steps - k - 1) / rate});
      last = now;
    }
  }
  return true;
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

  Simulation sim(c.setup, c.settings);
  std::string blew_up;
  const double omega =
      c.setup.groups[static_cast<std::size_t>(c.stirrer_group)].angular_speed_rad_s;
  sim.set_group_speed(c.stirrer_group, 0.0);
  s.last_stage = "fill";
  fill_mill(sim, c);
  s.particles = sim.particles().size();
  sim.initialize();

  // Settle under gravity with the stirrer at rest, until the mean kinetic energy per particle
  // is below the threshold (after at least the time a particle takes to fall one diameter).
  s.last_stage = "settle";
  const double min_settle_s = 0.05;
  const auto n = static_cast<double>(s.particles);
  const double t0 = sim.time_s();
  bool running = run_stage(sim, c.mill, "settle", c.settle_max_s, stop, progress, blew_up, [&] {
    if (sim.step_count() % 50 != 0 || sim.time_s() - t0 < min_settle_s) return true;
    s.settled = sim.ledger().kinetic_J() / n < c.settle_kinetic_J;
    return !s.settled;
  });
  s.settle_s = sim.time_s() - t0;

  double sampled_s = 0.0;
  if (running) {
    s.last_stage = "spin-up";
    sim.set_group_speed(c.stirrer_group, omega);
    const double start = sim.time_s();
    running = run_stage(sim, c.mill, "spin-up", c.spin_up_s, stop, progress, blew_up,
                        [] { return true; });
    s.spin_up_s = sim.time_s() - start;
  }
  SamplingRecorders recorders(sim, c);
  if (running) {
    s.last_stage = "sampling";
    const std::filesystem::path frames = out.staged("frames");
    if (c.frame_interval_s > 0.0) std::filesystem::create_directories(frames);
    Schedule frame_schedule(c.frame_interval_s > 0.0 ? c.frame_interval_s : 1e300);
    int frame = 0;
    const double start = sim.time_s();
    frame_schedule.due(start);
    if (c.frame_interval_s > 0.0)
      write_vtk_frame(frames / fmt::format("frame_{:06d}.vtk", frame++), sim);
    const auto t_sampling = Clock::now();
    running = run_stage(sim, c.mill, "sampling", c.sampling_s, stop, progress, blew_up, [&] {
      recorders.on_step(sim);
      if (c.frame_interval_s > 0.0 && frame_schedule.due(sim.time_s()))
        write_vtk_frame(frames / fmt::format("frame_{:06d}.vtk", frame++), sim);
      return true;
    });
    s.sampling_wall_time_s = seconds_since(t_sampling);
    sampled_s = sim.time_s() - start;
    recorders.close(sim);
  }
  s.complete = running;
  if (!running) s.stopped_by = blew_up.empty() ? "signal" : "watchdog: " + blew_up;
  s.sampling_s = sampled_s;
  s.steps = sim.step_count();
  s.phases = sim.phase_times();
  const std::vector<PowerSample>& samples = recorders.power().samples();
  summarize_sampling(s, recorders.power().window_start(), sim.ledger(), sim.setup(),
                     c.stirrer_group, samples, recorders.spectra());

  write_power_csv(out.staged("power.csv"), samples, sim.setup());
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
  write_recorded(out, sim, c, recorders, s);
  s.wall_time_s = seconds_since(t_start);
  out.write_text("summary.json", mill_summary_json(s));
  return s;
}

}  // namespace stirdem

// SPDX-License-Identifier: MIT
#include "stirdem/sim/mill_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>

#include "stirdem/analyze/recorders.hpp"
#include "stirdem/analyze/spectra.hpp"
#include "stirdem/output/csv_writer.hpp"
#include "stirdem/output/vtk_frames.hpp"

namespace stirdem {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Steps the simulation for `duration_s`, calling on_step after each step; returns false when
// stopped early.
template <class OnStep>
bool run_stage(Simulation& sim, const std::string& stage, double duration_s,
               const std::atomic<bool>& stop, const ProgressCallback& progress, OnStep&& on_step) {
  const double dt = sim.settings().time_step_s;
  const auto steps = static_cast<std::uint64_t>(std::ceil(duration_s / dt - 1e-9));
  const auto t0 = Clock::now();
  auto last = t0;
  for (std::uint64_t k = 0; k < steps; ++k) {
    if (stop.load(std::memory_order_relaxed)) return false;
    sim.step();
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

}  // namespace

double MillRunSummary::particle_steps_per_second() const {
  const double sampling_steps = sampling_s / time_step_s;
  return sampling_wall_time_s > 0.0
             ? static_cast<double>(particles) * sampling_steps / sampling_wall_time_s
             : 0.0;
}

SamplingRecorders::SamplingRecorders(const Simulation& sim, const MillCase& c)
    : power_(sim, c.stirrer_group, c.power_interval_s),
      spectra_({c.spectrum_classes == SpectrumClasses::log, c.classes_per_decade, c.class_width_J},
               c.species, c.class_width_J) {}

void SamplingRecorders::on_step(const Simulation& sim) {
  power_.on_step(sim);
  for (const ContactEvent& e : sim.step_events()) spectra_.add(e);
}

void SamplingRecorders::close(Simulation& sim) {
  sim.close_open_contacts();
  for (const ContactEvent& e : sim.step_events()) spectra_.add(e);
}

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
  bool running = run_stage(sim, "settle", c.settle_max_s, stop, progress, [&] {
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
    running = run_stage(sim, "spin-up", c.spin_up_s, stop, progress, [] { return true; });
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
    running = run_stage(sim, "sampling", c.sampling_s, stop, progress, [&] {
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
  if (!running) s.stopped_by = "signal";
  const std::vector<PowerSample>& samples = recorders.power().samples();
  const EnergyLedger& window_start = recorders.power().window_start();
  const SpectrumAnalyzer& spectra = recorders.spectra();
  s.sampling_s = sampled_s;
  s.steps = sim.step_count();
  s.phases = sim.phase_times();

  // Over the sampling window.
  const EnergyLedger& end = sim.ledger();
  const auto g = static_cast<std::size_t>(c.stirrer_group);
  if (sampled_s > 0.0) {
    s.stirrer_work_J = end.group_work_J[g] - window_start.group_work_J[g];
    s.normal_damping_W = (end.normal_damping_J - window_start.normal_damping_J) / sampled_s;
    s.tangential_damping_W =
        (end.tangential_damping_J - window_start.tangential_damping_J) / sampled_s;
    s.sliding_W = (end.sliding_J - window_start.sliding_J) / sampled_s;
    s.rolling_W = (end.rolling_J - window_start.rolling_J) / sampled_s;
    s.energy_balance_error_J = balance_residual_J(window_start, end);
    const double scale =
        std::max(std::abs(s.stirrer_work_J), end.dissipated_J() - window_start.dissipated_J());
    s.energy_balance_error_rel = scale > 0.0 ? s.energy_balance_error_J / scale : 0.0;
    for (int k = 0; k < 3; ++k)
      s.events_per_s[k] =
          static_cast<double>(spectra.events(static_cast<ContactKind>(k))) / sampled_s;
  }
  std::vector<double> power;
  double torque = 0.0;
  for (const PowerSample& p : samples) {
    power.push_back(p.power_W);
    torque += p.torque_N_m;
  }
  s.power = series_statistics(power);
  s.torque_mean_N_m = samples.empty() ? 0.0 : torque / static_cast<double>(samples.size());

  {
    CsvWriter csv(out.staged("power.csv"), {"time_s", "torque_N_m", "power_W", "dissipation_W",
                                            "normal_damping_W", "tangential_damping_W", "sliding_W",
                                            "rolling_W", "kinetic_J", "balance_error_W"});
    for (const PowerSample& p : samples) {
      csv.add(p.time_s)
          .add(p.torque_N_m)
          .add(p.power_W)
          .add(p.dissipation_W())
          .add(p.normal_damping_W);
      csv.add(p.tangential_damping_W).add(p.sliding_W).add(p.rolling_W).add(p.kinetic_J);
      csv.add(p.balance_error_W);
      csv.end_row();
    }
  }
  spectra.write_csv(out.staged("spectra.csv"), sampled_s);
  std::filesystem::create_directories(out.staged("legacy"));
  spectra.write_legacy_csv(out.staged("legacy") / "spectrum.csv");
  {
    // The seed program's detailed report (legacy_output_detailed_excerpt.txt).
    double d_max = 0.0, d_min = 1e300;
    for (std::size_t k = 0; k < c.species.size(); ++k)
      if (c.species[k].role == SpeciesRole::media) {
        d_max = std::max(d_max, c.species[k].sizes.largest_m());
        d_min = std::min(d_min, c.species[k].sizes.smallest_m());
      }
    std::string text = fmt::format("Report for size,{:.5f},{:.5f},Speed,{:.11e},Speed,0\n", d_max,
                                   d_min, c.mill.speed_rpm);
    text += fmt::format("Delta Energy =,{:.11e}\n", c.class_width_J);
    text += "Time (s) ,Power (W) ,Totlss (W) ,Damplss (W) ,Frclss (W) ,Normlss (W) ,Tanglss (W)\n";
    const double first = samples.empty() ? 0.0 : samples.front().time_s - c.power_interval_s;
    for (const PowerSample& p : samples)
      text += fmt::format("{:.11e},{:.11e},{:.11e},{:.11e},{:.11e},{:.11e},{:.11e}\n",
                          p.time_s - first, p.power_W, p.dissipation_W(),
                          p.normal_damping_W + p.tangential_damping_W, p.sliding_W + p.rolling_W,
                          p.normal_damping_W, p.tangential_damping_W + p.sliding_W);
    out.write_text("legacy/detailed.txt", text);
  }
  s.wall_time_s = seconds_since(t_start);
  out.write_text("summary.json", mill_summary_json(s));
  return s;
}

std::string mill_summary_json(const MillRunSummary& s) {
  using nlohmann::json;
  const double power = s.power.mean;
  auto pct = [&](double w) { return power != 0.0 ? 100.0 * w / power : 0.0; };
  const double total = s.phases.total();
  auto share = [&](double t) { return total > 0.0 ? t / total : 0.0; };
  const json j = {
      {"case", s.case_source},
      {"complete", s.complete},
      {"stopped_by", s.stopped_by},
      {"last_stage", s.last_stage},
      {"particles", s.particles},
      {"threads", s.threads},
      {"media_mass_kg", s.media_mass_kg},
      {"speed_rpm", s.speed_rpm},
      {"tip_speed_m_s", s.tip_speed_m_s},
      {"time_step_s", s.time_step_s},
      {"steps_per_contact", s.steps_per_contact},
      {"steps", s.steps},
      {"settled", s.settled},
      {"settle_s", s.settle_s},
      {"spin_up_s", s.spin_up_s},
      {"sampling_s", s.sampling_s},
      {"power_mean_W", s.power.mean},
      {"power_std_W", s.power.standard_deviation},
      {"power_sem_W", s.power.standard_error},
      {"power_max_W", s.power.max},
      {"torque_mean_N_m", s.torque_mean_N_m},
      {"specific_power_W_kg", s.media_mass_kg > 0.0 ? power / s.media_mass_kg : 0.0},
      {"dissipation_W",
       {{"total", s.dissipation_W()},
        {"normal_damping", s.normal_damping_W},
        {"tangential_damping", s.tangential_damping_W},
        {"sliding", s.sliding_W},
        {"rolling", s.rolling_W}}},
      {"dissipation_pct_of_power",
       {{"total", pct(s.dissipation_W())},
        {"normal_damping", pct(s.normal_damping_W)},
        {"tangential_damping", pct(s.tangential_damping_W)},
        {"sliding", pct(s.sliding_W)},
        {"rolling", pct(s.rolling_W)}}},
      {"normal_share_of_dissipation",
       s.dissipation_W() > 0.0 ? s.normal_damping_W / s.dissipation_W() : 0.0},
      {"shear_share_of_dissipation",
       s.dissipation_W() > 0.0 ? (s.tangential_damping_W + s.sliding_W) / s.dissipation_W() : 0.0},
      {"events_per_s",
       {{"bead_bead", s.events_per_s[0]},
        {"bead_wall", s.events_per_s[1]},
        {"bead_stirrer", s.events_per_s[2]}}},
      {"stirrer_work_J", s.stirrer_work_J},
      {"energy_balance_error_J", s.energy_balance_error_J},
      {"energy_balance_error_rel", s.energy_balance_error_rel},
      {"wall_time_s", s.wall_time_s},
      {"sampling_wall_time_s", s.sampling_wall_time_s},
      {"particle_steps_per_second", s.particle_steps_per_second()},
      {"phase_share",
       {{"neighbor", share(s.phases.neighbor_s)},
        {"bead_bead_contacts", share(s.phases.pair_contacts_s)},
        {"bead_wall_contacts", share(s.phases.wall_contacts_s)},
        {"integration", share(s.phases.integration_s)}}},
  };
  return j.dump(2) + "\n";
}

}  // namespace stirdem

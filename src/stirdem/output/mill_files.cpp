// SPDX-License-Identifier: MIT
#include "stirdem/output/mill_files.hpp"

#include "stirdem/core/constants.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "stirdem/output/csv_writer.hpp"
#include "stirdem/output/figures.hpp"
#include "stirdem/output/summary_json.hpp"

namespace stirdem {

namespace {
// A number as the seed's mill program printed it: 11 decimals and a three-digit exponent
// ("4.04000000000e+002", C's %.11e on the platform it ran on).
std::string legacy_number(double v) {
  std::string text = fmt::format("{:.11e}", v);
  const std::size_t e = text.find('e');
  const std::size_t digits = text.size() - (e + 2);
  if (digits < 3) text.insert(e + 2, 3 - digits, '0');
  return text;
}
}  // namespace

void write_power_csv(const std::filesystem::path& path, const std::vector<PowerSample>& samples,
                     const SceneSetup& setup) {
  std::vector<std::string> header{"time_s", "torque_N_m", "power_W", "dissipation_W"};
  for (const ChannelInfo& c : kChannels) header.push_back(std::string(c.name) + "_W");
  for (const char* h : {"kinetic_J", "kinetic_change_W", "potential_change_W", "elastic_change_W",
                        "balance_error_W"})
    header.emplace_back(h);
  for (const Shape& s : setup.shapes) {
    header.push_back(s.name + "_power_W");
    header.push_back(s.name + "_dissipation_W");
  }
  CsvWriter csv(path, header);
  for (const PowerSample& p : samples) {
    csv.add(p.time_s).add(p.torque_N_m).add(p.power_W).add(p.dissipation_W());
    for (double w : p.channel_W.J) csv.add(w);
    csv.add(p.kinetic_J).add(p.kinetic_change_W).add(p.potential_change_W);
    csv.add(p.elastic_change_W).add(p.balance_error_W);
    for (std::size_t k = 0; k < p.surface_power_W.size(); ++k)
      csv.add(p.surface_power_W[k]).add(p.surface_dissipation_W[k]);
    csv.end_row();
  }
}

void write_spectra_csv(const std::filesystem::path& path, const SpectrumAnalyzer& spectra,
                       double window_s) {
  CsvWriter csv(path, {"measure", "contact_kind", "species", "size_class", "class_lower_J",
                       "class_upper_J", "events", "dissipated_J", "events_per_s", "dissipation_W"});
  const std::vector<Species>& species = spectra.species();
  const EnergyClasses& classes = spectra.classes();
  spectra.for_each_row([&](const SpectrumAnalyzer::Key& key, const SpectrumAnalyzer::Row& row) {
    const std::string species_name =
        key.species < 0 ? "all" : species[static_cast<std::size_t>(key.species)].name;
    const std::string size = key.species < 0
                                 ? "all"
                                 : species[static_cast<std::size_t>(key.species)].sizes.class_name(
                                       static_cast<std::size_t>(key.size_class));
    row.for_each([&](int k, const SpectrumAnalyzer::Bin& bin) {
      csv.add(measure_name(key.measure)).add(std::string(name_of(key.kind)));
      csv.add(species_name).add(size);
      csv.add(classes.lower_J(k)).add(classes.upper_J(k));
      csv.add(static_cast<long long>(bin.events)).add(bin.energy_J);
      csv.add(window_s > 0.0 ? static_cast<double>(bin.events) / window_s : 0.0);
      csv.add(window_s > 0.0 ? bin.energy_J / window_s : 0.0);
      csv.end_row();
    });
  });
}

void write_legacy_spectrum(const std::filesystem::path& path, const SpectrumAnalyzer& spectra) {
  const std::map<int, std::uint64_t>& counts = spectra.legacy_counts();
  const int last = counts.empty() ? 0 : std::max(0, counts.rbegin()->first);
  std::ofstream out(path, std::ios::binary);
  out << "joules ,Events\n";
  for (int k = 0; k <= last; ++k) {
    const auto it = counts.find(k);
    const double upper_J = spectra.legacy_classes().upper_J(k);
    out << (upper_J == 0.0 ? "0" : legacy_number(upper_J)) << ','
        << (it != counts.end() ? it->second : 0) << '\n';
  }
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

std::string legacy_detailed_text(const LegacyReportHeader& h,
                                 const std::vector<PowerSample>& samples) {
  const auto w = [](const PowerSample& p, Channel c) { return p.channel_W[c]; };
  std::string text = fmt::format("Report for size,{:.5f},{:.5f},Speed,{},Speed,0\n",
                                 h.largest_bead_m, h.smallest_bead_m, legacy_number(h.speed_rpm));
  text += fmt::format("Delta Energy =,{}\n", legacy_number(h.class_width_J));
  // (The seed's header, digit 1 in "Damp1ss" and "Frc1ss" included: spreadsheets look it up.)
  text += "Time (s) ,Power (W) ,Totlss (W) ,Damp1ss (W) ,Frc1ss (W) ,Normlss (W) ,Tanglss (W)\n";
  const double first = samples.empty() ? 0.0 : samples.front().time_s - h.power_interval_s;
  for (const PowerSample& p : samples) {
    const double row[] = {p.time_s - first,
                          p.power_W,
                          p.dissipation_W(),
                          w(p, Channel::normal_damping) + w(p, Channel::tangential_damping),
                          w(p, Channel::sliding) + w(p, Channel::rolling),
                          w(p, Channel::normal_damping),
                          w(p, Channel::tangential_damping) + w(p, Channel::sliding)};
    for (std::size_t k = 0; k < std::size(row); ++k)
      text += legacy_number(row[k]) + (k + 1 < std::size(row) ? "," : "\n");
  }
  return text;
}

namespace {
// The bead classes' drivers per bead and the wear-prone zones (the top 5 % of surface cells by
// shear power density).
nlohmann::json wear_json(const MillRunSummary& s) {
  using nlohmann::json;
  json classes = json::array();
  for (const BeadClass& c : s.bead_classes) {
    const WearRates w = c.beads > 0 ? c.total / static_cast<double>(c.beads) : WearRates{};
    classes.push_back({{"class", c.name},
                       {"beads", c.beads},
                       {"mass_kg", c.mass_kg},
                       {"shear_W_per_bead", w.shear_W},
                       {"normal_W_per_bead", w.normal_W},
                       {"archard_W_per_bead", w.archard_W},
                       {"impact_shear_W_per_bead", w.impact_shear_W},
                       {"impacts_1_s_per_bead", w.impacts_1_s},
                       {"shear_W", c.total.shear_W},
                       {"normal_W", c.total.normal_W}});
  }
  json zones = json::array();
  for (const WearZone& z : s.wear_zones)
    zones.push_back({{"surface", z.surface},
                     {"part", z.part},
                     {"u_lo", z.u_lo},
                     {"u_hi", z.u_hi},
                     {"v_lo_deg", z.v_lo_rad * 180.0 / pi},
                     {"v_hi_deg", z.v_hi_rad * 180.0 / pi},
                     {"shear_W_m2", z.shear_W_m2},
                     {"shear_W", z.shear_W}});
  return {{"classes", classes}, {"wear_prone_zones", zones}};
}
}  // namespace

std::string mill_summary_json(const MillRunSummary& s) {
  using nlohmann::json;
  const double power = s.power.mean;
  const double d = s.dissipation_W();
  const double window_s = s.sampling_s > 0.0 ? s.sampling_s : 1.0;
  json pct = {{"total", power != 0.0 ? 100.0 * d / power : 0.0}};
  for (const ChannelInfo& c : kChannels)
    if (c.role == ChannelRole::loss)
      pct[std::string(c.name)] = power != 0.0 ? 100.0 * s.channel_W[c.channel] / power : 0.0;
  const BalanceTerms& b = s.balance_J;
  const json balance = {
      {"power", s.rate_W(b.work_in_J)},  // the stirrer's and the slurry flow's work
      {"dissipation", s.rate_W(b.dissipated_J)},
      {"kinetic_change", s.rate_W(b.kinetic_change_J)},
      {"potential_change", s.rate_W(b.potential_change_J)},
      {"elastic_change", s.rate_W(b.elastic_change_J)},
      {"model_work", s.rate_W(b.model_work_J)},
      {"residual", s.rate_W(b.residual_J)},
  };
  json j = {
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
      {"started_from", s.started_from},
      {"soft_stiffness_factor", s.soft_stiffness_factor},
      {"spin_up_s", s.spin_up_s},
      {"spin_up_ended_by", s.spin_up_end},
      {"sampling_s", s.sampling_s},
      {"sampling_ended_by", s.sampling_end},
      {"sampling_window_in_spin_up_s", s.window_in_spin_up_s},
      {"power_mean_W", s.power.mean},
      {"power_std_W", s.power.standard_deviation},
      {"power_sem_W", s.power.standard_error},
      {"power_max_W", s.power.max},
      {"torque_mean_N_m", s.torque_mean_N_m},
      {"specific_power_W_kg", s.media_mass_kg > 0.0 ? power / s.media_mass_kg : 0.0},
      {"dissipation_W", losses_json(s.channel_W, 1.0)},
      {"dissipation_pct_of_power", pct},
      {"normal_share_of_dissipation", d > 0.0 ? s.channel_W.sum(LossMode::normal) / d : 0.0},
      {"normal_share_sem", s.normal_share_sem},
      {"shear_share_of_dissipation", d > 0.0 ? s.channel_W.sum(LossMode::shear) / d : 0.0},
      {"shear_share_sem", s.shear_share_sem},
      {"fluid_share_of_dissipation", d > 0.0 ? s.fluid_dissipation_W() / d : 0.0},
      {"stiffness_work_W", s.channel_W[Channel::stiffness_work]},
      {"energy_balance_W", balance},
      {"dissipation_by_kind_W", kinds_json(s.kind_channel_W, 1.0)},
      {"surfaces", surfaces_json(s.surfaces, window_s, "W")},
      {"events_per_s", by_kind_json(s.events_per_s)},
      {"stirrer_work_J", s.stirrer_work_J},
      {"energy_balance_error_J", b.residual_J},
      {"energy_balance_error_rel", s.energy_balance_error_rel},
      {"wall_time_s", s.wall_time_s},
      {"sampling_wall_time_s", s.sampling_wall_time_s},
      {"particle_steps_per_second", s.particle_steps_per_second()},
      {"phase_share", phase_share_json(s.phases)},
  };
  json stages = json::array();
  for (const StageTime& st : s.stages)
    stages.push_back({{"name", st.name},
                      {"simulated_s", st.simulated_s},
                      {"wall_s", st.wall_s},
                      {"steps", st.steps},
                      {"time_step_s", st.time_step_s}});
  j["stages"] = stages;
  if (s.wear_recorded) j["wear"] = wear_json(s);
  if (s.wet)
    j["slurry"] = {
        {"fluid_work_W", s.channel_W[Channel::fluid_work]},
        {"fluid_dissipation_W", s.fluid_dissipation_W()},
        {"power_with_flow_mean_W", s.power_with_flow.mean},
        {"power_with_flow_sem_W", s.power_with_flow.standard_error},
    };
  if (s.solved_flow) {
    // The shaft's power, as the lab's torque sensor sees it: the beads' contacts' and the
    // stirrer's work on the fluid; the parts beside it.
    j["power_mean_W"] = s.power_with_flow.mean;
    j["power_sem_W"] = s.power_with_flow.standard_error;
    json swirl = json::array();
    for (std::size_t k = 0; k < s.swirl.size(); ++k)
      swirl.push_back({{"r_m", s.swirl_radius_m[k]}, {"u_theta_over_omega_r", s.swirl[k]}});
    j["slurry"]["solved"] = {
        {"power_on_beads_mean_W", s.power.mean},
        {"power_on_beads_sem_W", s.power.standard_error},
        {"power_on_fluid_W", s.channel_W[Channel::fluid_stirring]},
        {"fluid_viscous_W", s.channel_W[Channel::fluid_viscous]},
        {"fluid_share_of_dissipation", d > 0.0 ? s.channel_W[Channel::fluid_viscous] / d : 0.0},
        {"exchange_mismatch_W", s.channel_W[Channel::fluid_work]},
        {"swirl", swirl},
    };
  }
  if (!s.figures_error.empty()) j["figures_error"] = s.figures_error;
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

void draw_run_figures(const std::filesystem::path& dir, const std::vector<PowerSample>& samples,
                      const SeriesStatistics& power, const SpectrumAnalyzer& spectra,
                      double window_s) {
  if (samples.empty()) return;
  std::vector<double> t, p, torque;
  for (const PowerSample& s : samples) {
    t.push_back(s.time_s);
    p.push_back(s.power_W);
    torque.push_back(s.torque_N_m);
  }
  const std::vector<double> ends{t.front(), t.back()};
  const Figure power_figure{
      fmt::format("stirrer power: {:.4g} +- {:.2g} W (mean +- standard error)", power.mean,
                  power.standard_error),
      {{"time (s)",
        "power (W)",
        false,
        {{"power per interval", t, p, "line"},
         {"mean", ends, {power.mean, power.mean}, "line"},
         {"mean + standard error",
          ends,
          {power.mean + power.standard_error, power.mean + power.standard_error},
          "line"},
         {"mean - standard error",
          ends,
          {power.mean - power.standard_error, power.mean - power.standard_error},
          "line"}}},
       {"time (s)", "torque (N m)", false, {{"", t, torque, "line"}}}}};

  // The spectra summed over the contact kinds, at each class's geometric centre.
  FigurePanel events{"energy per event (J)", "events per second", true, {}};
  FigurePanel energy{"energy per event (J)", "dissipation (W)", true, {}};
  events.log_y = energy.log_y = true;
  const EnergyClasses& classes = spectra.classes();
  for (SpectrumMeasure m :
       {SpectrumMeasure::normal, SpectrumMeasure::tangential, SpectrumMeasure::total}) {
    std::map<int, SpectrumAnalyzer::Bin> sum;
    spectra.for_each_row([&](const SpectrumAnalyzer::Key& key, const SpectrumAnalyzer::Row& row) {
      if (key.measure != m || key.species >= 0) return;
      row.for_each([&](int k, const SpectrumAnalyzer::Bin& bin) {
        sum[k].events += bin.events;
        sum[k].energy_J += bin.energy_J;
      });
    });
    const std::string name = m == SpectrumMeasure::normal       ? "normal"
                             : m == SpectrumMeasure::tangential ? "shear"
                                                                : "total";
    FigureSeries e{name, {}, {}, "line_points"}, w{name, {}, {}, "line_points"};
    for (const auto& [k, bin] : sum) {
      const double lo = classes.lower_J(k), hi = classes.upper_J(k);
      if (!(lo > 0.0) || bin.events == 0 || !(window_s > 0.0)) continue;  // (log axes)
      const double centre = std::sqrt(lo * hi);
      e.x.push_back(centre);
      e.y.push_back(static_cast<double>(bin.events) / window_s);
      if (bin.energy_J > 0.0) {
        w.x.push_back(centre);
        w.y.push_back(bin.energy_J / window_s);
      }
    }
    events.series.push_back(std::move(e));
    energy.series.push_back(std::move(w));
  }
  const Figure spectra_figure{"collision energy spectra (all contact kinds)", {events, energy}};

  FigurePanel ledger{"time (s)", "power (W)", false, {{"stirrer", t, p, "line"}}};
  std::vector<double> stored;
  for (const PowerSample& s : samples)
    stored.push_back(s.kinetic_change_W + s.potential_change_W + s.elastic_change_W);
  // Every loss, and the slurry flow's work (a second input); the slurry's channels only where
  // the run has them.
  bool wet = false;
  for (const ChannelInfo& c : kChannels) {
    if (c.role == ChannelRole::model_work) continue;
    FigureSeries series{
        c.role == ChannelRole::work_in ? "the slurry flow's work" : std::string(c.name),
        t,
        {},
        "line"};
    bool any = false;
    for (const PowerSample& s : samples) {
      series.y.push_back(s.channel_W[c.channel]);
      any = any || s.channel_W[c.channel] != 0.0;
    }
    if (c.mode == LossMode::fluid || c.role == ChannelRole::work_in) {
      if (!any) continue;
      wet = true;
    }
    ledger.series.push_back(std::move(series));
  }
  ledger.series.push_back({"change of stored energy", t, stored, "line"});
  const Figure ledger_figure{wet ? "where the stirrer's and the slurry flow's power goes"
                                 : "where the stirrer's power goes",
                             {ledger}};
  draw_figures({{power_figure, dir / "power"},
                {spectra_figure, dir / "spectra"},
                {ledger_figure, dir / "ledger"}});
}

}  // namespace stirdem

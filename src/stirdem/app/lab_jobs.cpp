// SPDX-License-Identifier: MIT
#include "stirdem/app/lab_jobs.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "stirdem/app/sweep.hpp"
#include "stirdem/core/error.hpp"
#include "stirdem/core/text_file.hpp"
#include "stirdem/lab/table.hpp"
#include "stirdem/lab/wear.hpp"
#include "stirdem/output/csv_writer.hpp"
#include "stirdem/output/figures.hpp"
#include "stirdem/output/run_directory.hpp"
#include "stirdem/particles/stress_energy.hpp"

namespace stirdem {

namespace {

std::filesystem::path out_path(const LabJobOptions& o, const std::string& kind) {
  if (!o.out_dir.empty()) return o.out_dir;
  return std::filesystem::path("runs") / "lab" /
         (kind + "_" + std::filesystem::path(o.file).stem().string());
}

JobReport finish(RunDirectory& dir, std::string json, std::string table) {
  dir.write_text("summary.json", json);
  dir.commit();
  return {std::move(json), std::move(table), dir.final_path()};
}

}  // namespace

JobReport lab_log_job(const LabJobOptions& o, const lab::MillLogOptions& opt) {
  const lab::MillLogAnalysis a = lab::analyse_mill_log(lab::read_table(o.file), opt);
  RunDirectory dir(out_path(o, "log"), o.overwrite, {o.file});
  {
    CsvWriter csv(dir.staged("log.csv"), {"time_s", "torque_Nm", "speed_rpm", "power_W",
                                          "logged_power_W", "energy_Wh", "specific_energy_kWh_t"});
    for (std::size_t k = 0; k < a.time_s.size(); ++k) {
      csv.add(a.time_s[k]).add(a.torque_Nm[k]).add(a.speed_rpm[k]).add(a.power_W[k]);
      if (a.logged_power_W[k])
        csv.add(*a.logged_power_W[k]);
      else
        csv.add(std::string());
      csv.add(a.energy_Wh[k]).add(a.specific_energy_kWh_t[k]);
      csv.end_row();
    }
  }
  if (o.figures) {
    Figure f{"Mill log " + std::filesystem::path(o.file).filename().string(), {}};
    f.panels.push_back(
        {"time (s)", "power (W)", false, {{"P = 2 pi T N / 60", a.time_s, a.power_W, "line"}}});
    f.panels.push_back({"time (s)", "torque (N m)", false, {{"", a.time_s, a.torque_Nm, "line"}}});
    f.panels.push_back({"time (s)",
                        "specific energy (kWh/t)",
                        false,
                        {{"", a.time_s, a.specific_energy_kWh_t, "line"}}});
    draw_figure(f, dir.staged("log"));
  }
  std::string table = fmt::format("{}: {} rows over {:.1f} s, solids {:g} kg\n", a.file,
                                  a.time_s.size(), a.duration_s, a.mass_kg);
  table += fmt::format(
      "power P = 2 pi T N / 60 against the logged power: mean |difference| {:.4g} W ({:.3g} %), "
      "max {:.4g} W\n",
      a.power_mean_abs_deviation_W, 100 * a.power_mean_rel_deviation, a.power_max_abs_deviation_W);
  table +=
      fmt::format("energy {:.6g} Wh, specific energy {:.6g} kWh/t (trapezoid rule, T0 = {:g} N m)",
                  a.energy_Wh.back(), a.specific_energy_kWh_t.back(), opt.no_load_torque_Nm);
  if (a.logged_energy_Wh)
    table += fmt::format(
        "; logged {:.6g} Wh, {:.6g} kWh/t (the log sums P dt row by row, {:+.3g} % from the "
        "trapezoid)",
        *a.logged_energy_Wh, a.logged_specific_energy_kWh_t.value_or(std::nan("")),
        100 * (*a.logged_energy_Wh / a.energy_Wh.back() - 1));
  table += "\n";
  for (const auto& [target, when] : a.target_times_s)
    table += when ? fmt::format("{:g} kWh/t reached at {:.1f} s\n", target, *when)
                  : fmt::format("{:g} kWh/t not reached\n", target);
  for (const auto& [name, r] :
       {std::pair{"whole run", a.whole}, std::pair{"steady part", a.steady}})
    table += fmt::format(
        "{} (from {:.1f} s): power {:.4g} W mean, {:.4g} W max; torque {:.4g} N m mean, {:.4g} "
        "max; speed {:.4g} rpm mean, {:.4g} max\n",
        name, r.from_s, r.power_mean_W, r.power_max_W, r.torque_mean_Nm, r.torque_max_Nm,
        r.speed_mean_rpm, r.speed_max_rpm);
  return finish(dir, lab::mill_log_json(a), table);
}

JobReport lab_sieve_job(const LabJobOptions& o, lab::Interpolation mode) {
  const std::string interp_name = mode == lab::Interpolation::log ? "log" : "linear";
  std::vector<lab::SieveResult> results;
  for (const lab::SieveTest& t : lab::read_sieve_tests(lab::read_table(o.file)))
    results.push_back(lab::analyse_sieve_test(t, mode));
  RunDirectory dir(out_path(o, "sieve"), o.overwrite, {o.file});
  {
    CsvWriter csv(dir.staged("sieve.csv"), {"test", "feed", "energy_kWh_t", "size_um", "retained_g",
                                            "retained_pct", "passing_pct"});
    for (const lab::SieveResult& r : results)
      for (std::size_t k = 0; k < r.test.sizes_um.size(); ++k) {
        csv.add(r.test.label).add(r.test.feed);
        if (r.test.energy_kWh_t)
          csv.add(*r.test.energy_kWh_t);
        else
          csv.add(std::string());
        csv.add(r.test.sizes_um[k])
            .add(r.test.retained_g[k])
            .add(r.retained_pct[k])
            .add(r.passing_pct[k]);
        csv.end_row();
      }
  }
  if (o.figures) {
    Figure passing{"Cumulative passing", {{"size (um)", "passing (%)", true, {}}}};
    for (const lab::SieveResult& r : results)
      passing.panels[0].series.push_back(
          {"test " + r.test.label, r.test.sizes_um, r.passing_pct, "line_points"});
    draw_figure(passing, dir.staged("passing"));
    std::map<std::string, std::vector<const lab::SieveResult*>> by_feed;
    for (const lab::SieveResult& r : results)
      if (r.test.energy_kWh_t) by_feed[r.test.feed].push_back(&r);
    if (!by_feed.empty()) {
      Figure fineness{"Product fineness against specific energy",
                      {{"specific energy (kWh/t)", "D50 (um)", false, {}},
                       {"specific energy (kWh/t)", "D80 (um)", false, {}}}};
      for (const auto& [feed, rs] : by_feed) {
        FigureSeries d50{feed, {}, {}, "line_points"}, d80{feed, {}, {}, "line_points"};
        for (const lab::SieveResult* r : rs) {
          if (r->d50_um) {
            d50.x.push_back(*r->test.energy_kWh_t);
            d50.y.push_back(*r->d50_um);
          }
          if (r->d80_um) {
            d80.x.push_back(*r->test.energy_kWh_t);
            d80.y.push_back(*r->d80_um);
          }
        }
        fineness.panels[0].series.push_back(d50);
        fineness.panels[1].series.push_back(d80);
      }
      draw_figure(fineness, dir.staged("fineness"));
    }
  }
  auto um = [](const std::optional<double>& v) {
    return v ? fmt::format("{:.1f}", *v) : std::string("below finest sieve");
  };
  std::string table =
      fmt::format("{}: {} tests, {} interpolation\n", o.file, results.size(), interp_name);
  table +=
      fmt::format("{:<6} {:<24} {:>8} {:>10} {:>10} {:>10}  {:>22}  {:>22}\n", "test", "feed",
                  "kWh/t", "D10 um", "D50 um", "D80 um", "Rosin-Rammler x', n, R2", "GGS k, m, R2");
  for (const lab::SieveResult& r : results)
    table += fmt::format(
        "{:<6} {:<24} {:>8} {:>10} {:>10} {:>10}  {:>8.1f} {:>5.2f} {:>6.3f}  {:>8.1f} {:>5.2f} "
        "{:>6.3f}\n",
        r.test.label, r.test.feed,
        r.test.energy_kWh_t ? fmt::format("{:g}", *r.test.energy_kWh_t) : "", um(r.d10_um),
        um(r.d50_um), um(r.d80_um), r.rr_size_um, r.rr_exponent, r.rr_r_squared, r.ggs_size_um,
        r.ggs_exponent, r.ggs_r_squared);
  return finish(dir, lab::sieve_json(results, mode), table);
}

JobReport lab_wear_job(const LabJobOptions& o, std::optional<double> solids_kg) {
  const lab::WearAnalysis a =
      lab::analyse_wear(lab::read_wear_runs(lab::read_table(o.file)), solids_kg);
  RunDirectory dir(out_path(o, "wear"), o.overwrite, {o.file});
  {
    CsvWriter csv(dir.staged("wear.csv"), {"run", "duration_h", "specific_energy_kWh_t",
                                           "size_class", "before_g", "after_g", "change_g"});
    for (const lab::WearRun& w : a.runs)
      for (const lab::WearClass& c : w.classes) {
        csv.add(w.run).add(w.duration_h);
        if (w.specific_energy_kWh_t)
          csv.add(*w.specific_energy_kWh_t);
        else
          csv.add(std::string());
        csv.add(c.size_class).add(c.before_g).add(c.after_g).add(c.change_g());
        csv.end_row();
      }
  }
  if (o.figures) {
    FigureSeries by_time{"runs", {}, {}, "points"}, by_energy{"runs", {}, {}, "points"};
    for (const lab::WearRun& w : a.runs) {
      by_time.x.push_back(w.duration_h);
      by_time.y.push_back(w.loss_g());
      if (w.specific_energy_kWh_t) {
        by_energy.x.push_back(*w.specific_energy_kWh_t);
        by_energy.y.push_back(w.loss_g());
      }
    }
    Figure f{"Media wear", {{"duration (h)", "mass loss (g)", false, {by_time}}}};
    if (!by_energy.x.empty())
      f.panels.push_back({"specific energy (kWh/t)", "mass loss (g)", false, {by_energy}});
    draw_figure(f, dir.staged("wear"));
  }
  std::string table = fmt::format("{}: {} runs\n", o.file, a.runs.size());
  for (const lab::WearRun& w : a.runs) {
    table += fmt::format(
        "run {}: {:g} h, loss {:.4g} g of {:.6g} g = {:.3f} % ({:.4g} g/h, {:.4f} %/h)\n", w.run,
        w.duration_h, w.loss_g(), w.before_g(), 100 * w.loss_fraction(), w.loss_g() / w.duration_h,
        100 * w.loss_fraction() / w.duration_h);
    for (const lab::WearClass& c : w.classes)
      table += fmt::format("  {:<10} {:>10.4g} g -> {:>10.4g} g ({:+.4g} g)\n", c.size_class,
                           c.before_g, c.after_g, c.change_g());
  }
  table += fmt::format("loss against time: {:.4g} g/h x + {:.4g} g, R2 {:.4f} ({} runs)\n",
                       a.loss_vs_time.slope, a.loss_vs_time.intercept, a.loss_vs_time.r_squared,
                       a.loss_vs_time.points);
  if (a.loss_vs_energy.points >= 2)
    table +=
        fmt::format("loss against specific energy: {:.4g} g/(kWh/t) x + {:.4g} g, R2 {:.4f}\n",
                    a.loss_vs_energy.slope, a.loss_vs_energy.intercept, a.loss_vs_energy.r_squared);
  return finish(dir, lab::wear_json(a), table);
}

JobReport stress_energy_job(const std::vector<double>& diameters_mm,
                            const std::vector<double>& densities_kg_m3, double v_t) {
  for (const auto& [values, option] : {std::pair{&diameters_mm, "--diameters-mm"},
                                       std::pair{&densities_kg_m3, "--densities-kg-m3"}})
    for (double v : *values)
      if (!(v > 0.0) || !std::isfinite(v))
        throw InputError(fmt::format("{}: {:g}; expected finite values > 0", option, v));
  nlohmann::json rows = nlohmann::json::array();
  std::string table =
      fmt::format("tip speed {:.4g} m/s; SE = d^3 rho v_t^2 (exponent 2, kinetic energy)\n", v_t);
  for (double rho : densities_kg_m3)
    for (double d_mm : diameters_mm) {
      const double se = media_stress_energy_J(d_mm / 1000.0, rho, v_t);
      rows.push_back({{"diameter_mm", d_mm}, {"density_kg_m3", rho}, {"stress_energy_J", se}});
      table += fmt::format("{:>6g} mm {:>7g} kg/m3: {:.4g} J\n", d_mm, rho, se);
    }
  const nlohmann::json j = {{"tip_speed_m_s", v_t}, {"exponent", 2}, {"media", rows}};
  return {j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n", table, {}};
}

namespace {

// The measured power(s): --measured-W's list, or a mill log's steady mean.
std::pair<std::vector<double>, std::string> measured_power(const std::string& measured_W,
                                                           const std::string& log) {
  std::vector<double> exp;
  std::string exp_source;
  if (!log.empty()) {
    const lab::MillLogAnalysis a = lab::analyse_mill_log(lab::read_table(log), {});
    exp.push_back(a.steady.power_mean_W);
    exp_source = fmt::format("{} (steady mean from {:.0f} s)", log, a.steady.from_s);
  } else if (!measured_W.empty()) {
    exp = lab::parse_decimal_list(measured_W, "--measured-W");
    exp_source = "--measured-W";
  } else {
    throw InputError("compare: give --measured-W or --log");
  }
  for (double e : exp)
    if (!(e > 0.0) || !std::isfinite(e))
      throw InputError(fmt::format("{}: a measured power of {:g} W; expected a finite power > 0",
                                   exp_source, e));
  return {exp, exp_source};
}

}  // namespace

JobReport compare_sweep_job(const std::filesystem::path& sweep_dir, const std::string& measured_W,
                            const std::string& log) {
  const auto [exp, exp_source] = measured_power(measured_W, log);
  if (exp.size() != 1)
    throw InputError(
        fmt::format("--measured-W: {} values; a sweep is compared with one", exp.size()));
  const double measured = exp[0];
  const SweepPlan plan = read_sweep_directory(sweep_dir);
  const SweepCurve c = sweep_curve(sweep_dir, plan, "power_mean_W");
  if (c.x.size() < 2)
    throw InputError(sweep_dir.string() + ": fewer than two finished points to draw a curve from");
  std::string table =
      fmt::format("{:>24} {:>18} {:>12}\n", c.parameter, "simulated W", "deviation %");
  nlohmann::json points = nlohmann::json::array();
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    table += fmt::format("{:>24.6g} {:>10.4g} +- {:<5.2g} {:>12.1f}\n", c.x[i], c.y[i],
                         c.standard_error[i], (measured - c.y[i]) / measured * 100.0);
    points.push_back(
        {{c.parameter, c.x[i]}, {"simulated_W", c.y[i]}, {"simulated_sem_W", c.standard_error[i]}});
  }
  const std::vector<SweepCrossing> at = sweep_crossings(c, measured, 0.0);
  nlohmann::json matches = nlohmann::json::array();
  if (at.empty())
    table += fmt::format(
        "the measured {:.4g} W ({}) is outside the sweep's {:.4g} to {:.4g} W: "
        "widen the sweep\n",
        measured, exp_source, *std::min_element(c.y.begin(), c.y.end()),
        *std::max_element(c.y.begin(), c.y.end()));
  for (const SweepCrossing& m : at) {
    table += fmt::format(
        "the measured {:.4g} W ({}) is met at {} = {:.4g} +- {:.2g} (between {:g} "
        "and {:g}, interpolated; the error from the two points' standard errors)\n",
        measured, exp_source, c.parameter, m.x, m.standard_error, m.x_below, m.x_above);
    matches.push_back({{c.parameter, m.x}, {"sem", m.standard_error}});
  }
  Figure f{"simulated against measured power",
           {{c.parameter,
             "power (W)",
             false,
             {{"sweep", c.x, c.y, "line_points", c.standard_error},
              {fmt::format("measured {:.4g} W", measured),
               {c.x.front(), c.x.back()},
               {measured, measured},
               "line"}}}}};
  for (const SweepCrossing& m : at)
    f.panels[0].series.push_back(
        {fmt::format("{} = {:.4g}", c.parameter, m.x), {m.x}, {measured}, "points"});
  std::string figure_note;
  try {
    const std::filesystem::path stem = sweep_dir / "compare_power";
    draw_figure(f, stem);
    figure_note = (stem.string() + ".png");
  } catch (const std::exception& e) {
    figure_note = std::string("not drawn: ") + e.what();
  }
  table += "figure: " + figure_note + "\n";
  const nlohmann::json j = {{"measured_W", measured},
                            {"measured_from", exp_source},
                            {"parameter", c.parameter},
                            {"points", points},
                            {"matches", matches}};
  return {j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n", table, {}};
}

JobReport compare_job(const std::vector<std::string>& runs, const std::string& measured_W,
                      const std::string& log) {
  const auto [exp, exp_source] = measured_power(measured_W, log);
  if (exp.size() != 1 && exp.size() != runs.size())
    throw InputError(fmt::format("--measured-W: {} values for {} runs; give one, or one per run",
                                 exp.size(), runs.size()));
  nlohmann::json rows = nlohmann::json::array();
  std::string table = fmt::format("{:<28} {:>12} {:>18} {:>12} {:>16}\n", "run", "measured W",
                                  "simulated W", "deviation %", "not by contacts W");
  for (std::size_t k = 0; k < runs.size(); ++k) {
    std::filesystem::path path = runs[k];
    if (std::filesystem::is_directory(path)) path /= "summary.json";
    nlohmann::json s;
    try {
      s = nlohmann::json::parse(read_file_text(path.string(), "run summary"));
    } catch (const nlohmann::json::exception& e) {
      throw InputError(path.string() + ": not a run summary (JSON): " + e.what());
    }
    if (!s.contains("power_mean_W"))
      throw InputError(path.string() + ": not a mill run's summary (no power_mean_W)");
    const auto number = [&](const char* key) {
      if (!s.contains(key)) return 0.0;
      if (!s[key].is_number() || !std::isfinite(s[key].get<double>()))
        throw InputError(path.string() + ": " + key + " is not a finite number (" + s[key].dump() +
                         ")");
      return s[key].get<double>();
    };
    // A wet run whose slurry turns: the stirrer drives the beads and the flow.
    const bool with_flow = s.contains("slurry") && s["slurry"].contains("power_with_flow_mean_W");
    const double sim =
        with_flow ? s["slurry"]["power_with_flow_mean_W"].get<double>() : number("power_mean_W");
    const double sem =
        with_flow ? s["slurry"].value("power_with_flow_sem_W", 0.0) : number("power_sem_W");
    const double e = exp.size() == 1 ? exp[0] : exp[k];
    const double deviation = (e - sim) / e * 100.0;
    const std::string label = path.parent_path().filename().string();
    rows.push_back({{"run", label},
                    {"measured_W", e},
                    {"simulated_W", sim},
                    {"simulated_sem_W", sem},
                    {"deviation_pct", deviation},
                    {"not_explained_by_contacts_W", e - sim}});
    table += fmt::format("{:<28} {:>12.4g} {:>10.4g} +- {:<5.2g} {:>12.1f} {:>16.4g}\n", label, e,
                         sim, sem, deviation, e - sim);
  }
  table +=
      "deviation = (measured - simulated) / measured x 100; the power not explained by the "
      "contacts\n"
      "is what the slurry takes in a dry run (a wet run's simulated power is the stirrer's on the "
      "beads\nand on the flow it drives: slurry.power_with_flow_mean_W)\n";
  const nlohmann::json j = {{"measured_from", exp_source}, {"comparisons", rows}};
  return {j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n", table, {}};
}

}  // namespace stirdem

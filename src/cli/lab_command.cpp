// SPDX-License-Identifier: MIT
// stirdem lab log|sieve|wear|stress-energy: the lab data beside the simulation.

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "stirdem/core/constants.hpp"
#include "stirdem/core/error.hpp"
#include "stirdem/lab/mill_log.hpp"
#include "stirdem/lab/sieve.hpp"
#include "stirdem/lab/wear.hpp"
#include "stirdem/output/csv_writer.hpp"
#include "stirdem/output/figures.hpp"
#include "stirdem/output/run_directory.hpp"
#include "stirdem/particles/stress_energy.hpp"

namespace stirdem::cli {

namespace {

struct LabOptions {
  std::string file;
  std::string out_dir;
  bool json = false;
  bool overwrite = false;
  bool no_figures = false;
};

void add_common(CLI::App* cmd, LabOptions& o) {
  cmd->add_option("file", o.file, "the data file (tab, semicolon or comma separated)")->required();
  cmd->add_option("--out", o.out_dir, "output directory (default: runs/lab/<kind>_<file name>)");
  cmd->add_flag("--json", o.json, "print the JSON summary instead of the table");
  cmd->add_flag("--overwrite", o.overwrite, "replace an existing output directory");
  cmd->add_flag("--no-figures", o.no_figures, "do not draw the figures");
}

std::filesystem::path out_path(const LabOptions& o, const std::string& kind) {
  if (!o.out_dir.empty()) return o.out_dir;
  return std::filesystem::path("runs") / "lab" /
         (kind + "_" + std::filesystem::path(o.file).stem().string());
}

void finish(RunDirectory& dir, const LabOptions& o, const std::string& json,
            const std::string& table) {
  dir.write_text("summary.json", json);
  dir.commit();
  fmt::print("{}", o.json ? json : table);
  if (!o.json) fmt::print("results in {}\n", dir.final_path().string());
}

void log_command(CLI::App& lab, int& exit_status) {
  auto* cmd = lab.add_subcommand("log", "power, energy and specific energy of a mill log");
  auto o = std::make_shared<LabOptions>();
  auto opt = std::make_shared<lab::MillLogOptions>();
  auto mass = std::make_shared<double>(0.0);
  auto targets = std::make_shared<std::string>("5,10,20");
  auto steady = std::make_shared<double>(-1.0);
  add_common(cmd, *o);
  cmd->add_option("--mass-kg", *mass, "solids mass (default: the log's mass column)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--no-load-torque-Nm", opt->no_load_torque_Nm,
                  "no-load torque T0, subtracted in the energy");
  cmd->add_option("--targets-kWh-t", *targets, "specific energies whose times to find");
  cmd->add_option("--steady-from-s", *steady, "start of the steady part (default: detected)");
  cmd->add_flag("--raw-torque", opt->raw_torque, "use the raw torque instead of the filtered one");
  cmd->callback([=, &exit_status] {
    if (*mass > 0.0) opt->mass_kg = *mass;
    if (*steady >= 0.0) opt->steady_from_s = *steady;
    opt->targets_kWh_t = lab::parse_decimal_list(*targets, "--targets-kWh-t");
    const lab::MillLogAnalysis a = lab::analyse_mill_log(lab::read_table(o->file), *opt);
    RunDirectory dir(out_path(*o, "log"), o->overwrite);
    {
      CsvWriter csv(dir.staged("log.csv"),
                    {"time_s", "torque_Nm", "speed_rpm", "power_W", "logged_power_W", "energy_Wh",
                     "specific_energy_kWh_t"});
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
    if (!o->no_figures) {
      Figure f{"Mill log " + std::filesystem::path(o->file).filename().string(), {}};
      f.panels.push_back(
          {"time (s)", "power (W)", false, {{"P = 2 pi T N / 60", a.time_s, a.power_W, "line"}}});
      f.panels.push_back(
          {"time (s)", "torque (N m)", false, {{"", a.time_s, a.torque_Nm, "line"}}});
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
        a.power_mean_abs_deviation_W, 100 * a.power_mean_rel_deviation,
        a.power_max_abs_deviation_W);
    table += fmt::format(
        "energy {:.6g} Wh, specific energy {:.6g} kWh/t (trapezoid rule, T0 = {:g} N m)",
        a.energy_Wh.back(), a.specific_energy_kWh_t.back(), opt->no_load_torque_Nm);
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
    finish(dir, *o, lab::mill_log_json(a), table);
    exit_status = 0;
  });
}

void sieve_command(CLI::App& lab, int& exit_status) {
  auto* cmd = lab.add_subcommand(
      "sieve", "size distributions of sieve analyses: passing, D10/D50/D80, fits");
  auto o = std::make_shared<LabOptions>();
  auto interp = std::make_shared<std::string>("linear");
  add_common(cmd, *o);
  cmd->add_option("--interp", *interp, "interpolation between sieves: linear (in size) or log")
      ->check(CLI::IsMember({"linear", "log"}));
  cmd->callback([=, &exit_status] {
    const auto mode = *interp == "log" ? lab::Interpolation::log : lab::Interpolation::linear;
    std::vector<lab::SieveResult> results;
    for (const lab::SieveTest& t : lab::read_sieve_tests(lab::read_table(o->file)))
      results.push_back(lab::analyse_sieve_test(t, mode));
    RunDirectory dir(out_path(*o, "sieve"), o->overwrite);
    {
      CsvWriter csv(dir.staged("sieve.csv"), {"test", "feed", "energy_kWh_t", "size_um",
                                              "retained_g", "retained_pct", "passing_pct"});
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
    if (!o->no_figures) {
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
        fmt::format("{}: {} tests, {} interpolation\n", o->file, results.size(), *interp);
    table += fmt::format("{:<6} {:<24} {:>8} {:>10} {:>10} {:>10}  {:>22}  {:>22}\n", "test",
                         "feed", "kWh/t", "D10 um", "D50 um", "D80 um", "Rosin-Rammler x', n, R2",
                         "GGS k, m, R2");
    for (const lab::SieveResult& r : results)
      table += fmt::format(
          "{:<6} {:<24} {:>8} {:>10} {:>10} {:>10}  {:>8.1f} {:>5.2f} {:>6.3f}  {:>8.1f} {:>5.2f} "
          "{:>6.3f}\n",
          r.test.label, r.test.feed,
          r.test.energy_kWh_t ? fmt::format("{:g}", *r.test.energy_kWh_t) : "", um(r.d10_um),
          um(r.d50_um), um(r.d80_um), r.rr_size_um, r.rr_exponent, r.rr_r_squared, r.ggs_size_um,
          r.ggs_exponent, r.ggs_r_squared);
    finish(dir, *o, lab::sieve_json(results, mode), table);
    exit_status = 0;
  });
}

void wear_command(CLI::App& lab, int& exit_status) {
  auto* cmd = lab.add_subcommand("wear", "bead wear from masses before and after, per size class");
  auto o = std::make_shared<LabOptions>();
  auto solids = std::make_shared<double>(0.0);
  add_common(cmd, *o);
  cmd->add_option("--solids-kg", *solids, "solids mass, to give the wear per kWh")
      ->check(CLI::PositiveNumber);
  cmd->callback([=, &exit_status] {
    const lab::WearAnalysis a =
        lab::analyse_wear(lab::read_wear_runs(lab::read_table(o->file)),
                          *solids > 0.0 ? std::optional(*solids) : std::nullopt);
    RunDirectory dir(out_path(*o, "wear"), o->overwrite);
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
    if (!o->no_figures) {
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
    std::string table = fmt::format("{}: {} runs\n", o->file, a.runs.size());
    for (const lab::WearRun& w : a.runs) {
      table += fmt::format(
          "run {}: {:g} h, loss {:.4g} g of {:.6g} g = {:.3f} % ({:.4g} g/h, {:.4f} %/h)\n", w.run,
          w.duration_h, w.loss_g(), w.before_g(), 100 * w.loss_fraction(),
          w.loss_g() / w.duration_h, 100 * w.loss_fraction() / w.duration_h);
      for (const lab::WearClass& c : w.classes)
        table += fmt::format("  {:<10} {:>10.4g} g -> {:>10.4g} g ({:+.4g} g)\n", c.size_class,
                             c.before_g, c.after_g, c.change_g());
    }
    table += fmt::format("loss against time: {:.4g} g/h x + {:.4g} g, R2 {:.4f} ({} runs)\n",
                         a.loss_vs_time.slope, a.loss_vs_time.intercept, a.loss_vs_time.r_squared,
                         a.loss_vs_time.points);
    if (a.loss_vs_energy.points >= 2)
      table += fmt::format(
          "loss against specific energy: {:.4g} g/(kWh/t) x + {:.4g} g, R2 {:.4f}\n",
          a.loss_vs_energy.slope, a.loss_vs_energy.intercept, a.loss_vs_energy.r_squared);
    finish(dir, *o, lab::wear_json(a), table);
    exit_status = 0;
  });
}

void stress_energy_command(CLI::App& lab, int& exit_status) {
  auto* cmd =
      lab.add_subcommand("stress-energy", "Kwade's stress energy d^3 rho v_t^2 of grinding media");
  auto diameters = std::make_shared<std::string>();
  auto densities = std::make_shared<std::string>();
  auto rpm = std::make_shared<double>(0.0);
  auto tip_radius = std::make_shared<double>(0.0);
  auto tip_speed = std::make_shared<double>(0.0);
  auto json_out = std::make_shared<bool>(false);
  cmd->add_option("--diameters-mm", *diameters, "bead diameters, e.g. 4,5,6")->required();
  cmd->add_option("--densities-kg-m3", *densities, "bead densities, e.g. 4000 or 3700,6000")
      ->required();
  cmd->add_option("--rpm", *rpm, "stirrer speed")->check(CLI::PositiveNumber);
  cmd->add_option("--tip-radius-m", *tip_radius, "stirrer tip radius")->check(CLI::PositiveNumber);
  cmd->add_option("--tip-speed-m-s", *tip_speed, "tip speed (instead of --rpm and --tip-radius-m)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--json", *json_out, "print JSON");
  cmd->callback([=, &exit_status] {
    double v_t = *tip_speed;
    if (v_t == 0.0) {
      if (*rpm == 0.0 || *tip_radius == 0.0)
        throw InputError("stress-energy: give --tip-speed-m-s, or --rpm and --tip-radius-m");
      v_t = rpm_to_rad_s(*rpm) * *tip_radius;
    }
    nlohmann::json rows = nlohmann::json::array();
    std::string table =
        fmt::format("tip speed {:.4g} m/s; SE = d^3 rho v_t^2 (exponent 2, kinetic energy)\n", v_t);
    for (double rho : lab::parse_decimal_list(*densities, "--densities-kg-m3"))
      for (double d_mm : lab::parse_decimal_list(*diameters, "--diameters-mm")) {
        const double se = media_stress_energy_J(d_mm / 1000.0, rho, v_t);
        rows.push_back({{"diameter_mm", d_mm}, {"density_kg_m3", rho}, {"stress_energy_J", se}});
        table += fmt::format("{:>6g} mm {:>7g} kg/m3: {:.4g} J\n", d_mm, rho, se);
      }
    const nlohmann::json j = {{"tip_speed_m_s", v_t}, {"exponent", 2}, {"media", rows}};
    fmt::print("{}", *json_out ? j.dump(2) + "\n" : table);
    exit_status = 0;
  });
}

}  // namespace

void add_lab_command(CLI::App& app, int& exit_status) {
  auto* lab =
      app.add_subcommand("lab", "lab data: mill logs, sieve analyses, bead wear, stress energy");
  lab->require_subcommand(1);
  log_command(*lab, exit_status);
  sieve_command(*lab, exit_status);
  wear_command(*lab, exit_status);
  stress_energy_command(*lab, exit_status);
}

}  // namespace stirdem::cli

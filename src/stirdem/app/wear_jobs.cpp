// SPDX-License-Identifier: MIT
#include "stirdem/app/wear_jobs.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "stirdem/analyze/wear_models.hpp"
#include "stirdem/core/error.hpp"
#include "stirdem/core/text_file.hpp"
#include "stirdem/lab/table.hpp"
#include "stirdem/lab/wear.hpp"
#include "stirdem/output/csv_writer.hpp"
#include "stirdem/output/figures.hpp"
#include "stirdem/output/file_text.hpp"
#include "stirdem/output/run_directory.hpp"

namespace stirdem {

namespace fs = std::filesystem;

namespace {

constexpr const char* kModelFormat = "stirdem-wear-model";
constexpr long kModelVersion = 1;

// What a simulated run gives the wear models: its beads' drivers, its power and window.
struct SimulatedWear {
  std::string run;
  std::vector<BeadDriver> beads;
  double power_W = 0.0;
  double sampling_s = 0.0;
  double charge_kg() const {
    double m = 0.0;
    for (const BeadDriver& b : beads) m += b.mass_kg;
    return m;
  }
};

// The lab run's loss as the simulated charge would lose it: in proportion to the charge's
// mass (1 when the lab weighed the charge that was simulated).
double scaled_loss_kg(const lab::WearRun& r, const SimulatedWear& sim) {
  return 1e-3 * r.loss_g() * sim.charge_kg() / (1e-3 * r.before_g());
}

SimulatedWear read_simulated_wear(const std::string& run) {
  const fs::path dir(run);
  const fs::path summary_path = dir / "summary.json";
  const fs::path beads_path = dir / "wear" / "beads.csv";
  if (!fs::is_regular_file(summary_path))
    throw InputError(fmt::format("{}: not a run directory (no summary.json)", run));
  nlohmann::json summary;
  try {
    summary = nlohmann::json::parse(read_file_text(summary_path.string(), "run summary"));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(
        fmt::format("{}: not a stirdem summary ({})", summary_path.string(), e.what()));
  }
  if (!summary.contains("wear") || !fs::is_regular_file(beads_path))
    throw InputError(fmt::format(
        "{}: the run recorded no bead wear (run the case with [wear] record = true)", run));
  SimulatedWear s;
  s.run = run;
  s.power_W = summary.value("power_mean_W", 0.0);
  s.sampling_s = summary.value("sampling_s", 0.0);
  if (!(s.sampling_s > 0.0))
    throw InputError(fmt::format("{}: the run has no sampling window (sampling_s = 0)", run));
  const lab::Table t = lab::read_table(beads_path.string());
  if (t.rows.size() < 2) throw InputError(beads_path.string() + ": no beads");
  const std::vector<std::string>& header = t.rows[0];
  auto column = [&](const char* name) {
    const int c = lab::find_column(header, {name});
    if (c < 0)
      throw InputError(fmt::format("{}: no column {} (a wear/beads.csv of stirdem expected)",
                                   beads_path.string(), name));
    return static_cast<std::size_t>(c);
  };
  const std::size_t species = column("species"), size_class = column("size_class");
  const std::size_t diameter = column("diameter_m"), mass = column("mass_kg");
  const std::size_t normal = column("normal_W"), shear = column("shear_W");
  const std::size_t archard = column("archard_W"),
                    impact = column("impact_shear_above_threshold_W");
  for (std::size_t r = 1; r < t.rows.size(); ++r) {
    BeadDriver b;
    b.size_class = t.rows[r].at(species) + " " + t.rows[r].at(size_class);
    b.diameter_m = lab::number_at(t, r, diameter, "diameter_m");
    b.mass_kg = lab::number_at(t, r, mass, "mass_kg");
    b.rates.normal_W = lab::number_at(t, r, normal, "normal_W");
    b.rates.shear_W = lab::number_at(t, r, shear, "shear_W");
    b.rates.archard_W = lab::number_at(t, r, archard, "archard_W");
    b.rates.impact_shear_above_W = lab::number_at(t, r, impact, "impact_shear_above_threshold_W");
    if (!(b.diameter_m > 0.0) || !(b.mass_kg > 0.0))
      throw InputError(lab::cell_where(t, r, "diameter_m") + "expected a bead's size and mass");
    s.beads.push_back(b);
  }
  return s;
}

std::vector<lab::WearRun> read_lab_runs(const std::string& file) {
  std::vector<lab::WearRun> runs = lab::read_wear_runs(lab::read_table(file));
  if (runs.empty()) throw InputError(file + ": no wear runs");
  return runs;
}

std::string model_toml(const WearModelSpec& spec, bool fixed_rate, const WearCalibrateOptions& o,
                       const SimulatedWear& sim, const std::vector<WearTarget>& targets,
                       const std::vector<std::string>& lab_runs) {
  toml::array runs, hours, losses;
  for (const std::string& r : lab_runs) runs.push_back(r);
  for (const WearTarget& t : targets) {
    hours.push_back(t.hours);
    losses.push_back(1e3 * t.loss_kg);
  }
  toml::table calibrated{{"run", fs::absolute(sim.run).string()},
                         {"simulated_power_W", sim.power_W},
                         {"lab_table", fs::absolute(o.lab_file).string()},
                         {"lab_runs", runs},
                         {"scale", o.scale},
                         {"hours_at_simulated_power", hours},
                         {"lab_loss_g", losses}};
  toml::table t{{"format", kModelFormat},
                {"version", kModelVersion},
                {"model", std::string(name_of(spec.model))},
                {"constant", spec.constant},
                {"constant_unit", std::string(constant_unit(spec.model))},
                {"normal_ratio", spec.normal_ratio},
                {"fixed_rate", fixed_rate},
                {"calibrated_on", calibrated}};
  std::ostringstream out;
  out << "# stirdem wear model: dm/dt of a bead = constant x its driver (docs/theory/wear.md)\n"
      << t << "\n";
  return out.str();
}

struct ModelFile {
  WearModelSpec spec;
  bool fixed_rate = false;
};

ModelFile read_model_file(const std::string& path) {
  const std::string text = read_file_text(path, "wear model file");
  toml::table t;
  try {
    t = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}: {}", path, e.source().begin.line, e.description()));
  }
  if (t["format"].value_or(std::string()) != kModelFormat)
    throw InputError(path + ": not a stirdem wear model (format = \"" + kModelFormat +
                     "\" expected)");
  if (t["version"].value_or(0L) != kModelVersion)
    throw InputError(fmt::format("{}: wear model version {}, this stirdem reads version {}", path,
                                 t["version"].value_or(0L), kModelVersion));
  ModelFile m;
  try {
    m.spec.model = wear_model_of(t["model"].value_or(std::string()));
  } catch (const std::invalid_argument&) {
    throw InputError(path + ": model: expected energy, archard or shear_impact");
  }
  m.spec.constant = t["constant"].value_or(-1.0);
  m.spec.normal_ratio = t["normal_ratio"].value_or(0.0);
  m.fixed_rate = t["fixed_rate"].value_or(false);
  if (!(m.spec.constant >= 0.0) || !std::isfinite(m.spec.constant))
    throw InputError(path + ": constant: expected a finite number >= 0");
  return m;
}

// The depth each surface cell wears in `hours`, from the run's surfaces/*.csv where the
// surface's material has Archard's K and H (the column archard_wear_m_s): one row per cell
// into `csv_path`, and the deepest cell of each surface returned.
nlohmann::json write_surface_depths(const fs::path& run, double hours, const fs::path& csv_path) {
  nlohmann::json deepest = nlohmann::json::object();
  const fs::path dir = run / "surfaces";
  if (!fs::is_directory(dir)) return deepest;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".csv") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::unique_ptr<CsvWriter> csv;
  for (const fs::path& f : files) {
    const lab::Table t = lab::read_table(f.string());
    if (t.rows.empty()) continue;
    const std::vector<std::string>& header = t.rows[0];
    const int rate = lab::find_column(header, {"archard_wear_m_s"});
    if (rate < 0) continue;
    std::vector<std::size_t> coordinates;
    for (const char* name : {"u_lo", "u_hi", "v_lo_rad", "v_hi_rad"}) {
      const int c = lab::find_column(header, {name});
      if (c < 0) throw InputError(f.string() + ": not a stirdem surface map (no " + name + ")");
      coordinates.push_back(static_cast<std::size_t>(c));
    }
    if (!csv)
      csv = std::make_unique<CsvWriter>(
          csv_path,
          std::vector<std::string>{"surface", "u_lo", "u_hi", "v_lo_rad", "v_hi_rad", "depth_m"});
    double max_depth = 0.0;
    for (std::size_t r = 1; r < t.rows.size(); ++r) {
      const double depth =
          lab::number_at(t, r, static_cast<std::size_t>(rate), "archard_wear_m_s") * hours * 3600.0;
      max_depth = std::max(max_depth, depth);
      csv->add(f.stem().string());
      for (std::size_t c : coordinates) csv->add(lab::number_at(t, r, c, header[c]));
      csv->add(depth).end_row();
    }
    deepest[f.stem().string()] = max_depth;
  }
  return deepest;
}

double exponent_for(const WearModelSpec& spec, const std::vector<BeadDriver>& beads,
                    bool fixed_rate) {
  return fixed_rate ? 0.0 : diameter_exponent(spec, beads);
}

}  // namespace

JobReport wear_calibrate_job(const WearCalibrateOptions& o) {
  const SimulatedWear sim = read_simulated_wear(o.sim_run);
  std::vector<lab::WearRun> runs = read_lab_runs(o.lab_file);
  if (!o.lab_run.empty()) {
    std::erase_if(runs, [&](const lab::WearRun& r) { return r.run != o.lab_run; });
    if (runs.empty())
      throw InputError(fmt::format("--run {}: no such run in {}", o.lab_run, o.lab_file));
  }
  WearModelSpec spec;
  try {
    spec.model = wear_model_of(o.model);
  } catch (const std::invalid_argument&) {
    throw InputError("--model " + o.model + ": expected energy, archard or shear_impact");
  }
  spec.normal_ratio = o.normal_ratio;
  if (o.scale == "energy" && !(sim.power_W > 0.0))
    throw InputError(o.sim_run + ": the run drew no power; --scale energy needs it");
  std::vector<WearTarget> targets;
  std::vector<std::string> names;
  for (const lab::WearRun& r : runs) {
    double hours = r.duration_h;
    if (o.scale == "energy") {
      if (!r.specific_energy_kWh_t || !o.solids_kg)
        throw InputError(fmt::format(
            "{}: run {}: --scale energy needs the run's specific_energy_kWh_t and --solids-kg",
            o.lab_file, r.run));
      // The lab's energy, spent at the simulated power.
      hours = *r.specific_energy_kWh_t * (*o.solids_kg / 1000.0) * 1000.0 / sim.power_W;
    }
    targets.push_back({hours, scaled_loss_kg(r, sim)});
    names.push_back(r.run);
  }
  const double exponent = exponent_for(spec, sim.beads, o.fixed_rate);
  try {
    spec.constant = calibrate_wear(spec, sim.beads, exponent, targets);
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("{}: {}", o.sim_run, e.what()));
  }
  const fs::path out =
      o.out.empty()
          ? fs::path("runs") / "wear" /
                fmt::format("{}_{}.toml", fs::path(o.sim_run).filename().string(), o.model)
          : fs::path(o.out);
  if (!out.parent_path().empty()) fs::create_directories(out.parent_path());
  write_whole_file<InputError>(out, model_toml(spec, o.fixed_rate, o, sim, targets, names));
  double driver = 0.0;
  for (const BeadDriver& b : sim.beads) driver += wear_driver(spec, b);
  std::string table =
      fmt::format("{} model calibrated on {} ({} lab run{}, --scale {}): constant {:.6g} {}\n",
                  name_of(spec.model), o.lab_file, runs.size(), runs.size() == 1 ? "" : "s",
                  o.scale, spec.constant, constant_unit(spec.model));
  table += fmt::format(
      "simulated: {} beads, power {:.4g} W, driver {:.6g}, loss rate now {:.6g} g/h, diameter "
      "exponent a = {:.3f}{}\n",
      sim.beads.size(), sim.power_W, driver, spec.constant * driver * 3.6e6, exponent,
      o.fixed_rate ? " (rates fixed)" : "");
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const double predicted = predict_wear(spec, sim.beads, exponent, targets[k].hours).loss_kg;
    table += fmt::format(
        "  lab run {}: {:g} h, {:.4g} g lost of {:.6g} g ({:.4g} g for the simulated {:.6g} g); "
        "{:.4g} h{}; predicted {:.4g} g\n",
        runs[k].run, runs[k].duration_h, runs[k].loss_g(), runs[k].before_g(),
        1e3 * targets[k].loss_kg, 1e3 * sim.charge_kg(), targets[k].hours,
        o.scale == "energy" ? " at the simulated power" : "", 1e3 * predicted);
  }
  nlohmann::json j{{"model", name_of(spec.model)},
                   {"constant", spec.constant},
                   {"constant_unit", constant_unit(spec.model)},
                   {"normal_ratio", spec.normal_ratio},
                   {"diameter_exponent", exponent},
                   {"simulated_power_W", sim.power_W},
                   {"model_file", out.string()}};
  return {j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n",
          table + "model in " + out.string() + "\n",
          {}};
}

JobReport wear_predict_job(const WearPredictOptions& o) {
  const SimulatedWear sim = read_simulated_wear(o.sim_run);
  const ModelFile model = read_model_file(o.model_file);
  const WearModelSpec& spec = model.spec;
  const double exponent = exponent_for(spec, sim.beads, model.fixed_rate);
  const WearPrediction p = predict_wear(spec, sim.beads, exponent, o.hours);
  std::vector<lab::WearRun> lab_runs;
  if (!o.lab_file.empty()) lab_runs = read_lab_runs(o.lab_file);

  const fs::path out =
      o.out_dir.empty()
          ? fs::path("runs") / "wear" /
                fmt::format("{}_{:g}h", fs::path(o.sim_run).filename().string(), o.hours)
          : fs::path(o.out_dir);
  RunDirectory dir(out, o.overwrite, {o.sim_run, o.model_file});
  // By size class: beads, mass before and after, loss, rates.
  struct ClassSums {
    std::size_t beads = 0;
    double before_kg = 0, after_kg = 0, rate_kg_s = 0;
  };
  std::map<std::string, ClassSums> classes;
  for (std::size_t k = 0; k < sim.beads.size(); ++k) {
    ClassSums& c = classes[sim.beads[k].size_class];
    ++c.beads;
    c.before_kg += sim.beads[k].mass_kg;
    c.after_kg += p.mass_kg[k];
    c.rate_kg_s += spec.constant * wear_driver(spec, sim.beads[k]);
  }
  const double hours_per_kWh = sim.power_W > 0.0 ? 1000.0 / sim.power_W : 0.0;
  {
    CsvWriter csv(dir.staged("classes.csv"), {"size_class", "beads", "mass_before_g",
                                              "mass_after_g", "loss_g", "rate_now_g_h"});
    for (const auto& [name, c] : classes) {
      csv.add(name).add(static_cast<long long>(c.beads)).add(1e3 * c.before_kg);
      csv.add(1e3 * c.after_kg).add(1e3 * (c.before_kg - c.after_kg)).add(3.6e6 * c.rate_kg_s);
      csv.end_row();
    }
  }
  {
    CsvWriter csv(dir.staged("beads.csv"), {"size_class", "diameter_before_m", "diameter_after_m",
                                            "mass_before_kg", "mass_after_kg"});
    for (std::size_t k = 0; k < sim.beads.size(); ++k) {
      csv.add(sim.beads[k].size_class).add(sim.beads[k].diameter_m).add(p.diameter_m[k]);
      csv.add(sim.beads[k].mass_kg).add(p.mass_kg[k]);
      csv.end_row();
    }
  }
  // The loss against time, and the lab's runs beside it.
  FigureSeries curve{"predicted", {}, {}, "line"};
  const double span_h = std::max(
      o.hours, lab_runs.empty() ? 0.0 : [&] {
        double m = 0.0;
        for (const lab::WearRun& r : lab_runs) m = std::max(m, r.duration_h);
        return m;
      }());
  for (int k = 0; k <= 40; ++k) {
    const double h = span_h * k / 40.0;
    curve.x.push_back(h);
    curve.y.push_back(1e3 * predict_wear(spec, sim.beads, exponent, h).loss_kg);
  }
  {
    CsvWriter csv(dir.staged("loss.csv"), {"hours", "loss_g"});
    for (std::size_t k = 0; k < curve.x.size(); ++k) csv.add(curve.x[k]).add(curve.y[k]).end_row();
  }
  if (o.figures) {
    FigureSeries lab{"lab (for the simulated charge)", {}, {}, "points"};
    for (const lab::WearRun& r : lab_runs) {
      lab.x.push_back(r.duration_h);
      lab.y.push_back(1e3 * scaled_loss_kg(r, sim));
    }
    Figure loss{"Bead wear: mass lost", {{"time (h)", "mass lost (g)", false, {curve}}}};
    if (!lab.x.empty()) loss.panels[0].series.push_back(lab);
    draw_figure(loss, dir.staged("loss"));
    // Cumulative mass finer than d, before and after.
    auto cumulative = [&](const std::vector<double>& d, const std::vector<double>& m,
                          std::string label) {
      std::vector<std::size_t> order(d.size());
      for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
      std::sort(order.begin(), order.end(), [&](auto a, auto b) { return d[a] < d[b]; });
      double total = 0.0;
      for (double x : m) total += x;
      FigureSeries s{std::move(label), {}, {}, "line"};
      double sum = 0.0;
      for (std::size_t k : order) {
        sum += m[k];
        s.x.push_back(1e3 * d[k]);
        s.y.push_back(100.0 * sum / total);
      }
      return s;
    };
    std::vector<double> d0, m0;
    for (const BeadDriver& b : sim.beads) {
      d0.push_back(b.diameter_m);
      m0.push_back(b.mass_kg);
    }
    draw_figure({"Bead sizes",
                 {{"diameter (mm)",
                   "mass finer (%)",
                   false,
                   {cumulative(d0, m0, "before"),
                    cumulative(p.diameter_m, p.mass_kg, fmt::format("after {:g} h", o.hours))}}}},
                dir.staged("sizes"));
  }
  nlohmann::json jclasses = nlohmann::json::object();
  for (const auto& [name, c] : classes)
    jclasses[name] = {{"beads", c.beads},
                      {"mass_before_g", 1e3 * c.before_kg},
                      {"mass_after_g", 1e3 * c.after_kg},
                      {"loss_g", 1e3 * (c.before_kg - c.after_kg)},
                      {"rate_now_g_h", 3.6e6 * c.rate_kg_s}};
  const nlohmann::json depths =
      write_surface_depths(o.sim_run, o.hours, dir.staged("surface_depths.csv"));
  nlohmann::json jlab = nlohmann::json::array();
  for (const lab::WearRun& r : lab_runs)
    jlab.push_back({{"run", r.run},
                    {"hours", r.duration_h},
                    {"lab_loss_g", r.loss_g()},
                    {"lab_loss_for_simulated_charge_g", 1e3 * scaled_loss_kg(r, sim)},
                    {"predicted_loss_g",
                     1e3 * predict_wear(spec, sim.beads, exponent, r.duration_h).loss_kg}});
  const double rate_g_h = 3.6e6 * p.initial_rate_kg_s;
  const nlohmann::json j{{"model", name_of(spec.model)},
                         {"constant", spec.constant},
                         {"constant_unit", constant_unit(spec.model)},
                         {"diameter_exponent", exponent},
                         {"hours", o.hours},
                         {"loss_g", 1e3 * p.loss_kg},
                         {"mean_rate_g_h", o.hours > 0.0 ? 1e3 * p.loss_kg / o.hours : rate_g_h},
                         {"rate_now_g_h", rate_g_h},
                         {"simulated_power_W", sim.power_W},
                         {"g_per_kWh", rate_g_h * hours_per_kWh},
                         {"charge_before_g", 1e3 * p.initial_mass_kg},
                         {"classes", jclasses},
                         {"lab", jlab},
                         {"deepest_surface_wear_m", depths}};
  std::string table = fmt::format(
      "{} model ({} {:.6g}), {}: after {:g} h, {:.4g} g lost of {:.6g} g ({:.4g} g/h now, "
      "{:.4g} g/kWh at the simulated {:.4g} W; diameter exponent {:.3f})\n",
      name_of(spec.model), constant_unit(spec.model), spec.constant, o.sim_run, o.hours,
      1e3 * p.loss_kg, 1e3 * p.initial_mass_kg, rate_g_h, rate_g_h * hours_per_kWh, sim.power_W,
      exponent);
  for (const auto& [name, c] : classes)
    table +=
        fmt::format("  {:<16} {:>7} beads {:>10.6g} g -> {:>10.6g} g ({:.4g} g lost)\n", name,
                    c.beads, 1e3 * c.before_kg, 1e3 * c.after_kg, 1e3 * (c.before_kg - c.after_kg));
  for (const nlohmann::json& r : jlab)
    table += fmt::format(
        "  lab run {}: {:g} h, lab {:.4g} g ({:.4g} g for the simulated charge), predicted {:.4g} "
        "g\n",
        r["run"].get<std::string>(), r["hours"].get<double>(), r["lab_loss_g"].get<double>(),
        r["lab_loss_for_simulated_charge_g"].get<double>(), r["predicted_loss_g"].get<double>());
  for (const auto& [surface, depth] : depths.items())
    table += fmt::format("  {}: worn {:.3g} um deep in its deepest cell (Archard, its K and H)\n",
                         surface, 1e6 * depth.get<double>());
  const std::string json = j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  dir.write_text("summary.json", json);
  dir.commit();
  return {json, table, dir.final_path()};
}

}  // namespace stirdem

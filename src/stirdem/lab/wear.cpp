// SPDX-License-Identifier: MIT
#include "stirdem/lab/wear.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "stirdem/core/error.hpp"

namespace stirdem::lab {

double WearRun::before_g() const {
  double m = 0;
  for (const WearClass& c : classes) m += c.before_g;
  return m;
}

double WearRun::after_g() const {
  double m = 0;
  for (const WearClass& c : classes) m += c.after_g;
  return m;
}

namespace {
bool is_wear_header_cell(const std::string& cell) {
  const std::string n = normalized_name(cell);
  return n == "run" || n == "size class" || n == "mass before g" || n == "mass after g";
}
}  // namespace

std::vector<WearRun> read_wear_runs(const Table& t) {
  const std::size_t h = t.find_header_row(is_wear_header_cell, 3);
  if (h >= t.rows.size())
    throw InputError(t.file + ": no header row with run, size_class, mass_before_g, mass_after_g");
  const auto& header = t.rows[h];
  auto column = [&](const char* name, bool required) {
    const int c = find_column(header, {name});
    if (c < 0 && required)
      throw InputError(fmt::format("{}:{}: missing column \"{}\"", t.file, t.lines[h], name));
    return c;
  };
  const int run_col = column("run", true);
  const int duration_col = column("duration_h", true);
  const int energy_col = column("specific_energy_kWh_t", false);
  const int class_col = column("size_class", true);
  const int before_col = column("mass_before_g", true);
  const int after_col = column("mass_after_g", true);
  std::vector<WearRun> runs;
  for (std::size_t r = h + 1; r < t.rows.size(); ++r) {
    const auto& cells = t.rows[r];
    auto text = [&](int c) {
      return static_cast<std::size_t>(c) < cells.size() ? cells[static_cast<std::size_t>(c)] : "";
    };
    const std::string run = text(run_col);
    if (run.empty()) throw InputError(cell_where(t, r, header[run_col]) + "expected a run name");
    if (runs.empty() || runs.back().run != run) {
      WearRun w;
      w.run = run;
      w.duration_h = number_at(t, r, duration_col, header[duration_col]);
      if (!(w.duration_h > 0.0))
        throw InputError(cell_where(t, r, header[duration_col]) + "expected a duration > 0");
      if (energy_col >= 0 && !text(energy_col).empty())
        w.specific_energy_kWh_t = number_at(t, r, energy_col, header[energy_col]);
      runs.push_back(w);
    }
    WearClass c;
    c.size_class = text(class_col);
    c.before_g = number_at(t, r, before_col, header[before_col]);
    c.after_g = number_at(t, r, after_col, header[after_col]);
    for (const auto& [value, col] :
         {std::pair{c.before_g, before_col}, std::pair{c.after_g, after_col}})
      if (value < 0.0)
        throw InputError(
            fmt::format("{}expected a mass >= 0, got {}", cell_where(t, r, header[col]), value));
    runs.back().classes.push_back(c);
  }
  if (runs.empty())
    throw InputError(
        fmt::format("{}:{}: a header and no rows (expected a row per run and size "
                    "class)",
                    t.file, t.lines.back()));
  for (const WearRun& w : runs)
    if (!(w.before_g() > 0.0))
      throw InputError(t.file + ": run " + w.run + ": the masses before sum to zero");
  return runs;
}

WearAnalysis analyse_wear(std::vector<WearRun> runs, std::optional<double> solids_kg) {
  WearAnalysis a;
  a.runs = std::move(runs);
  a.solids_kg = solids_kg;
  std::vector<double> t, e, loss_t, loss_e;
  for (const WearRun& w : a.runs) {
    t.push_back(w.duration_h);
    loss_t.push_back(w.loss_g());
    if (w.specific_energy_kWh_t) {
      e.push_back(*w.specific_energy_kWh_t);
      loss_e.push_back(w.loss_g());
    }
  }
  a.loss_vs_time = fit_line(t, loss_t);
  a.loss_vs_energy = fit_line(e, loss_e);
  return a;
}

std::string wear_json(const WearAnalysis& a) {
  using nlohmann::json;
  json runs = json::array();
  for (const WearRun& w : a.runs) {
    json classes = json::array();
    double changes = 0.0;
    for (const WearClass& c : w.classes) {
      classes.push_back({{"size_class", c.size_class},
                         {"before_g", c.before_g},
                         {"after_g", c.after_g},
                         {"change_g", c.change_g()}});
      changes += c.change_g();
    }
    json run = {{"run", w.run},
                {"duration_h", w.duration_h},
                {"specific_energy_kWh_t",
                 w.specific_energy_kWh_t ? json(*w.specific_energy_kWh_t) : json(nullptr)},
                {"before_g", w.before_g()},
                {"after_g", w.after_g()},
                {"loss_g", w.loss_g()},
                {"loss_pct", 100.0 * w.loss_fraction()},
                {"loss_g_per_h", w.loss_g() / w.duration_h},
                {"loss_pct_per_h", 100.0 * w.loss_fraction() / w.duration_h},
                {"classes", classes},
                {"class_changes_sum_g", changes},
                {"class_changes_add_up", std::abs(changes + w.loss_g()) <= 1e-9 * w.before_g()}};
    if (w.specific_energy_kWh_t && *w.specific_energy_kWh_t > 0.0) {
      run["loss_g_per_kWh_t"] = w.loss_g() / *w.specific_energy_kWh_t;
      if (a.solids_kg)
        run["loss_g_per_kWh"] = w.loss_g() / (*w.specific_energy_kWh_t * *a.solids_kg / 1000.0);
    }
    runs.push_back(run);
  }
  auto fit = [](const LineFit& f) {
    return json{{"slope", f.slope},
                {"intercept", f.intercept},
                {"r_squared", f.r_squared},
                {"points", f.points}};
  };
  const json j = {{"runs", runs},
                  {"loss_g_vs_duration_h", fit(a.loss_vs_time)},
                  {"loss_g_vs_specific_energy_kWh_t", fit(a.loss_vs_energy)}};
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace stirdem::lab

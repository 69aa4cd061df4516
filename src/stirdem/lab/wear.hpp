// SPDX-License-Identifier: MIT
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "stirdem/lab/fit.hpp"
#include "stirdem/lab/table.hpp"

namespace stirdem::lab {

struct WearClass {
  std::string size_class;
  double before_g = 0.0;
  double after_g = 0.0;
  double change_g() const { return after_g - before_g; }
};

struct WearRun {
  std::string run;
  double duration_h = 0.0;
  std::optional<double> specific_energy_kWh_t;
  std::vector<WearClass> classes;

  double before_g() const;
  double after_g() const;
  double loss_g() const { return before_g() - after_g(); }
  double loss_fraction() const { return loss_g() / before_g(); }  // w = (M1 - M2) / M1
};

struct WearAnalysis {
  std::vector<WearRun> runs;
  LineFit loss_vs_time;             // g against h
  LineFit loss_vs_energy;           // g against kWh/t (runs that have it)
  std::optional<double> solids_kg;  // to turn kWh/t into kWh
};

// Reads a table with the columns run, duration_h, specific_energy_kWh_t (may be empty),
// size_class, mass_before_g, mass_after_g; a run's rows are its size classes.
std::vector<WearRun> read_wear_runs(const Table& t);
WearAnalysis analyse_wear(std::vector<WearRun> runs, std::optional<double> solids_kg);
std::string wear_json(const WearAnalysis& a);

}  // namespace stirdem::lab

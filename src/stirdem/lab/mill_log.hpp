// SPDX-License-Identifier: MIT
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "stirdem/lab/table.hpp"

namespace stirdem::lab {

struct MillLogOptions {
  std::optional<double> mass_kg;      // solids mass; default: the log's mass column
  double no_load_torque_Nm = 0.0;     // T0, subtracted in the energy integral
  std::vector<double> targets_kWh_t;  // specific energies whose times are wanted
  bool raw_torque = false;            // use the raw torque instead of the filtered one
  std::optional<double> steady_from_s;
};

struct RunAverages {
  double from_s = 0.0;
  double power_mean_W = 0.0, power_max_W = 0.0;
  double torque_mean_Nm = 0.0, torque_max_Nm = 0.0;
  double speed_mean_rpm = 0.0, speed_max_rpm = 0.0;
};

struct MillLogAnalysis {
  std::string file;
  std::vector<double> time_s, torque_Nm, speed_rpm, power_W, energy_Wh, specific_energy_kWh_t;
  std::vector<std::optional<double>> logged_power_W;
  double mass_kg = 0.0;
  double duration_s = 0.0;
  // Recomputed power P = 2 pi T N / 60 against the logged power.
  double power_mean_abs_deviation_W = 0.0;
  double power_max_abs_deviation_W = 0.0;
  double power_mean_rel_deviation = 0.0;
  // Energy (trapezoid rule over time, T - T0; the series above, their last values the
  // totals) against the logged accumulated values.
  std::optional<double> logged_energy_Wh;
  std::optional<double> logged_specific_energy_kWh_t;
  std::vector<std::pair<double, std::optional<double>>> target_times_s;
  RunAverages whole;
  RunAverages steady;
  bool steady_detected = false;
};

// Reads a mill log (the seed's columns by name, in any order, extra columns allowed) and
// analyses it. Bad numbers and missing columns are InputErrors naming file, line and column.
MillLogAnalysis analyse_mill_log(const Table& table, const MillLogOptions& options);

std::string mill_log_json(const MillLogAnalysis& a);

}  // namespace stirdem::lab

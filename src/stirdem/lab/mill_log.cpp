// SPDX-License-Identifier: MIT
#include "stirdem/lab/mill_log.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "stirdem/core/constants.hpp"
#include "stirdem/core/error.hpp"

namespace stirdem::lab {

namespace {

bool is_log_header_cell(const std::string& cell) {
  const std::string n = normalized_name(cell);
  return n.find("torque") != std::string::npos || n.find("speed") != std::string::npos ||
         n.find("time") != std::string::npos;
}

RunAverages averages(const MillLogAnalysis& a, std::size_t first) {
  RunAverages r;
  r.from_s = a.time_s[first];
  const double n = static_cast<double>(a.time_s.size() - first);
  for (std::size_t k = first; k < a.time_s.size(); ++k) {
    r.power_mean_W += a.power_W[k] / n;
    r.torque_mean_Nm += a.torque_Nm[k] / n;
    r.speed_mean_rpm += a.speed_rpm[k] / n;
    r.power_max_W = std::max(r.power_max_W, a.power_W[k]);
    r.torque_max_Nm = std::max(r.torque_max_Nm, a.torque_Nm[k]);
    r.speed_max_rpm = std::max(r.speed_max_rpm, a.speed_rpm[k]);
  }
  return r;
}

// The steady part begins where the torque enters, and then stays within, 5 % of the median
// torque of the run's second half.
std::size_t steady_start(const std::vector<double>& torque) {
  std::vector<double> late(torque.begin() + static_cast<long>(torque.size() / 2), torque.end());
  std::nth_element(late.begin(), late.begin() + static_cast<long>(late.size() / 2), late.end());
  const double median = late[late.size() / 2];
  std::size_t start = torque.size() - 1;
  for (std::size_t k = torque.size(); k-- > 0;) {
    if (std::abs(torque[k] - median) > 0.05 * std::abs(median)) break;
    start = k;
  }
  return start;
}

}  // namespace

MillLogAnalysis analyse_mill_log(const Table& t, const MillLogOptions& o) {
  MillLogAnalysis a;
  a.file = t.file;
  const std::size_t h = t.find_header_row(is_log_header_cell, 2);
  if (h >= t.rows.size())
    throw InputError(t.file + ": no header row with the mill log's columns (time, torque, speed)");
  const auto& header = t.rows[h];
  auto column = [&](std::initializer_list<const char*> names, bool required) {
    const int c = find_column(header, names);
    if (c < 0 && required)
      throw InputError(
          fmt::format("{}:{}: missing column \"{}\"", t.file, t.lines[h], *names.begin()));
    return c;
  };
  const int time_col =
      column({"Relative time (sec)", "relative time (s)", "time (s)", "time_s"}, true);
  const int torque_col =
      o.raw_torque ? column({"Mill Torque_raw", "torque raw", "torque_raw_Nm"}, true)
                   : column({"Mill Torque_filtered", "torque filtered", "torque_Nm"}, true);
  const int speed_col = column({"Mill Speed", "speed (rpm)", "speed_rpm"}, true);
  const int mass_col = column({"Mass kg", "mass (kg)", "mass_kg"}, !o.mass_kg.has_value());
  const int power_col = column({"Mill Power - instant", "power (w)", "power_W"}, false);
  const int energy_col = column({"Energy - Acc", "energy acc (wh)", "energy_acc_Wh"}, false);
  const int specific_col = column({"Specific Energy - Acc", "specific energy acc (wh/kg)"}, false);
  const std::string torque_name = header[static_cast<std::size_t>(torque_col)];

  for (std::size_t r = h + 1; r < t.rows.size(); ++r) {
    a.time_s.push_back(number_at(t, r, time_col, header[time_col]));
    a.torque_Nm.push_back(number_at(t, r, torque_col, torque_name));
    a.speed_rpm.push_back(number_at(t, r, speed_col, header[speed_col]));
    if (a.time_s.size() > 1 && a.time_s.back() <= a.time_s[a.time_s.size() - 2])
      throw InputError(cell_where(t, r, header[time_col]) + "expected the time to increase");
    if (o.mass_kg) {
      a.mass_kg = *o.mass_kg;
    } else {
      a.mass_kg = number_at(t, r, mass_col, header[mass_col]);
    }
    if (!(a.mass_kg > 0.0))
      throw InputError(cell_where(t, r, mass_col >= 0 ? header[mass_col] : "mass") +
                       "expected a mass > 0");
    a.power_W.push_back(2.0 * pi * a.torque_Nm.back() * a.speed_rpm.back() / 60.0);
    a.logged_power_W.push_back(power_col >= 0
                                   ? std::optional(number_at(t, r, power_col, header[power_col]))
                                   : std::nullopt);
    if (energy_col >= 0) a.logged_energy_Wh = number_at(t, r, energy_col, header[energy_col]);
    if (specific_col >= 0)
      a.logged_specific_energy_kWh_t = number_at(t, r, specific_col, header[specific_col]);
  }
  if (a.time_s.size() < 2) throw InputError(t.file + ": the log needs at least two rows of data");

  // E = integral (T - T0) 2 pi n dt, trapezoid rule; Wh, and Wh/kg = kWh/t.
  double energy_J = 0.0;
  a.energy_Wh.push_back(0.0);
  a.specific_energy_kWh_t.push_back(0.0);
  auto net_power = [&](std::size_t k) {
    return 2.0 * pi * (a.torque_Nm[k] - o.no_load_torque_Nm) * a.speed_rpm[k] / 60.0;
  };
  for (std::size_t k = 1; k < a.time_s.size(); ++k) {
    energy_J += 0.5 * (net_power(k - 1) + net_power(k)) * (a.time_s[k] - a.time_s[k - 1]);
    a.energy_Wh.push_back(energy_J / 3600.0);
    a.specific_energy_kWh_t.push_back(energy_J / 3600.0 / a.mass_kg);
  }
  a.duration_s = a.time_s.back() - a.time_s.front();

  std::size_t logged = 0;
  for (std::size_t k = 0; k < a.power_W.size(); ++k) {
    if (!a.logged_power_W[k]) continue;
    const double d = std::abs(a.power_W[k] - *a.logged_power_W[k]);
    a.power_mean_abs_deviation_W += d;
    a.power_max_abs_deviation_W = std::max(a.power_max_abs_deviation_W, d);
    if (*a.logged_power_W[k] != 0.0)
      a.power_mean_rel_deviation += d / std::abs(*a.logged_power_W[k]);
    ++logged;
  }
  if (logged > 0) {
    a.power_mean_abs_deviation_W /= static_cast<double>(logged);
    a.power_mean_rel_deviation /= static_cast<double>(logged);
  }

  for (double target : o.targets_kWh_t) {
    std::optional<double> when;
    for (std::size_t k = 1; k < a.time_s.size() && !when; ++k) {
      const double e0 = a.specific_energy_kWh_t[k - 1], e1 = a.specific_energy_kWh_t[k];
      if (e1 >= target && e1 > e0)
        when = a.time_s[k - 1] + (target - e0) / (e1 - e0) * (a.time_s[k] - a.time_s[k - 1]);
    }
    a.target_times_s.emplace_back(target, when);
  }

  a.whole = averages(a, 0);
  std::size_t first_steady = 0;
  if (o.steady_from_s) {
    while (first_steady + 1 < a.time_s.size() && a.time_s[first_steady] < *o.steady_from_s)
      ++first_steady;
  } else {
    first_steady = steady_start(a.torque_Nm);
    a.steady_detected = true;
  }
  a.steady = averages(a, first_steady);
  return a;
}

std::string mill_log_json(const MillLogAnalysis& a) {
  using nlohmann::json;
  auto avg = [](const RunAverages& r) {
    return json{{"from_s", r.from_s},
                {"power_mean_W", r.power_mean_W},
                {"power_max_W", r.power_max_W},
                {"torque_mean_Nm", r.torque_mean_Nm},
                {"torque_max_Nm", r.torque_max_Nm},
                {"speed_mean_rpm", r.speed_mean_rpm},
                {"speed_max_rpm", r.speed_max_rpm}};
  };
  json targets = json::array();
  for (const auto& [target, when] : a.target_times_s)
    targets.push_back(
        {{"specific_energy_kWh_t", target}, {"time_s", when ? json(*when) : json(nullptr)}});
  auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  const json j = {
      {"file", a.file},
      {"rows", a.time_s.size()},
      {"duration_s", a.duration_s},
      {"mass_kg", a.mass_kg},
      {"energy_Wh", a.energy_Wh.back()},
      {"specific_energy_kWh_t", a.specific_energy_kWh_t.back()},
      {"logged_energy_Wh", opt(a.logged_energy_Wh)},
      {"logged_specific_energy_kWh_t", opt(a.logged_specific_energy_kWh_t)},
      {"power_mean_abs_deviation_W", a.power_mean_abs_deviation_W},
      {"power_max_abs_deviation_W", a.power_max_abs_deviation_W},
      {"power_mean_rel_deviation", a.power_mean_rel_deviation},
      {"targets", targets},
      {"whole_run", avg(a.whole)},
      {"steady", avg(a.steady)},
      {"steady_detected", a.steady_detected},
  };
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace stirdem::lab

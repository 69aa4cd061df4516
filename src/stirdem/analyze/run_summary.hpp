// SPDX-License-Identifier: MIT
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "stirdem/contact/contact_kind.hpp"
#include "stirdem/dynamics/energy_ledger.hpp"
#include "stirdem/engine/simulation.hpp"

namespace stirdem {

// What a finished (or interrupted) scene run reports in summary.json.
struct RunSummary {
  std::string case_source;
  bool complete = true;
  std::string stopped_by;
  std::size_t particles = 0;
  int threads = 1;
  double time_step_s = 0.0;
  double steps_per_contact = 0.0;
  double shortest_contact_s = 0.0;
  std::string limiting_pair;
  std::uint64_t steps = 0;
  double simulated_time_s = 0.0;
  double wall_time_s = 0.0;
  std::uint64_t neighbor_builds = 0;
  PhaseTimes phases;
  EnergyLedger start;
  EnergyLedger end;
  std::array<std::uint64_t, kContactKindCount> events{};

  double particle_steps_per_second() const {
    return wall_time_s > 0.0
               ? static_cast<double>(particles) * static_cast<double>(steps) / wall_time_s
               : 0.0;
  }
  // The balance error relative to the largest energy flow of the run: the work put in, the
  // energy lost, or the kinetic energy the particles started with.
  double energy_balance_error_rel() const {
    const double scale =
        std::max({std::abs(end.work_in_J() - start.work_in_J()),
                  end.dissipated_J() - start.dissipated_J(), start.kinetic_J(), 1e-300});
    return balance_residual_J(start, end) / scale;
  }
};

}  // namespace stirdem

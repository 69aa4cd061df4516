// SPDX-License-Identifier: MIT
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "stirdem/analyze/energy_ledger.hpp"
#include "stirdem/case/scene_case.hpp"
#include "stirdem/output/run_directory.hpp"
#include "stirdem/sim/simulation.hpp"

namespace stirdem {

// A scene may start with particles touching (at rest on a floor, in a packing), not deeper.
inline constexpr double max_initial_overlap_fraction = 0.05;

struct RunProgress {
  std::string stage;
  double time_s = 0.0;
  double end_time_s = 0.0;
  double steps_per_second = 0.0;
  double remaining_wall_s = 0.0;
};
using ProgressCallback = std::function<void(const RunProgress&)>;

// What a finished (or interrupted) run reports in summary.json.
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
  std::uint64_t events[3] = {0, 0, 0};

  double particle_steps_per_second() const {
    return wall_time_s > 0.0
               ? static_cast<double>(particles) * static_cast<double>(steps) / wall_time_s
               : 0.0;
  }
  // The balance error relative to the largest energy flow of the run: the work put in, the
  // energy lost, or the kinetic energy the particles started with.
  double energy_balance_error_rel() const;
};

// Runs a scene case into the run directory: case.resolved.toml, trajectory.csv, energy.csv,
// contacts.csv and summary.json. Stops early, keeping what it has, when `stop` becomes true.
RunSummary run_scene(const SceneCase& c, RunDirectory& out, const std::atomic<bool>& stop,
                     const ProgressCallback& progress);

std::string summary_json(const RunSummary& s, const std::vector<ShapeGroup>& groups);

}  // namespace stirdem

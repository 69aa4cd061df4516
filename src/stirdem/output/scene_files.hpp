// SPDX-License-Identifier: MIT
#pragma once

// The files of a scene run, each written row by row as the run goes (they read the simulation
// after a step and never change it), and its summary.json.

#include <array>
#include <filesystem>
#include <string>

#include "stirdem/analyze/run_summary.hpp"
#include "stirdem/analyze/schedule.hpp"
#include "stirdem/engine/simulation.hpp"
#include "stirdem/output/csv_writer.hpp"

namespace stirdem {

// Positions, velocities and angular velocities of every particle (trajectory.csv).
class TrajectoryWriter {
 public:
  TrajectoryWriter(const std::filesystem::path& path, double interval_s);
  void on_step(const Simulation& sim, bool force = false);

 private:
  Schedule schedule_;
  CsvWriter csv_;
};

// The energy ledger: every store, the work in, every channel, the balance residual, and the
// loads on the shape groups (energy.csv).
class EnergyWriter {
 public:
  EnergyWriter(const std::filesystem::path& path, const Simulation& sim, double interval_s);
  void on_step(const Simulation& sim, bool force = false);

 private:
  Schedule schedule_;
  CsvWriter csv_;
  EnergyLedger start_;
};

// Every finished contact event (contacts.csv).
class EventWriter {
 public:
  explicit EventWriter(const std::filesystem::path& path);
  void on_step(const Simulation& sim);
  const std::array<std::uint64_t, kContactKindCount>& counts() const { return counts_; }

 private:
  CsvWriter csv_;
  std::array<std::uint64_t, kContactKindCount> counts_{};
};

std::string scene_summary_json(const RunSummary& s, const SceneSetup& setup);

}  // namespace stirdem

// SPDX-License-Identifier: MIT
#pragma once

// Analyzers that record what a run does, each on its own schedule, into CSV writers. They read
// the simulation after a step and never change it.

#include <filesystem>
#include <memory>

#include "stirdem/output/csv_writer.hpp"
#include "stirdem/sim/simulation.hpp"

namespace stirdem {

// Fires every `interval_s` of simulated time (at the first step at or past each multiple).
class Schedule {
 public:
  explicit Schedule(double interval_s) : interval_s_(interval_s) {}
  bool due(double time_s) {
    if (time_s + 1e-12 * interval_s_ < next_s_) return false;
    while (next_s_ <= time_s + 1e-12 * interval_s_) next_s_ += interval_s_;
    return true;
  }

 private:
  double interval_s_;
  double next_s_ = 0.0;
};

// Positions, velocities and angular velocities of every particle (trajectory.csv).
class TrajectoryRecorder {
 public:
  TrajectoryRecorder(const std::filesystem::path& path, double interval_s);
  void on_step(const Simulation& sim, bool force = false);

 private:
  Schedule schedule_;
  CsvWriter csv_;
};

// The energy ledger, the loads on the shape groups and the balance residual (energy.csv).
class EnergyRecorder {
 public:
  EnergyRecorder(const std::filesystem::path& path, const Simulation& sim, double interval_s);
  void on_step(const Simulation& sim, bool force = false);

 private:
  Schedule schedule_;
  CsvWriter csv_;
  EnergyLedger start_;
};

// Every finished contact event (contacts.csv).
class EventRecorder {
 public:
  explicit EventRecorder(const std::filesystem::path& path);
  void on_step(const Simulation& sim);
  std::uint64_t count(ContactKind kind) const { return counts_[static_cast<int>(kind)]; }

 private:
  CsvWriter csv_;
  std::uint64_t counts_[3] = {0, 0, 0};
};

const char* contact_kind_name(ContactKind kind);

}  // namespace stirdem

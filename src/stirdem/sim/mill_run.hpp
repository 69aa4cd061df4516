// SPDX-License-Identifier: MIT
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "stirdem/analyze/power_sampler.hpp"
#include "stirdem/analyze/spectra.hpp"
#include "stirdem/analyze/statistics.hpp"
#include "stirdem/case/mill_case.hpp"
#include "stirdem/output/run_directory.hpp"
#include "stirdem/sim/scene_run.hpp"

namespace stirdem {

// What a mill run reports (summary.json and the headline numbers).
struct MillRunSummary {
  std::string case_source;
  bool complete = true;
  std::string stopped_by;
  std::string last_stage;
  std::size_t particles = 0;
  int threads = 1;
  double media_mass_kg = 0.0;
  double time_step_s = 0.0;
  double steps_per_contact = 0.0;
  std::uint64_t steps = 0;
  bool settled = false;
  double settle_s = 0.0;
  double spin_up_s = 0.0;   // as run
  double sampling_s = 0.0;  // as run
  double speed_rpm = 0.0;
  double tip_speed_m_s = 0.0;
  SeriesStatistics power;
  double torque_mean_N_m = 0.0;
  double normal_damping_W = 0.0;
  double tangential_damping_W = 0.0;
  double sliding_W = 0.0;
  double rolling_W = 0.0;
  double energy_balance_error_J = 0.0;
  double energy_balance_error_rel = 0.0;
  double stirrer_work_J = 0.0;
  double events_per_s[3] = {0, 0, 0};
  double wall_time_s = 0.0;
  double sampling_wall_time_s = 0.0;
  PhaseTimes phases;

  double dissipation_W() const {
    return normal_damping_W + tangential_damping_W + sliding_W + rolling_W;
  }
  double particle_steps_per_second() const;
};

// The stages of a mill run, each a plain function of the simulation.
// Fill: the charge on a hexagonal close packing of the largest diameter, lowest sites first,
// clear of the stirrer, in a random order of particles (from the case's seed).
void fill_mill(Simulation& sim, const MillCase& c);

// What the sampling stage records after every step: the power intervals and the energy
// spectra of the contact events. `stirdem run` and the benchmark both step through this.
class SamplingRecorders {
 public:
  SamplingRecorders(const Simulation& sim, const MillCase& c);
  void on_step(const Simulation& sim);
  // Hands the contacts still open at the end of the window to the spectra.
  void close(Simulation& sim);
  const PowerSampler& power() const { return power_; }
  const SpectrumAnalyzer& spectra() const { return spectra_; }

 private:
  PowerSampler power_;
  SpectrumAnalyzer spectra_;
};

// Runs a mill case into the run directory: fill -> settle -> spin-up -> sampling. Writes
// case.resolved.toml, power.csv, spectra.csv, summary.json, legacy/ and frames/.
MillRunSummary run_mill(const MillCase& c, RunDirectory& out, const std::atomic<bool>& stop,
                        const ProgressCallback& progress);

std::string mill_summary_json(const MillRunSummary& s);

}  // namespace stirdem

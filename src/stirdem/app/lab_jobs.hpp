// SPDX-License-Identifier: MIT
#pragma once

// The lab jobs: read a lab file, analyse it, write its run directory (CSV, summary.json,
// figures) whole, and give back what the command line prints.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "stirdem/lab/mill_log.hpp"
#include "stirdem/lab/sieve.hpp"

namespace stirdem {

struct LabJobOptions {
  std::string file;
  std::string out_dir;  // empty: runs/lab/<kind>_<file name>
  bool overwrite = false;
  bool figures = true;
};

// What a job leaves for the command line: its summary (JSON), its table, where its files are.
struct JobReport {
  std::string json;
  std::string table;
  std::filesystem::path directory;  // empty: the job wrote no files
};

JobReport lab_log_job(const LabJobOptions& o, const lab::MillLogOptions& opt);
JobReport lab_sieve_job(const LabJobOptions& o, lab::Interpolation mode);
JobReport lab_wear_job(const LabJobOptions& o, std::optional<double> solids_kg);
JobReport stress_energy_job(const std::vector<double>& diameters_mm,
                            const std::vector<double>& densities_kg_m3, double tip_speed_m_s);

// Simulated against measured power: each run's summary.json (or its run directory) beside the
// measured power (one for all runs, or one per run) or, with `log`, a mill log's steady mean.
JobReport compare_job(const std::vector<std::string>& runs, const std::string& measured_W,
                      const std::string& log);
// A sweep's power curve against the measured power: the parameter value that meets it,
// interpolated with its standard error, and the figure compare_power.png in the sweep directory.
JobReport compare_sweep_job(const std::filesystem::path& sweep_dir, const std::string& measured_W,
                            const std::string& log);

}  // namespace stirdem

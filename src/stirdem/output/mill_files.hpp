// SPDX-License-Identifier: MIT
#pragma once

// The files of a mill run: power.csv, spectra.csv, the legacy layouts and summary.json.

#include <filesystem>
#include <string>
#include <vector>

#include "stirdem/analyze/mill_summary.hpp"
#include "stirdem/analyze/power_sampler.hpp"
#include "stirdem/analyze/spectra.hpp"
#include "stirdem/scene/scene.hpp"

namespace stirdem {

// power.csv: per interval the torque, the power, the dissipation and every channel, the change
// of each kind of stored energy, the balance error, and each surface's power and dissipation.
void write_power_csv(const std::filesystem::path& path, const std::vector<PowerSample>& samples,
                     const SceneSetup& setup);
// spectra.csv: one row per (measure, kind, species, size class, energy class).
void write_spectra_csv(const std::filesystem::path& path, const SpectrumAnalyzer& spectra,
                       double window_s);
// legacy/spectrum.csv: "joules ,Events", as the seed's mill program wrote it
// (tests/data/legacy_output/).
void write_legacy_spectrum(const std::filesystem::path& path, const SpectrumAnalyzer& spectra);
// legacy/detailed.txt: the seed program's detailed report (tests/data/legacy_output/).
struct LegacyReportHeader {
  double largest_bead_m = 0.0;
  double smallest_bead_m = 0.0;
  double speed_rpm = 0.0;
  double class_width_J = 0.0;
  double power_interval_s = 0.0;
};
std::string legacy_detailed_text(const LegacyReportHeader& h,
                                 const std::vector<PowerSample>& samples);

std::string mill_summary_json(const MillRunSummary& s);

// power.png (the power over the sampling window with its mean and standard error band, the
// torque), spectra.png (events and dissipation per energy class, normal, shear and total, all
// contact kinds) and ledger.png (the stirrer's power beside where it went: each loss channel
// and the change of stored energy), with one run of Python.
void draw_run_figures(const std::filesystem::path& dir, const std::vector<PowerSample>& samples,
                      const SeriesStatistics& power, const SpectrumAnalyzer& spectra,
                      double window_s);

}  // namespace stirdem

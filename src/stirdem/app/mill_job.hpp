// SPDX-License-Identifier: MIT
#pragma once

#include <atomic>
#include <string>

#include "stirdem/analyze/mill_summary.hpp"
#include "stirdem/app/progress.hpp"
#include "stirdem/case/mill_case.hpp"
#include "stirdem/engine/simulation.hpp"
#include "stirdem/output/run_directory.hpp"

namespace stirdem {

// The stages of a mill run, each a plain function of the simulation.
// Fill: the charge on a hexagonal close packing of the largest diameter, lowest sites first,
// clear of the stirrer, in a random order of particles (from the case's seed).
void fill_mill(Simulation& sim, const MillCase& c);

// What `stirdem check` does beyond reading the case: the fill, as a run makes it (InputError
// when the charge does not fit in loose layers clear of the stirrer). Returns the particles.
std::size_t check_mill_fill(const MillCase& c);

// What a run is given beside its case: when to stop (a signal), where to report progress,
// checkpoints (the case's text, which the checkpoint keeps; the wall time between them, 0:
// only at each stage's end and when stopped), and a checkpoint's payload to go on from.
struct MillJobControl {
  const std::atomic<bool>& stop;
  ProgressCallback progress;
  std::string case_text;
  double checkpoint_interval_s = 0.0;
  std::string resume_payload;
};

// Runs a mill case into the run directory: fill -> settle -> (soft: stir, rise) -> spin-up ->
// sampling. Writes case.resolved.toml, power.csv, spectra.csv, summary.json, legacy/, frames/,
// the fields and wear files where recorded, and checkpoint.bin: at each stage's end, every
// checkpoint interval, when stopped, and the final state.
MillRunSummary run_mill(const MillCase& c, RunDirectory& out, const MillJobControl& control);
MillRunSummary run_mill(const MillCase& c, RunDirectory& out, const std::atomic<bool>& stop,
                        const ProgressCallback& progress);

}  // namespace stirdem

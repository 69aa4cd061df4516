// SPDX-License-Identifier: MIT
#pragma once

#include <atomic>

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

// Runs a mill case into the run directory: fill -> settle -> spin-up -> sampling. Writes
// case.resolved.toml, power.csv, spectra.csv, summary.json, legacy/ and frames/.
MillRunSummary run_mill(const MillCase& c, RunDirectory& out, const std::atomic<bool>& stop,
                        const ProgressCallback& progress);

}  // namespace stirdem

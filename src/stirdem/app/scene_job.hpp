// SPDX-License-Identifier: MIT
#pragma once

#include <atomic>
#include <string>

#include "stirdem/analyze/run_summary.hpp"
#include "stirdem/app/progress.hpp"
#include "stirdem/case/scene_case.hpp"
#include "stirdem/engine/simulation.hpp"
#include "stirdem/output/run_directory.hpp"

namespace stirdem {

// A scene may start with particles touching (at rest on a floor, in a packing), not deeper.
inline constexpr double max_initial_overlap_fraction = 0.05;

// Throws InputError when a particle starts more than `max_fraction` of its radius inside
// another particle or a shape (a particle placed outside a wall, a typo in a position).
void check_initial_overlaps(const SceneCase& c, const Simulation& initialized, double max_fraction);

// The scene with its particles in and the first forces computed, its initial overlaps checked
// (what `stirdem check` and a run both do first).
Simulation build_scene(const SceneCase& c);

// Runs a scene case into the run directory: case.resolved.toml, trajectory.csv, energy.csv,
// contacts.csv and summary.json. Stops early, keeping what it has, when `stop` becomes true.
RunSummary run_scene(const SceneCase& c, RunDirectory& out, const std::atomic<bool>& stop,
                     const ProgressCallback& progress);

}  // namespace stirdem

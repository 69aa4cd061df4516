// SPDX-License-Identifier: MIT
#pragma once

// `stirdem export liggghts`: a case as a LIGGGHTS input deck, nothing run.

#include <filesystem>
#include <string>
#include <vector>

#include "stirdem/app/lab_jobs.hpp"

namespace stirdem {

struct ExportOptions {
  std::string case_path;
  std::vector<std::string> sets;  // --set overrides
  std::filesystem::path out_dir;
  int segments = 32;  // around every circle of a surface written as a mesh
  int size_bins = 8;  // particle types per material for the linear law's dashpots
  bool overwrite = false;
  // A mill case only. A finished `stirdem run` directory of the case (the same charge and
  // geometry) whose last state (checkpoint.bin, a stirred one) the deck continues: no fill,
  // no settling, the case's least spin-up, then the sampling. Empty: the deck fills and settles.
  std::filesystem::path from_dir;
  double spin_up_s = -1.0;  // the spin-up (< 0: the case's most; continuing, its least)
  double sampling_s = 0.0;  // the sampling window (0: the case's most)
  long long steps = 0;      // the sampling as exactly so many steps (0: by sampling_s)
};

// OUTDIR/in.liggghts, particles.data (a mill's fill as `stirdem run` makes it, or the state of
// from_dir), an ASCII STL per surface that LIGGGHTS has no primitive wall for, and README.md (how
// to run it, what it writes, what differs from stirdem's run of the case); written whole.
// InputError (nothing written) for a from_dir without a checkpoint.bin, a state the case cannot
// start from (another charge or geometry: mill_job.hpp's incompatibility), or not a stirred one.
JobReport liggghts_export_job(const ExportOptions& o);

}  // namespace stirdem

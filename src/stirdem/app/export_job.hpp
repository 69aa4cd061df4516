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
};

// OUTDIR/in.liggghts, particles.data (a mill's fill as `stirdem run` makes it), an ASCII STL per
// surface that LIGGGHTS has no primitive wall for, and README.md (how to run it, what it
// writes, what differs from stirdem's run of the case); written whole.
JobReport liggghts_export_job(const ExportOptions& o);

}  // namespace stirdem

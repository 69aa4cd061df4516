// SPDX-License-Identifier: MIT
#pragma once

// `stirdem geometry`: a case's surfaces written to look at in ParaView or to take to CAD,
// nothing run; and what `check` says of a case's meshes.

#include <filesystem>
#include <string>
#include <vector>

#include "stirdem/app/lab_jobs.hpp"
#include "stirdem/scene/scene.hpp"

namespace stirdem {

struct GeometryOptions {
  std::string case_path;
  std::vector<std::string> sets;  // --set overrides
  std::filesystem::path out_dir;
  int segments = 64;  // around every circle of an analytic shape
  bool overwrite = false;
};

// DIR/surfaces.vtp (every shape at angle zero: planes cut to the chamber or the bounds) and
// DIR/<group>.stl for each shape group (a stirrer: its shapes' triangles, each a closed
// surface, normals out), written whole.
JobReport geometry_job(const GeometryOptions& o);

// One line per meshed shape: triangles, closed or not and its normals, its finest edge against
// the smallest bead, its box; a WARNING where the mesh is finer than a fifth of the bead.
std::string describe_meshes(const SceneSetup& setup, double smallest_radius_m);

}  // namespace stirdem

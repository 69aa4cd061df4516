// SPDX-License-Identifier: MIT
// stirdem geometry: a case's surfaces as files (VTK polydata, STL), nothing run.

#include <fmt/format.h>

#include "cli/commands.hpp"
#include "stirdem/app/geometry_job.hpp"

namespace stirdem::cli {

void add_geometry_command(CLI::App& app, int& exit_status) {
  auto* cmd = app.add_subcommand(
      "geometry", "write a case's surfaces (surfaces.vtp, an STL per moving group), nothing run");
  auto o = std::make_shared<GeometryOptions>();
  cmd->add_option("case", o->case_path, "case file (TOML)")->required();
  add_set_option(*cmd, o->sets);
  cmd->add_option("--out", o->out_dir, "the directory to write (default: geometry)");
  cmd->add_option("--segments", o->segments, "segments around every circle (default 64)")
      ->check(CLI::Range(8, 4096));
  cmd->add_flag("--overwrite", o->overwrite, "replace an earlier geometry directory there");
  cmd->callback([=, &exit_status] {
    fmt::print("{}", geometry_job(*o).table);
    exit_status = 0;
  });
}

}  // namespace stirdem::cli

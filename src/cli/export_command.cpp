// SPDX-License-Identifier: MIT
// stirdem export liggghts: a case as another code's input deck, nothing run.

#include <fmt/format.h>

#include "cli/commands.hpp"
#include "stirdem/app/export_job.hpp"

namespace stirdem::cli {

void add_export_command(CLI::App& app, int& exit_status) {
  auto* cmd = app.add_subcommand("export", "write a case as another code's input deck");
  cmd->require_subcommand(1);
  auto* lig = cmd->add_subcommand(
      "liggghts", "a LIGGGHTS 3.8 deck: particles, walls, meshes, contact laws, stages");
  auto o = std::make_shared<ExportOptions>();
  lig->add_option("case", o->case_path, "case file (TOML)")->required();
  lig->add_option("outdir", o->out_dir, "the directory to write")->required();
  add_set_option(*lig, o->sets);
  lig->add_option("--segments", o->segments,
                  "segments around every circle of a surface written as a mesh (default 32)")
      ->check(CLI::Range(8, 4096));
  lig->add_option("--size-bins", o->size_bins,
                  "particle types per material, by mass, for the linear law's dashpots "
                  "(default 8)")
      ->check(CLI::Range(1, 64));
  lig->add_flag("--overwrite", o->overwrite, "replace an earlier deck there");
  lig->add_option("--from", o->from_dir,
                  "a mill case's deck that continues a finished `stirdem run` of the case (the "
                  "same charge and geometry): its last state (RUNDIR/checkpoint.bin) as the "
                  "particles, the stirrer turned to where it stood; no fill, no settling");
  lig->add_option("--spin-up-s", o->spin_up_s,
                  "a mill's spin-up in the deck, s (default: the case's most; with --from, its "
                  "least)")
      ->check(CLI::NonNegativeNumber);
  auto* sampling = lig->add_option("--sampling-s", o->sampling_s,
                                   "a mill's sampling window in the deck, s (default: the "
                                   "case's most)")
                       ->check(CLI::PositiveNumber);
  lig->add_option("--steps", o->steps,
                  "a mill's sampling window in the deck as exactly this many steps (a speed "
                  "comparison's)")
      ->check(CLI::PositiveNumber)
      ->excludes(sampling);
  lig->callback([=, &exit_status] {
    fmt::print("{}", liggghts_export_job(*o).table);
    exit_status = 0;
  });
}

}  // namespace stirdem::cli

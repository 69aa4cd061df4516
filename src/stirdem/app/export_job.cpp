// SPDX-License-Identifier: MIT
#include "stirdem/app/export_job.hpp"

#include <fmt/format.h>

#include "stirdem/app/mill_job.hpp"
#include "stirdem/case/mill_case.hpp"
#include "stirdem/case/overrides.hpp"
#include "stirdem/case/scene_case.hpp"
#include "stirdem/core/text_file.hpp"
#include "stirdem/output/liggghts_deck.hpp"
#include "stirdem/output/run_directory.hpp"

namespace stirdem {

namespace {

constexpr const char* kDry =
    "the case's slurry (drag, buoyancy, lubrication) has no counterpart in LIGGGHTS: the deck is "
    "dry";

LiggghtsDeckInput mill_deck_input(const MillCase& c, std::vector<std::string>& differences) {
  LiggghtsDeckInput in;
  in.source = c.source;
  in.setup = c.setup;
  in.particles = mill_fill(c);
  in.settings = c.settings;
  in.tessellation = stirred_mill_tessellation(c.mill);
  // The chamber with a margin: LIGGGHTS loses a particle that leaves its box, and its box must
  // hold every mesh whole.
  const ViewBox chamber = c.mill.chamber_box();
  const Vec3 margin = (chamber.hi_m - chamber.lo_m) * 0.05;
  in.box = {chamber.lo_m - margin, chamber.hi_m + margin};
  in.mill = LiggghtsMillStages{c.stirrer_group, c.settle_kinetic_J, c.settle_max_s,
                               c.spin_up_s,     c.sampling_s,       c.power_interval_s};
  if (c.preparation.soft)
    differences.push_back(
        "stirdem prepares the bed at a softened stiffness (run.preparation); the deck settles "
        "and spins up at the case's own");
  if (c.min_spin_up_s < c.spin_up_s)
    differences.push_back(fmt::format(
        "stirdem ends the spin-up when the power has settled (MSER-5, {:g}-{:g} s); the deck "
        "spins up for the most, {:g} s",
        c.min_spin_up_s, c.spin_up_s, c.spin_up_s));
  if (c.min_sampling_s < c.sampling_s)
    differences.push_back(
        fmt::format("stirdem ends the sampling at a standard error of {:g} of the mean power "
                    "(run.target_sem_rel); the deck samples for the most, {:g} s",
                    c.target_sem_rel, c.sampling_s));
  if (c.slurry) differences.push_back(kDry);
  return in;
}

LiggghtsDeckInput scene_deck_input(const SceneCase& c, std::vector<std::string>& differences) {
  LiggghtsDeckInput in;
  in.source = c.source;
  in.setup = c.setup;
  in.particles = c.particles;
  in.settings = c.settings;
  in.box = scene_box(c);
  in.tessellation.box = in.box;
  in.duration_s = c.duration_s;
  in.dump_interval_s = c.trajectory_interval_s;
  if (c.slurry) differences.push_back(kDry);
  return in;
}

}  // namespace

JobReport liggghts_export_job(const ExportOptions& o) {
  const OverriddenCase given =
      apply_overrides(read_file_text(o.case_path, "case file"), o.case_path, o.sets);
  std::vector<std::string> differences;
  const bool mill = is_mill_case(given.text, given.source);
  LiggghtsDeckInput in =
      mill ? mill_deck_input(parse_mill_case(given.text, given.source), differences)
           : scene_deck_input(parse_scene_case(given.text, given.source), differences);
  in.tessellation.segments = o.segments;
  in.size_bins = o.size_bins;
  LiggghtsDeck deck = liggghts_deck(in);
  differences.insert(differences.begin(), deck.differences.begin(), deck.differences.end());
  if (deck.damping_binning_error > 0.0)
    differences.push_back(fmt::format(
        "the linear law's dashpot goes with sqrt(m*); LIGGGHTS takes it per pair of atom "
        "types, so each material's particles are binned by mass ({} types in all, --size-bins): "
        "every particle's wall dashpot is within {:.2g} % of its own",
        deck.atom_types, 100.0 * deck.damping_binning_error));

  std::string readme = fmt::format(
      "# LIGGGHTS deck of {}\n\nWritten by `stirdem export liggghts`. Run it here with\n\n"
      "    liggghts -in in.liggghts        # or: mpirun -np 2 liggghts -in in.liggghts\n\n"
      "It writes log.liggghts, final.txt (every particle's state at the end: {}), and ",
      given.source, "id type radius mass x y z vx vy vz omegax omegay omegaz");
  readme += mill ? "settled.txt (the settled bed), spin_up_power.txt and power.txt (the "
                   "stirrer's power in W, averaged over every step of each power interval: "
                   "minus the beads' torque on it about its axis times its speed).\n"
                 : "trajectory.txt (every particle's state each trajectory interval, when the "
                   "case asks for one).\n";
  readme +=
      "\nThe laws' conventions where the two codes differ (the Coulomb limit, the restitution "
      "at the production step, ...) are in stirdem's docs/validation.md; a stirdem run with "
      "`--set contact.convention=liggghts` follows LIGGGHTS's.\n\n"
      "## What differs from stirdem's run of this case\n\n";
  if (differences.empty()) readme += "Nothing beyond the laws' conventions.\n";
  for (const std::string& d : differences) readme += "- " + d + "\n";

  const std::filesystem::path dir = o.out_dir;
  RunDirectory out(dir, o.overwrite);
  std::string written;
  for (const auto& [name, text] : deck.files) {
    out.write_text(name, text);
    written += (written.empty() ? "" : ", ") + name;
  }
  out.write_text("README.md", readme);
  out.commit();
  JobReport r;
  r.directory = dir;
  r.table = fmt::format("wrote {}, README.md into {}/ ({} particles, {} atom types)\n", written,
                        dir.string(), in.particles.size(), deck.atom_types);
  for (const std::string& d : differences) r.table += "differs: " + d + "\n";
  return r;
}

}  // namespace stirdem

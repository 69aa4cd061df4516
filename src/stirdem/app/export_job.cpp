// SPDX-License-Identifier: MIT
#include "stirdem/app/export_job.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include "stirdem/app/mill_job.hpp"
#include "stirdem/case/mill_case.hpp"
#include "stirdem/case/overrides.hpp"
#include "stirdem/case/scene_case.hpp"
#include "stirdem/core/constants.hpp"
#include "stirdem/core/error.hpp"
#include "stirdem/core/text_file.hpp"
#include "stirdem/output/checkpoint_file.hpp"
#include "stirdem/output/liggghts_deck.hpp"
#include "stirdem/output/run_directory.hpp"

namespace stirdem {

namespace {

constexpr const char* kDry =
    "the case's slurry (drag, buoyancy, lubrication) has no counterpart in LIGGGHTS: the deck is "
    "dry";

// The state a deck continues (--from RUNDIR): the particles of a run's last state in id order
// (the deck's ids 1, 2, ... as the fill's), its clock and its groups' angles, read as `stirdem
// run --from RUNDIR --stage stirred` reads them (read_run_state) and refused where that run
// would refuse them (incompatibility: another charge or geometry; not a stirred state).
struct ContinuedState {
  std::string file;
  std::string stage;
  double time_s = 0.0;
  std::vector<ParticleInit> particles;
  std::vector<double> group_angles_rad;
};

SavedRunState saved_state(const MillCase& c, const std::string& file) {
  const std::string payload = read_checkpoint(file);
  try {
    // (On one thread: the simulation is only read.)
    return read_run_state(payload, 1, [&](const MillCase& run_case) {
      if (const std::string why = incompatibility(run_case, c); !why.empty())
        throw InputError(c.source + ": cannot continue " + file + ": " + why +
                         "; what may change: contacts, speed, the stages");
    });
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const InputError*>(&e)) throw;
    throw InputError(file + ": " + e.what());
  }
}

ContinuedState continued_state(const MillCase& c, const std::filesystem::path& run_dir) {
  const std::filesystem::path path = run_dir / RunDirectory::kCheckpoint;
  ContinuedState out;
  out.file = path.string();
  if (!std::filesystem::is_regular_file(path))
    throw InputError(out.file +
                     ": no such state (--from takes a finished `stirdem run` directory of a mill "
                     "case, which keeps its last state in checkpoint.bin)");
  const SavedRunState saved = saved_state(c, out.file);
  if (!saved.stirred)
    throw InputError(fmt::format(
        "{}: a state of the {} stage, not a stirred one (--from continues a run's spin-up or "
        "sampling: a finished run's last state)",
        out.file, saved.stage));
  const Simulation& sim = *saved.sim;
  const ParticleStore& p = sim.particles();
  std::vector<std::size_t> by_id(p.size());
  std::iota(by_id.begin(), by_id.end(), std::size_t{0});
  std::sort(by_id.begin(), by_id.end(),
            [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
  for (std::size_t i : by_id)
    out.particles.push_back({p.position_m[i], p.velocity_m_s[i], p.angular_velocity_rad_s[i],
                             p.radius_m[i], p.material[i]});
  out.stage = saved.stage;
  out.time_s = sim.time_s();
  out.group_angles_rad = sim.group_angles_rad();
  return out;
}

// The sampling's length as the deck has it, for its README.
std::string sampling_length(const MillCase& c, const ExportOptions& o) {
  if (o.steps > 0) return fmt::format("{} steps", o.steps);
  return fmt::format("{:g} s", o.sampling_s > 0.0 ? o.sampling_s : c.sampling_s);
}

LiggghtsDeckInput mill_deck_input(const MillCase& c, const ExportOptions& o,
                                  std::vector<std::string>& differences, std::string& report) {
  LiggghtsDeckInput in;
  in.source = c.source;
  in.setup = c.setup;
  std::optional<ContinuedState> from;
  if (!o.from_dir.empty()) from = continued_state(c, o.from_dir);
  in.particles = from ? from->particles : mill_fill(c);
  in.settings = c.settings;
  in.tessellation = stirred_mill_tessellation(c.mill);
  // The chamber with a margin: LIGGGHTS loses a particle that leaves its box, and its box must
  // hold every mesh whole.
  const ViewBox chamber = c.mill.chamber_box();
  const Vec3 margin = (chamber.hi_m - chamber.lo_m) * 0.05;
  in.box = {chamber.lo_m - margin, chamber.hi_m + margin};
  in.mill = LiggghtsMillStages{.stirrer_group = c.stirrer_group,
                               .settle_kinetic_J = c.settle_kinetic_J,
                               .settle_max_s = c.settle_max_s,
                               .spin_up_s = c.spin_up_s,
                               .sampling_s = o.sampling_s > 0.0 ? o.sampling_s : c.sampling_s,
                               .power_interval_s = c.power_interval_s,
                               .continues = {},
                               .sampling_steps = o.steps};
  const bool window_given = o.steps > 0 || o.sampling_s > 0.0;
  if (from) {
    // The stirrer where the run's stood: its angle as the state holds it (not omega t: it
    // stood still while the bed settled, and the run may have turned at another speed).
    in.group_angles_rad = from->group_angles_rad;
    in.mill->continues = from->file;
    in.mill->spin_up_s = o.spin_up_s >= 0.0 ? o.spin_up_s : c.min_spin_up_s;
    const double angle = from->group_angles_rad.at(static_cast<std::size_t>(c.stirrer_group));
    const double turns = angle / (2.0 * pi);
    report += fmt::format(
        "continues {} (its {} stage at t = {:.6g} s): the stirrer turned through {:.17g} rad "
        "({:.6g} revolutions, at {:.4g} deg)\n",
        from->file, from->stage, from->time_s, angle, turns, 360.0 * (turns - std::floor(turns)));
    differences.push_back(fmt::format(
        "the deck continues the last state of {} (t = {:.6g} s): its particles as they were "
        "(positions, velocities, spins), the stirrer's mesh turned to where it stood; no fill, "
        "no settling, no soft preparation; the contacts start afresh (no tangential springs "
        "carried over); a spin-up of {:g} s{}, then the sampling, {}",
        from->file, from->time_s, in.mill->spin_up_s,
        o.spin_up_s >= 0.0 ? " (--spin-up-s)" : " (the case's least)", sampling_length(c, o)));
  } else {
    if (c.preparation.soft)
      differences.push_back(
          "stirdem prepares the bed at a softened stiffness (run.preparation); the deck settles "
          "and spins up at the case's own");
    if (o.spin_up_s >= 0.0) {
      in.mill->spin_up_s = o.spin_up_s;
      differences.push_back(fmt::format("the deck spins up for {:g} s (--spin-up-s)", o.spin_up_s));
    } else if (c.min_spin_up_s < c.spin_up_s) {
      differences.push_back(fmt::format(
          "stirdem ends the spin-up when the power has settled (MSER-5, {:g}-{:g} s); the deck "
          "spins up for the most, {:g} s",
          c.min_spin_up_s, c.spin_up_s, c.spin_up_s));
    }
  }
  if (window_given)
    differences.push_back(
        fmt::format("the deck samples for {} (--steps or --sampling-s)", sampling_length(c, o)));
  else if (c.min_sampling_s < c.sampling_s)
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
  if (!mill && (!o.from_dir.empty() || o.steps > 0 || o.sampling_s > 0.0 || o.spin_up_s >= 0.0))
    throw InputError(given.source +
                     ": --from, --spin-up-s, --sampling-s and --steps are a mill case's (a scene "
                     "runs for its run.duration_s)");
  std::string continued;  // what the report says of a continued state
  LiggghtsDeckInput in =
      mill ? mill_deck_input(parse_mill_case(given.text, given.source), o, differences, continued)
           : scene_deck_input(parse_scene_case(given.text, given.source), differences);
  const bool from = in.mill && in.mill->continued();
  const bool spin_up = in.mill && std::llround(in.mill->spin_up_s / in.settings.time_step_s) > 0;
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
  if (mill)
    readme += fmt::format(
        "{}{}power.txt (the stirrer's power in W, averaged over every step of each power "
        "interval: minus the beads' torque on it about its axis times its speed).\n",
        from ? "" : "settled.txt (the settled bed), ", spin_up ? "spin_up_power.txt and " : "");
  else
    readme +=
        "trajectory.txt (every particle's state each trajectory interval, when the case asks "
        "for one).\n";
  if (from)
    readme += fmt::format(
        "\nIt continues the last state of a `stirdem run` of this case, {}: no fill and no "
        "settling; its particles are in particles.data as they were there, velocities and spins "
        "too, and the stirrer's STL is written turned to where the run's stirrer stood. The "
        "thermo output's `contacts` column (c_contacts) is the mean number of particles each "
        "particle touches (a touching pair counted for both; walls not counted).\n",
        in.mill->continues);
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
  r.table += continued;
  for (const std::string& d : differences) r.table += "differs: " + d + "\n";
  return r;
}

}  // namespace stirdem

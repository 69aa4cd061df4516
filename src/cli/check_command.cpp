// SPDX-License-Identifier: MIT
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "cli/commands.hpp"
#include "stirdem/app/geometry_job.hpp"
#include "stirdem/app/mill_job.hpp"
#include "stirdem/app/scene_job.hpp"
#include "stirdem/case/case_reader.hpp"
#include "stirdem/case/mill_case.hpp"
#include "stirdem/case/overrides.hpp"
#include "stirdem/case/scene_case.hpp"

namespace stirdem::cli {

namespace {

std::string wall(double s) {
  if (s < 120.0) return fmt::format("{:.0f} s", s);
  if (s < 7200.0) return fmt::format("{:.0f} min", s / 60.0);
  if (s < 2 * 86400.0) return fmt::format("{:.1f} h", s / 3600.0);
  return fmt::format("{:.1f} days", s / 86400.0);
}

// What the run will take, from the probe: each stage, least to most, and the whole.
std::string cost_report(const MillCase& c, const MillCost& cost) {
  std::string out = fmt::format(
      "bed: {:.4g} m high as filled (loose layers; a little lower settled), {:.3f} of the "
      "chamber's free volume filled in bulk (species.bulk_solid_fraction)\n",
      cost.bed_height_m, c.filling());
  out += fmt::format(
      "cost: a {}-step probe of the filled charge took {:.3g} ns per particle-step on {} "
      "thread(s); the simulation holds {:.3g} MB\n",
      cost.probe_steps, cost.probe_ns_per_particle_step, c.settings.threads,
      static_cast<double>(cost.memory_bytes) / 1e6);
  if (cost.coupling_interval_s > 0.0)
    out += fmt::format(
        "cost of the solved slurry: a coupling (the beads mapped, the pressure operator "
        "factored, the fluid stepped) took {:.3g} s, one every {:.3g} s simulated: {:.2g} % of "
        "the sampling's wall time (in the estimate)\n",
        cost.coupling_s, cost.coupling_interval_s, 100.0 * cost.coupling_share);
  std::string stages;
  for (const MillCost::Stage& st : cost.stages)
    stages += fmt::format("{}{} {}", stages.empty() ? "" : ", ", st.name,
                          st.least_wall_s == st.most_wall_s
                              ? wall(st.most_wall_s)
                              : wall(st.least_wall_s) + " to " + wall(st.most_wall_s));
  out += fmt::format("wall time (estimated): {}; {} to {} in all\n", stages,
                     wall(cost.least_wall_s()), wall(cost.most_wall_s()));
  out += frame_cost(c, cost.particles).report(c);
  if (cost.least_wall_s() > 86400.0)
    out += fmt::format(
        "WARNING: this run takes more than a day even at its shortest ({}): fewer or larger "
        "particles, fewer revolutions, or softer contacts (a longer step)\n",
        wall(cost.least_wall_s()));
  return out;
}

}  // namespace

void add_check_command(CLI::App& app, int& exit_status) {
  auto* cmd = app.add_subcommand("check", "validate a case and print it resolved (nothing runs)");
  auto path = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  cmd->add_option("case", *path, "case file (TOML)")->required();
  add_set_option(*cmd, *sets);
  cmd->callback([path, sets, &exit_status] {
    const OverriddenCase given = apply_overrides(read_file_text(*path, "case file"), *path, *sets);
    const std::string& text = given.text;
    if (is_mill_case(text, given.source)) {
      const MillCase c = parse_mill_case(text, given.source);
      const MillCost cost = check_mill_cost(c);
      fmt::print("{}\n", resolved_case_toml(c));
      double smallest_m = 1e300;
      for (const auto& d : c.diameters_m)
        for (double x : d) smallest_m = std::min(smallest_m, 0.5 * x);
      std::string report =
          describe_mill_case(c) + describe_meshes(c.setup, smallest_m) + cost_report(c, cost);
      for (std::size_t at = 0;
           (at = report.find('\n', at)) != std::string::npos && at + 1 < report.size(); at += 3)
        report.replace(at, 1, "\n# ");
      fmt::print("# {}", report);
      exit_status = 0;
      return;
    }
    const SceneCase c = parse_scene_case(text, given.source);
    build_scene(c);
    fmt::print("{}", resolved_case_toml(c));
    double smallest_m = 1e300;
    for (const ParticleInit& p : c.particles) smallest_m = std::min(smallest_m, p.radius_m);
    const std::string meshes = describe_meshes(c.setup, smallest_m);
    for (std::size_t at = 0, end; (end = meshes.find('\n', at)) != std::string::npos; at = end + 1)
      fmt::print("# {}\n", meshes.substr(at, end - at));
    fmt::print("\n# {} particles, {} shapes, {} groups\n", c.particles.size(),
               c.setup.shapes.size(), c.setup.groups.size());
    fmt::print("# time step {:.6g} s, {:.4g} steps per contact (shortest contact {:.6g} s: {})\n",
               c.settings.time_step_s, c.steps_per_contact, c.time_step_limit.shortest_contact_s,
               c.time_step_limit.limiting_pair);
    const std::string accuracy = describe_step_accuracy(c.time_step_limit, c.steps_per_contact);
    for (std::size_t at = 0, end; (end = accuracy.find('\n', at)) != std::string::npos;
         at = end + 1)
      fmt::print("# {}\n", accuracy.substr(at, end - at));
    fmt::print("# {:.0f} steps for {:g} s\n", std::ceil(c.duration_s / c.settings.time_step_s),
               c.duration_s);
    exit_status = 0;
  });
}

}  // namespace stirdem::cli

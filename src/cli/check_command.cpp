// SPDX-License-Identifier: MIT
#include <fmt/format.h>

#include <cmath>

#include "cli/commands.hpp"
#include "stirdem/app/mill_job.hpp"
#include "stirdem/app/scene_job.hpp"
#include "stirdem/case/case_reader.hpp"
#include "stirdem/case/mill_case.hpp"
#include "stirdem/case/scene_case.hpp"

namespace stirdem::cli {

void add_check_command(CLI::App& app, int& exit_status) {
  auto* cmd = app.add_subcommand("check", "validate a case and print it resolved (nothing runs)");
  auto path = std::make_shared<std::string>();
  cmd->add_option("case", *path, "case file (TOML)")->required();
  cmd->callback([path, &exit_status] {
    const std::string text = read_file_text(*path, "case file");
    if (is_mill_case(text, *path)) {
      const MillCase c = parse_mill_case(text, *path);
      check_mill_fill(c);
      fmt::print("{}\n", resolved_case_toml(c));
      std::string report = describe_mill_case(c);
      for (std::size_t at = 0;
           (at = report.find('\n', at)) != std::string::npos && at + 1 < report.size(); at += 3)
        report.replace(at, 1, "\n# ");
      fmt::print("# {}", report);
      exit_status = 0;
      return;
    }
    const SceneCase c = parse_scene_case(text, *path);
    build_scene(c);
    fmt::print("{}", resolved_case_toml(c));
    fmt::print("\n# {} particles, {} shapes, {} groups\n", c.particles.size(),
               c.setup.shapes.size(), c.setup.groups.size());
    fmt::print("# time step {:.6g} s, {:.4g} steps per contact (shortest contact {:.6g} s: {})\n",
               c.settings.time_step_s, c.steps_per_contact, c.time_step_limit.shortest_contact_s,
               c.time_step_limit.limiting_pair);
    fmt::print("# {:.0f} steps for {:g} s\n", std::ceil(c.duration_s / c.settings.time_step_s),
               c.duration_s);
    exit_status = 0;
  });
}

}  // namespace stirdem::cli

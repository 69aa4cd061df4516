// SPDX-License-Identifier: MIT
// stirdem compare: simulated power against measured power.

#include <fmt/format.h>

#include "cli/commands.hpp"
#include "stirdem/app/lab_jobs.hpp"
#include "stirdem/core/error.hpp"

namespace stirdem::cli {

void add_compare_command(CLI::App& app, int& exit_status) {
  auto* cmd =
      app.add_subcommand("compare", "simulated power (summary.json) against measured power");
  auto sims = std::make_shared<std::vector<std::string>>();
  auto measured = std::make_shared<std::string>();
  auto log = std::make_shared<std::string>();
  auto json_out = std::make_shared<bool>(false);
  auto sweep = std::make_shared<std::string>();
  cmd->add_option("--sim", *sims,
                  "a run's summary.json (or its run directory); repeat for several");
  cmd->add_option("--sweep", *sweep,
                  "a sweep directory: its power over its parameter, and the value that meets the "
                  "measured power")
      ->excludes("--sim");
  cmd->add_option("--measured-W", *measured, "measured power(s), one for all runs or one per run");
  cmd->add_option("--log", *log, "a mill log: its steady mean power is the measurement");
  cmd->add_flag("--json", *json_out, "print JSON");
  cmd->callback([=, &exit_status] {
    if (sims->empty() && sweep->empty()) throw InputError("compare: give --sim RUN or --sweep DIR");
    const JobReport r = sweep->empty() ? compare_job(*sims, *measured, *log)
                                       : compare_sweep_job(*sweep, *measured, *log);
    fmt::print("{}", *json_out ? r.json : r.table);
    exit_status = 0;
  });
}

}  // namespace stirdem::cli

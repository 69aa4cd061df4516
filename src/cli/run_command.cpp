// SPDX-License-Identifier: MIT
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <filesystem>

#include "cli/commands.hpp"
#include "stirdem/case/scene_case.hpp"
#include "stirdem/sim/scene_run.hpp"

namespace stirdem::cli {

namespace {

std::atomic<bool> stop_requested{false};

extern "C" void request_stop(int) { stop_requested.store(true); }

struct RunOptions {
  std::string case_path;
  std::string out_dir;
  int threads = 0;
  bool overwrite = false;
};

void print_progress(const RunProgress& p) {
  const bool terminal = isatty(STDERR_FILENO) != 0;
  const std::string line =
      fmt::format("{}: t = {:.4g} / {:.4g} s, {:.0f} steps/s, {:.0f} s left", p.stage, p.time_s,
                  p.end_time_s, p.steps_per_second, p.remaining_wall_s);
  if (terminal)
    fmt::print(stderr, "\r{:<78}", line);
  else
    fmt::print(stderr, "{}\n", line);
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_status) {
  auto* cmd = app.add_subcommand("run", "run a case into a run directory");
  auto opt = std::make_shared<RunOptions>();
  cmd->add_option("case", opt->case_path, "case file (TOML)")->required();
  cmd->add_option("--out", opt->out_dir, "run directory (default: runs/<case name>)");
  cmd->add_option("--threads", opt->threads, "OpenMP threads (overrides the case)")->check(CLI::Range(1, 256));
  cmd->add_flag("--overwrite", opt->overwrite, "replace an existing run directory");
  cmd->callback([opt, &exit_status] {
    SceneCase c = read_scene_case(opt->case_path);
    if (opt->threads > 0) c.settings.threads = opt->threads;
    const std::filesystem::path case_path(opt->case_path);
    std::string stem = case_path.stem().string();
    if (stem == "case" && case_path.has_parent_path()) stem = case_path.parent_path().filename().string();
    const std::filesystem::path out = opt->out_dir.empty() ? std::filesystem::path("runs") / stem
                                                           : std::filesystem::path(opt->out_dir);
    RunDirectory dir(out, opt->overwrite);
    std::signal(SIGINT, request_stop);
    std::signal(SIGTERM, request_stop);
    const RunSummary s = run_scene(c, dir, stop_requested, print_progress);
    dir.commit();
    if (isatty(STDERR_FILENO)) fmt::print(stderr, "\n");
    fmt::print("{}: {} particles, {} steps of {:.4g} s ({:.1f} steps per contact) in {:.2f} s wall, "
               "{:.3g} particle-steps/s\n",
               s.complete ? "done" : "stopped early", s.particles, s.steps, s.time_step_s,
               s.steps_per_contact, s.wall_time_s, s.particle_steps_per_second());
    fmt::print("energy: work in {:.6g} J, dissipated {:.6g} J (normal damping {:.4g}, tangential "
               "damping {:.4g}, sliding {:.4g}, rolling {:.4g}), balance error {:.2e}\n",
               s.end.work_in_J() - s.start.work_in_J(), s.end.dissipated_J() - s.start.dissipated_J(),
               s.end.normal_damping_J - s.start.normal_damping_J,
               s.end.tangential_damping_J - s.start.tangential_damping_J,
               s.end.sliding_J - s.start.sliding_J, s.end.rolling_J - s.start.rolling_J,
               s.energy_balance_error_rel());
    fmt::print("results in {}\n", dir.final_path().string());
    exit_status = s.complete ? 0 : 130;
  });
}

}  // namespace stirdem::cli

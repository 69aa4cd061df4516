// SPDX-License-Identifier: MIT
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <optional>

#include "cli/commands.hpp"
#include "stirdem/app/mill_job.hpp"
#include "stirdem/app/scene_job.hpp"
#include "stirdem/app/watchdog.hpp"
#include "stirdem/case/case_reader.hpp"
#include "stirdem/case/mill_case.hpp"
#include "stirdem/case/overrides.hpp"
#include "stirdem/case/scene_case.hpp"
#include "stirdem/core/byte_stream.hpp"
#include "stirdem/core/error.hpp"
#include "stirdem/output/checkpoint_file.hpp"

namespace stirdem::cli {

extern const char* const default_case_toml;

namespace {

std::atomic<bool> stop_requested{false};

extern "C" void request_stop(int) {
  stop_requested.store(true);
}

struct RunOptions {
  std::string case_path;
  std::string out_dir;
  int threads = 0;
  bool overwrite = false;
  std::string resume;
  double extend_s = 0.0;
  std::string from;
  std::string from_stage = "stirred";
  std::vector<std::string> sets;
};

// "normal_damping 1.2, tangential_damping 0.3, ..." for the loss channels.
std::string channel_list(const ChannelEnergies& values, double per, const char* format) {
  std::string text;
  for (const ChannelInfo& c : kChannels) {
    if (c.role != ChannelRole::loss) continue;
    if (c.mode == LossMode::fluid && values[c.channel] == 0.0) continue;  // (dry)
    text += fmt::format("{}{} ", text.empty() ? "" : ", ", c.name);
    text += fmt::format(fmt::runtime(format), values[c.channel] / per);
  }
  return text;
}

// On a terminal one line, updated in place; elsewhere (a log, a sweep point's file, a pipe) a
// line at each stage's start and then one every kLogEveryS of wall time.
constexpr double kLogEveryS = 10.0;
void print_progress(const RunProgress& p) {
  using Clock = std::chrono::steady_clock;
  static std::string stage;
  static Clock::time_point last{};
  const std::string line =
      p.ends_on.empty()
          ? fmt::format("{}: {:.4g} of {:.4g} s simulated, {:.0f} steps/s, {:.0f} s left", p.stage,
                        p.time_s, p.end_time_s, p.steps_per_second, p.remaining_wall_s)
          : fmt::format(
                "{}: {:.4g} s simulated, {:.0f} steps/s, until {} (at most {:.4g} s, "
                "{:.0f} s more)",
                p.stage, p.time_s, p.steps_per_second, p.ends_on, p.end_time_s, p.remaining_wall_s);
  if (isatty(STDERR_FILENO) != 0) {
    fmt::print(stderr, "\r{:<78}", line);
    return;
  }
  const auto now = Clock::now();
  if (p.stage == stage && std::chrono::duration<double>(now - last).count() < kLogEveryS) return;
  stage = p.stage;
  last = now;
  fmt::print(stderr, "{}\n", line);
}

std::filesystem::path out_dir(const RunOptions& opt, const std::string& case_directory) {
  if (!opt.out_dir.empty()) return opt.out_dir;
  if (!case_directory.empty()) return case_directory;
  if (opt.case_path.empty()) return std::filesystem::path("runs") / "lab_mill_demo";
  return std::filesystem::path("runs") / case_name(opt.case_path);
}

void run_scene_case(SceneCase c, const RunOptions& opt, int& exit_status) {
  if (opt.threads > 0) c.settings.threads = opt.threads;
  RunDirectory dir(out_dir(opt, c.output_directory), opt.overwrite, {opt.case_path});
  const RunSummary s = run_scene(c, dir, stop_requested, print_progress);
  dir.commit();
  if (isatty(STDERR_FILENO)) fmt::print(stderr, "\n");
  fmt::print(
      "{}: {} particles, {} steps of {:.4g} s ({:.4g} steps per contact) in {:.2f} s wall, "
      "{:.3g} particle-steps/s\n",
      s.complete ? "done" : "stopped early", s.particles, s.steps, s.time_step_s,
      s.steps_per_contact, s.wall_time_s, s.particle_steps_per_second());
  const BalanceTerms b = balance_terms(s.start, s.end);
  const ChannelEnergies lost = s.end.channel_J - s.start.channel_J;
  fmt::print(
      "energy: work in {:.6g} J = dissipated {:.6g} J ({}) + change of stored {:.6g} J "
      "(kinetic {:.4g}, potential {:.4g}, elastic {:.4g}) - model work {:.4g} J + "
      "residual {:.3g} J ({:.2e} of the largest flow)\n",
      b.work_in_J, b.dissipated_J, channel_list(lost, 1.0, "{:.4g}"), b.stored_change_J,
      b.kinetic_change_J, b.potential_change_J, b.elastic_change_J, b.model_work_J, b.residual_J,
      s.energy_balance_error_rel());
  fmt::print("results in {}\n", dir.final_path().string());
  if (s.stopped_by.rfind("watchdog", 0) == 0) {
    fmt::print(stderr, "stirdem: {}\n", s.stopped_by);
    exit_status = kBlowUpExitStatus;
  } else {
    exit_status = s.complete ? 0 : 130;
  }
}

// What a mill run prints when it ends, and its exit status.
void report_mill_run(const MillRunSummary& s, const RunDirectory& dir, int& exit_status);

void run_mill_case(MillCase c, const std::string& case_text, const RunOptions& opt,
                   int& exit_status) {
  if (opt.threads > 0) c.settings.threads = opt.threads;
  MillJobControl control{.stop = stop_requested,
                         .progress = print_progress,
                         .case_text = case_text,
                         .checkpoint_interval_s = c.checkpoint_interval_s};
  if (!opt.from.empty()) {
    // Another run's settled bed (settled.checkpoint) or its stirred state (checkpoint.bin).
    const bool settled = opt.from_stage == "settled";
    const std::filesystem::path file = std::filesystem::path(opt.from) /
                                       (settled ? kSettledCheckpoint : RunDirectory::kCheckpoint);
    if (!std::filesystem::exists(file))
      throw InputError(file.string() +
                       ": no such state (--from takes a run directory; a run keeps its settled "
                       "bed and its last state)");
    control.from_payload = read_checkpoint(file);
    control.from_settled = settled;
    control.from_label = file.string();
  }
  RunDirectory dir(out_dir(opt, c.output_directory), opt.overwrite, {opt.case_path});
  control.started = [&c] {
    fmt::print(
        "{}: {} particles, time step {:.4g} s ({:.4g} steps per contact), tip speed {:.3g} m/s\n",
        c.source, c.particle_count(), c.settings.time_step_s, c.steps_per_contact,
        c.mill.tip_speed_m_s());
    if (const FrameCost frames = frame_cost(c, c.particle_count());
        frames.bytes > c.frame_warning_bytes)
      fmt::print("{}", frames.report(c));
    std::fflush(stdout);
  };
  const MillRunSummary s = run_mill(c, dir, control);
  dir.commit();
  report_mill_run(s, dir, exit_status);
}

// `run --resume RUNDIR`: the newest checkpoint of a run into RUNDIR (stopped by a signal, or
// killed: then in the staging folder it left), its case from the checkpoint, on from there.
void resume_mill_run(const RunOptions& opt, int& exit_status) {
  const std::filesystem::path final = opt.resume;
  const std::optional<std::filesystem::path> from = RunDirectory::resumable(final);
  if (!from)
    throw InputError(final.string() +
                     ": no checkpoint to resume from (no run directory with a checkpoint.bin, and "
                     "no staging folder of a stopped run beside it)");
  const std::string payload = read_checkpoint(*from / RunDirectory::kCheckpoint);
  ByteReader r(payload, (*from / RunDirectory::kCheckpoint).string());
  std::string case_text;
  std::string source;
  try {
    case_text = r.get_string();
    source = r.get_string();
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  if (case_text.empty())
    throw InputError((*from / RunDirectory::kCheckpoint).string() +
                     ": the checkpoint holds no case text to resume from");
  MillCase c = parse_mill_case(case_text, source);
  if (opt.threads > 0) c.settings.threads = opt.threads;
  // A dead process's staging folder is taken up under this process's name (back again if the
  // resume fails before it is done), so that the run directory made now does not remove it.
  const bool staged = *from != final;
  std::filesystem::path source_dir = staged ? RunDirectory::take_up(*from, final) : *from;
  struct GiveBack {
    std::filesystem::path taken, original;
    bool done = false;
    ~GiveBack() {
      std::error_code ignored;
      if (done)
        std::filesystem::remove_all(taken, ignored);
      else if (!taken.empty())
        std::filesystem::rename(taken, original, ignored);
    }
  } give_back{staged ? source_dir : std::filesystem::path{}, *from};
  RunDirectory dir(final, true);
  dir.copy_in(source_dir, "frames");
  dir.copy_in(source_dir, "frames.pvd");
  dir.copy_in(source_dir, kSettledCheckpoint);
  fmt::print("{}: resuming from {}\n", final.string(),
             (*from / RunDirectory::kCheckpoint).string());
  const MillJobControl control{.stop = stop_requested,
                               .progress = print_progress,
                               .case_text = case_text,
                               .checkpoint_interval_s = c.checkpoint_interval_s,
                               .resume_payload = payload,
                               .extend_s = opt.extend_s};
  MillRunSummary s;
  try {
    s = run_mill(c, dir, control);
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const InputError*>(&e)) throw;
    throw InputError((*from / RunDirectory::kCheckpoint).string() + ": " + e.what());
  }
  dir.commit();
  give_back.done = true;
  report_mill_run(s, dir, exit_status);
}

void report_mill_run(const MillRunSummary& s, const RunDirectory& dir, int& exit_status) {
  if (isatty(STDERR_FILENO)) fmt::print(stderr, "\n");
  const double d = s.dissipation_W();
  auto pct = [&](double w) { return d > 0.0 ? 100.0 * w / d : 0.0; };
  fmt::print(
      "{} ({}): settled {} in {:.3g} s, spin-up {:.3g} s, sampled {:.3g} s{}, {:.0f} s wall, "
      "{:.3g} particle-steps/s\n",
      s.complete ? "done" : "stopped early", s.last_stage, s.settled ? "yes" : "NO", s.settle_s,
      s.spin_up_s, s.sampling_s,
      s.window_in_spin_up_s > 0.0
          ? fmt::format(" ({:.3g} s of it in the spin-up, after MSER's cut)", s.window_in_spin_up_s)
          : "",
      s.wall_time_s, s.particle_steps_per_second());
  fmt::print(
      "power: {:.4g} +- {:.2g} W (mean +- standard error), torque {:.4g} N m, {:.4g} W/kg of "
      "media\n",
      s.power.mean, s.power.standard_error, s.torque_mean_N_m,
      s.media_mass_kg > 0 ? s.power.mean / s.media_mass_kg : 0.0);
  if (s.solved_flow) {
    std::string swirl;
    for (std::size_t k = 0; k < s.swirl.size(); ++k)
      swirl += fmt::format("{}{:.3g} at {:.3g} mm", k == 0 ? "" : ", ", s.swirl[k],
                           1e3 * s.swirl_radius_m[k]);
    fmt::print(
        "with the solved slurry: the shaft {:.4g} +- {:.2g} W = the beads' contacts {:.4g} W + "
        "the fluid {:.4g} W (its viscous dissipation {:.4g} W; the exchange's mismatch {:.3g} "
        "W); swirl u_theta / (omega r): {}\n",
        s.power_with_flow.mean, s.power_with_flow.standard_error, s.power.mean,
        s.channel_W[Channel::fluid_stirring], s.channel_W[Channel::fluid_viscous],
        s.channel_W[Channel::fluid_work], swirl);
  } else if (s.wet) {
    fmt::print(
        "with the slurry: the flow's work on the beads {:.4g} W; stirrer and flow {:.4g} +- "
        "{:.2g} W\n",
        s.channel_W[Channel::fluid_work], s.power_with_flow.mean, s.power_with_flow.standard_error);
  }
  fmt::print("dissipation: {:.4g} W = normal {:.1f} % + shear {:.1f} % + rolling {:.1f} %{} ({})\n",
             d, pct(s.channel_W.sum(LossMode::normal)), pct(s.channel_W.sum(LossMode::shear)),
             pct(s.channel_W.sum(LossMode::rolling)),
             s.wet ? fmt::format(" + slurry {:.1f} %", pct(s.fluid_dissipation_W())) : "",
             channel_list(s.channel_W, 1.0, "{:.4g} W"));
  const BalanceTerms& b = s.balance_J;
  fmt::print(
      "balance over the sampling window: {} {:.4g} W = dissipation {:.4g} W + change of "
      "stored {:.3g} W (kinetic {:.3g}, potential {:.3g}, elastic {:.3g}) - stiffness work "
      "{:.3g} W + residual {:.3g} W ({:.2e} of the stirrer's work)\n",
      s.wet ? "stirrer and flow" : "stirrer", s.rate_W(b.work_in_J), s.rate_W(b.dissipated_J),
      s.rate_W(b.stored_change_J), s.rate_W(b.kinetic_change_J), s.rate_W(b.potential_change_J),
      s.rate_W(b.elastic_change_J), s.rate_W(b.model_work_J), s.rate_W(b.residual_J),
      s.energy_balance_error_rel);
  std::string by_surface;
  for (const SurfaceFlow& f : s.surfaces)
    if (f.kind == ContactKind::bead_stirrer)
      by_surface +=
          fmt::format("{}{} {:.4g}", by_surface.empty() ? "" : ", ", f.name, s.rate_W(f.work_J));
  if (!by_surface.empty()) fmt::print("stirrer power by surface (W): {}\n", by_surface);
  fmt::print("results in {}\n", dir.final_path().string());
  if (s.stopped_by.rfind("watchdog", 0) == 0) {
    fmt::print(stderr, "stirdem: {}\n", s.stopped_by);
    exit_status = kBlowUpExitStatus;
  } else {
    exit_status = s.complete ? 0 : 130;
  }
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_status) {
  auto* cmd = app.add_subcommand(
      "run", "run a case into a run directory (no case: the lab pin mill, demo mode)");
  auto opt = std::make_shared<RunOptions>();
  cmd->add_option("case", opt->case_path, "case file (TOML: a mill case or a scene)");
  cmd->add_option("--out", opt->out_dir,
                  "run directory (default: the case's output.directory, else runs/<case name>)");
  cmd->add_option("--threads", opt->threads, "OpenMP threads (overrides the case)")
      ->check(CLI::Range(1, 256));
  cmd->add_flag("--overwrite", opt->overwrite, "replace an existing run directory");
  add_set_option(*cmd, opt->sets);
  cmd->add_option("--resume", opt->resume,
                  "go on with a stopped or killed mill run from its last checkpoint (its case "
                  "comes from the checkpoint)")
      ->excludes("case");
  cmd->add_option("--extend-s", opt->extend_s,
                  "sample a finished mill run this many seconds further: stirdem run --extend-s T "
                  "RUNDIR")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--from", opt->from,
                  "start a mill case from another run's state (the same charge and geometry; "
                  "contacts, speed, stages and outputs may differ)");
  cmd->add_option("--stage", opt->from_stage,
                  "which state of the --from run: settled (after its settling) or stirred (its "
                  "last)")
      ->check(CLI::IsMember({"settled", "stirred"}));
  cmd->callback([opt, &exit_status] {
    std::signal(SIGINT, request_stop);
    std::signal(SIGTERM, request_stop);
    if (opt->extend_s > 0.0 && opt->resume.empty()) std::swap(opt->resume, opt->case_path);
    if (!opt->resume.empty()) {
      if (!opt->from.empty() || !opt->sets.empty())
        throw InputError("--resume goes on with a run's own state and case: no --from or --set");
      if (!opt->out_dir.empty() || opt->overwrite)
        throw InputError("--resume goes on in the run directory it names: no --out or --overwrite");
      resume_mill_run(*opt, exit_status);
      return;
    }
    const OverriddenCase given = apply_overrides(
        opt->case_path.empty() ? std::string(default_case_toml)
                               : read_file_text(opt->case_path, "case file"),
        opt->case_path.empty() ? "<default lab mill case>" : opt->case_path, opt->sets);
    const std::string& text = given.text;
    const std::string& source = given.source;
    if (is_mill_case(text, source)) {
      run_mill_case(parse_mill_case(text, source), text, *opt, exit_status);
    } else {
      if (!opt->from.empty()) throw InputError(source + ": --from starts a mill case only");
      run_scene_case(parse_scene_case(text, source), *opt, exit_status);
    }
  });
}

}  // namespace stirdem::cli

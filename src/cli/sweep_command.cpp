// SPDX-License-Identifier: MIT
// `stirdem sweep`: the points of a sweep (app/sweep.hpp), each run by a `stirdem run` child
// process of this same executable (`--jobs` at a time), so that a point runs exactly as it
// would alone; its output goes to point-NNN.log beside its run directory.

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <thread>

#include "cli/commands.hpp"
#include "stirdem/app/sweep.hpp"
#include "stirdem/core/error.hpp"
#include "stirdem/core/text_file.hpp"

namespace stirdem::cli {

namespace {

namespace fs = std::filesystem;

std::atomic<int> stop_signal{0};

extern "C" void note_stop(int signal) {
  stop_signal.store(signal);
}

struct SweepOptions {
  std::string case_path;
  std::vector<std::string> sets;
  bool zip = false;
  std::string from;
  std::string from_stage = "stirred";
  std::string keys = "power_mean_W,normal_share_of_dissipation";
  int jobs = 1;
  int threads = 0;
  std::string out;
  int point = -1;
  std::string collect;
};

std::vector<std::string> split_keys(const std::string& text) {
  std::vector<std::string> keys;
  std::string::size_type from = 0;
  for (std::string::size_type at;; from = at + 1) {
    at = text.find(',', from);
    const std::string k = text.substr(from, at == std::string::npos ? at : at - from);
    if (k.empty()) throw InputError("--keys " + text + ": an empty key in the list");
    keys.push_back(k);
    if (at == std::string::npos) return keys;
  }
}

// A run of more than one process under mpirun or srun, which this build cannot share out.
void refuse_mpi_launch() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"}) {
    const char* v = std::getenv(name);
    if (v != nullptr && std::atoi(v) > 1)
      throw InputError(fmt::format(
          "this stirdem is built without MPI ({}={}): run the points with --jobs N, or one "
          "point a process with --point K and then stirdem sweep --collect DIR",
          name, v));
  }
}

// The child's arguments: a point run fresh, or resumed from its checkpoint.
std::vector<std::string> point_arguments(const fs::path& dir, const SweepPlan& plan,
                                         const SweepPoint& point, PointState state, int threads) {
  const std::string run_dir = (dir / point.directory).string();
  const std::string thread_count = std::to_string(threads);
  if (state == PointState::stopped)
    return {"stirdem", "run", "--resume", run_dir, "--threads", thread_count};
  std::vector<std::string> args{"stirdem",   "run",       (dir / "case.toml").string(),
                                "--out",     run_dir,     "--overwrite",
                                "--threads", thread_count};
  for (const std::string& s : point.sets) args.insert(args.end(), {"--set", s});
  if (!plan.from.empty())
    args.insert(args.end(), {"--from", plan.from, "--stage", plan.from_stage});
  return args;
}

pid_t launch(const std::vector<std::string>& args, const fs::path& log) {
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write " + log.string());
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot start a process for " + log.string());
  if (pid == 0) {
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv("/proc/self/exe", argv.data());
    _exit(127);
  }
  ::close(fd);
  return pid;
}

struct Outcome {
  int failures = 0;
  int first_failure_status = 0;
  bool stopped = false;
};

Outcome run_points(const fs::path& dir, const SweepPlan& plan, std::vector<SweepPoint> todo,
                   int jobs, int threads) {
  struct sigaction action {};
  action.sa_handler = note_stop;  // no SA_RESTART: waitpid returns on a signal
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  Outcome out;
  std::map<pid_t, SweepPoint> running;
  std::size_t next = 0;
  int forwarded = 0;
  while (running.size() > 0 || (next < todo.size() && stop_signal.load() == 0)) {
    while (stop_signal.load() == 0 && next < todo.size() &&
           running.size() < static_cast<std::size_t>(jobs)) {
      const SweepPoint& point = todo[next++];
      const PointState state = point_state(dir, point);
      const pid_t pid = launch(point_arguments(dir, plan, point, state, threads),
                               dir / (point.directory + ".log"));
      fmt::print("{} {}: {}\n", point.directory, fmt::join(point.sets, " "),
                 state == PointState::stopped ? "resumed" : "started");
      std::fflush(stdout);
      running.emplace(pid, point);
    }
    if (const int s = stop_signal.load(); s != 0 && forwarded != s) {
      // A signal to the sweep is one to its points: they checkpoint and stop.
      for (const auto& [pid, point] : running) kill(pid, s);
      forwarded = s;
      out.stopped = true;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    const char* said = code == 0 ? "done" : code == 130 ? "stopped (resumable)" : "FAILED";
    fmt::print("{} {}: {} (exit {}; its output in {}.log)\n", it->second.directory,
               fmt::join(it->second.sets, " "), said, code, it->second.directory);
    std::fflush(stdout);
    if (code != 0 && code != 130 && out.failures++ == 0) out.first_failure_status = code;
    if (code == 130) out.stopped = true;
    running.erase(it);
  }
  return out;
}

void print_table(const fs::path& dir, const SweepPlan& plan) {
  const SweepTable t = write_sweep_table(dir, plan);
  fmt::print("{}{} of {} points complete; table in {}\n", t.text, t.complete, t.points,
             (dir / "sweep.csv").string());
}

}  // namespace

void add_sweep_command(CLI::App& app, int& exit_status) {
  auto* cmd = app.add_subcommand(
      "sweep",
      "run a mill case at every point of a grid of option values, a run directory each, and "
      "tabulate them (sweep.csv, a figure per key)");
  auto opt = std::make_shared<SweepOptions>();
  cmd->add_option("case", opt->case_path, "the mill case (TOML)");
  cmd->add_option("--set", opt->sets,
                  "an option and its values, KEY=V1,V2,... (the key dotted as in the file); "
                  "repeat for more: the points are the product of the lists")
      ->allow_extra_args(false);
  cmd->add_flag("--zip", opt->zip,
                "the points are the lists' elements side by side (lists of one length)");
  cmd->add_option("--from", opt->from, "start every point from this run's state (run --from)");
  cmd->add_option("--stage", opt->from_stage, "which state of --from: settled or stirred")
      ->check(CLI::IsMember({"settled", "stirred"}));
  cmd->add_option("--keys", opt->keys,
                  "summary.json keys of the table, comma-separated (nested ones dotted)")
      ->capture_default_str();
  cmd->add_option("--jobs", opt->jobs, "points run at once, each its own process")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--threads", opt->threads, "threads of each point (default: cores / jobs)")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--out", opt->out, "the sweep directory (default: sweeps/<case name>)");
  cmd->add_option("--point", opt->point,
                  "run only this point (from 0; a job array's index), no table: collect it "
                  "afterwards with --collect")
      ->check(CLI::Range(0, 1000000));
  cmd->add_option("--collect", opt->collect,
                  "write the table of a sweep directory from its points as they are")
      ->excludes("case");
  cmd->callback([opt, &exit_status] {
    if (!opt->collect.empty()) {
      print_table(opt->collect, read_sweep_directory(opt->collect));
      exit_status = 0;
      return;
    }
    if (opt->case_path.empty()) throw InputError("sweep: give the case file (or --collect DIR)");
    refuse_mpi_launch();
    SweepPlan plan;
    plan.case_text = read_file_text(opt->case_path, "case file");
    plan.case_source = opt->case_path;
    for (const std::string& s : opt->sets) plan.parameters.push_back(parse_sweep_parameter(s));
    plan.zip = opt->zip;
    plan.from = opt->from.empty() ? "" : fs::absolute(opt->from).lexically_normal().string();
    plan.from_stage = opt->from_stage;
    plan.keys = split_keys(opt->keys);
    check_sweep_plan(plan);
    const std::vector<SweepPoint> points = plan.points();
    if (opt->point >= static_cast<int>(points.size()))
      throw InputError(
          fmt::format("--point {}: the sweep has {} points (from 0)", opt->point, points.size()));
    fs::path dir = opt->out;
    if (dir.empty()) {
      const fs::path p(opt->case_path);
      std::string stem = p.stem().string();
      if (stem == "case" && p.has_parent_path()) stem = p.parent_path().filename().string();
      dir = fs::path("sweeps") / stem;
    }
    prepare_sweep_directory(dir, plan);

    std::vector<SweepPoint> todo;
    std::size_t done_before = 0;
    for (const SweepPoint& p : points) {
      if (opt->point >= 0 && p.index != static_cast<std::size_t>(opt->point)) continue;
      if (point_state(dir, p) == PointState::complete)
        ++done_before;
      else
        todo.push_back(p);
    }
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const int jobs =
        std::min<int>(opt->jobs, static_cast<int>(std::max<std::size_t>(1, todo.size())));
    const int threads = opt->threads > 0 ? opt->threads : std::max(1, cores / jobs);
    fmt::print(
        "sweep of {} points in {}: {} complete already, {} to run, {} at a time on {} "
        "thread(s) each\n",
        points.size(), dir.string(), done_before, todo.size(), jobs, threads);
    std::fflush(stdout);
    const Outcome out = run_points(dir, plan, todo, jobs, threads);
    if (opt->point < 0)
      print_table(dir, plan);
    else
      fmt::print("point {} in {}; the table: stirdem sweep --collect {}\n", opt->point,
                 (dir / points[static_cast<std::size_t>(opt->point)].directory).string(),
                 dir.string());
    exit_status = out.failures > 0 ? out.first_failure_status : out.stopped ? 130 : 0;
  });
}

}  // namespace stirdem::cli

// SPDX-License-Identifier: MIT
// `stirdem calibrate`: the search of app/calibration.hpp, each evaluation a run of the case
// (cli/point_runs.hpp) in DIR/eval-NNN. The search is deterministic given its runs, so running
// the same calibration again replays it: a finished evaluation at the same value is kept, a
// stopped one resumed.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli/commands.hpp"
#include "cli/point_runs.hpp"
#include "stirdem/app/calibration.hpp"
#include "stirdem/app/sweep.hpp"
#include "stirdem/case/mill_case.hpp"
#include "stirdem/case/overrides.hpp"
#include "stirdem/core/error.hpp"
#include "stirdem/core/text_file.hpp"
#include "stirdem/output/figures.hpp"

namespace stirdem::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct CalibrateOptions {
  std::string case_path;
  std::string vary;
  std::string target;
  std::string from;
  std::string from_stage = "stirred";
  int most_runs = 8;
  int threads = 0;
  std::string out;
};

std::string value_text(double x) {
  return fmt::format("{:.6g}", x);
}

void write_text(const fs::path& path, const std::string& text) {
  const fs::path partial = path.string() + ".partial";
  {
    std::ofstream out(partial, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + partial.string());
  }
  fs::rename(partial, path);
}

double summary_number(const fs::path& summary, const std::string& dotted) {
  const json j = json::parse(read_file_text(summary.string(), "summary"), nullptr, false);
  std::string p = "/" + dotted;
  std::replace(p.begin(), p.end(), '.', '/');
  const json::json_pointer at(p);
  return j.is_object() && j.contains(at) && j.at(at).is_number() ? j.at(at).get<double>()
                                                                 : std::nan("");
}

// The figure: each evaluation's value (with its standard error) over the option, the target.
void draw_calibration(const fs::path& dir, const CalibrationRange& range,
                      const CalibrationTarget& target, const CalibrationResult& r) {
  FigureSeries runs{"runs", {}, {}, "points", {}};
  for (const Evaluation& e : r.evaluations)
    if (e.complete) {
      runs.x.push_back(e.x);
      runs.y.push_back(e.value);
      runs.y_error.push_back(e.standard_error);
    }
  const FigureSeries goal{fmt::format("target {:.6g} +- {:.3g}", target.value, target.tolerance),
                          {range.low, range.high},
                          {target.value, target.value},
                          "line",
                          {}};
  draw_figure({"calibration of " + range.key, {{range.key, target.key, false, {runs, goal}}}},
              dir / "calibration");
}

}  // namespace

void add_calibrate_command(CLI::App& app, int& exit_status) {
  auto* cmd = app.add_subcommand(
      "calibrate",
      "find the value of one case option whose run gives a summary key its measured value");
  auto opt = std::make_shared<CalibrateOptions>();
  cmd->add_option("case", opt->case_path, "the mill case (TOML)")->required();
  cmd->add_option("--vary", opt->vary, "the option and its range, KEY=LO:HI")->required();
  cmd->add_option("--target", opt->target,
                  "the summary.json key and its measured value, KEY=VALUE[+-TOL] (TOL absolute, "
                  "or P%; default 2 %)")
      ->required();
  cmd->add_option("--from", opt->from, "start every run from this run's state (run --from)");
  cmd->add_option("--stage", opt->from_stage, "which state of --from: settled or stirred")
      ->check(CLI::IsMember({"settled", "stirred"}));
  cmd->add_option("--max-runs", opt->most_runs, "the most runs of the case")
      ->check(CLI::Range(2, 100));
  cmd->add_option("--threads", opt->threads, "threads of each run (default: all cores)")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--out", opt->out, "the calibration's directory (default: calibrations/<case>)");
  cmd->callback([opt, &exit_status] {
    const CalibrationRange range = parse_calibration_range(opt->vary);
    const CalibrationTarget target = parse_calibration_target(opt->target);
    check_summary_keys({target.key}, "--target");
    // The runs' standard error a third of the tolerance, where the case's sampling may stop on
    // it (a case with fixed sampling keeps its own).
    const double sem_rel = std::clamp(target.tolerance / 3.0 / std::abs(target.value), 0.001, 0.02);
    SweepPlan plan;
    plan.case_text = read_file_text(opt->case_path, "case file");
    plan.case_source = opt->case_path;
    plan.parameters = {{range.key, {value_text(range.low), value_text(range.high)}},
                       {"run.target_sem_rel", {value_text(sem_rel)}}};
    plan.from = opt->from.empty() ? "" : fs::absolute(opt->from).lexically_normal().string();
    plan.from_stage = opt->from_stage;
    plan.keys = {target.key};
    check_sweep_plan(plan);  // the case, the option at both ends of its range
    fs::path dir = opt->out;
    if (dir.empty()) {
      const fs::path c(opt->case_path);
      std::string stem = c.stem().string();
      if (stem == "case" && c.has_parent_path()) stem = c.parent_path().filename().string();
      dir = fs::path("calibrations") / stem;
    }
    prepare_sweep_directory(dir, plan);
    const int threads = opt->threads > 0
                            ? opt->threads
                            : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    fmt::print("calibrating {} in [{}, {}] for {} = {} +- {} in {}, at most {} runs\n", range.key,
               range.low, range.high, target.key, target.value, target.tolerance, dir.string(),
               opt->most_runs);
    std::fflush(stdout);

    bool interrupted = false;
    int failed = 0;
    const CalibrationResult result =
        calibrate(range, target, opt->most_runs, [&](double x, std::size_t k) -> Evaluation {
          Evaluation e;
          e.x = std::stod(value_text(x));
          if (interrupted || failed != 0) return e;
          SweepPoint point{
              k,
              {range.key + "=" + value_text(x), "run.target_sem_rel=" + value_text(sem_rel)},
              fmt::format("eval-{:03d}", k)};
          // A run at another value in this place (an earlier, different search) goes.
          const fs::path sets_file = dir / (point.directory + ".set");
          const std::string sets = fmt::format("{}\n", fmt::join(point.sets, "\n"));
          const bool same =
              fs::exists(sets_file) && read_file_text(sets_file.string(), "evaluation") == sets;
          if (same && point_state(dir, point) == PointState::complete) {
            fmt::print("{} {}: done before\n", point.directory, point.sets[0]);
          } else {
            if (!same) {
              fs::remove_all(dir / point.directory);
              write_text(sets_file, sets);
            }
            bool given = false;
            const PointRuns runs = run_points(
                dir, plan,
                [&]() -> std::optional<SweepPoint> {
                  if (given) return std::nullopt;
                  given = true;
                  return point;
                },
                1, threads, "");
            interrupted = runs.stopped;
            failed = runs.failures > 0 ? runs.first_failure_status : 0;
          }
          const fs::path summary = dir / point.directory / "summary.json";
          if (point_state(dir, point) != PointState::complete) return e;
          e.complete = true;
          e.value = summary_number(summary, target.key);
          const std::string sem_key = standard_error_key(target.key);
          const double sem = sem_key.empty() ? std::nan("") : summary_number(summary, sem_key);
          e.standard_error = std::isnan(sem) ? 0.0 : sem;
          fmt::print("{} {}: {} = {:.6g} +- {:.2g}\n", point.directory, point.sets[0], target.key,
                     e.value, e.standard_error);
          std::fflush(stdout);
          return e;
        });

    std::string csv = fmt::format("evaluation,{},{},{}_sem,complete,directory\n", range.key,
                                  target.key, target.key);
    for (std::size_t k = 0; k < result.evaluations.size(); ++k) {
      const Evaluation& e = result.evaluations[k];
      csv += fmt::format(
          "{},{},{},{},{},eval-{:03d}\n", k, e.x, e.complete ? fmt::format("{}", e.value) : "",
          e.complete ? fmt::format("{}", e.standard_error) : "", e.complete ? "true" : "false", k);
    }
    write_text(dir / "calibration.csv", csv);
    try {
      draw_calibration(dir, range, target, result);
    } catch (const std::exception& e) {
      fmt::print("figure not drawn: {}\n", e.what());
    }
    fmt::print("{}\n", result.ended_by);
    if (result.x) {
      const OverriddenCase calibrated = apply_overrides(plan.case_text, plan.case_source,
                                                        {range.key + "=" + value_text(*result.x)});
      write_text(dir / "calibrated.toml", calibrated.text);
      fmt::print("{} = {}: the case with it in {}\n", range.key, value_text(*result.x),
                 (dir / "calibrated.toml").string());
    }
    fmt::print("evaluations in {}\n", (dir / "calibration.csv").string());
    exit_status = failed != 0 ? failed : interrupted ? 130 : result.x ? 0 : 1;
  });
}

}  // namespace stirdem::cli

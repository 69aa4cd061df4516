// SPDX-License-Identifier: MIT
#include "stirdem/app/calibration.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "stirdem/core/error.hpp"

namespace stirdem {

namespace {

double number(const std::string& text, const std::string& what, const std::string& arg) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw InputError(fmt::format("{}: expected a number for {}, got \"{}\"", arg, what, text));
}

}  // namespace

CalibrationTarget parse_calibration_target(const std::string& arg) {
  const std::string where = "--target " + arg;
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(where + ": expected KEY=VALUE[+-TOL], e.g. power_mean_W=121+-3");
  CalibrationTarget t;
  t.key = arg.substr(0, eq);
  const std::string rest = arg.substr(eq + 1);
  const auto pm = rest.find("+-");
  t.value = number(rest.substr(0, pm), "the value", where);
  if (pm == std::string::npos) {
    t.tolerance = 0.02 * std::abs(t.value);
  } else {
    std::string tol = rest.substr(pm + 2);
    const bool relative = !tol.empty() && tol.back() == '%';
    if (relative) tol.pop_back();
    t.tolerance = number(tol, "the tolerance", where) * (relative ? std::abs(t.value) / 100 : 1);
  }
  if (!(t.tolerance > 0.0)) throw InputError(where + ": the tolerance must be above 0");
  return t;
}

CalibrationRange parse_calibration_range(const std::string& arg) {
  const std::string where = "--vary " + arg;
  const auto eq = arg.find('=');
  const auto colon = arg.find(':', eq == std::string::npos ? 0 : eq);
  if (eq == std::string::npos || eq == 0 || colon == std::string::npos)
    throw InputError(where + ": expected KEY=LO:HI, e.g. contact.sliding_friction=0.1:0.6");
  CalibrationRange r{arg.substr(0, eq), number(arg.substr(eq + 1, colon - eq - 1), "LO", where),
                     number(arg.substr(colon + 1), "HI", where)};
  if (!(r.low < r.high)) throw InputError(where + ": expected LO < HI");
  return r;
}

namespace {

CalibrationResult calibrate_one(const CalibrationRange& range, const CalibrationTarget& target,
                                int most_runs, const Evaluate& evaluate) {
  CalibrationResult r;
  auto run = [&](double x) {
    r.evaluations.push_back(evaluate({x}, r.evaluations.size()));
    return r.evaluations.back();
  };
  auto off = [&](const Evaluation& e) { return e.value[0] - target.value; };
  // Ends the search with `e`, if it is incomplete or lands within the tolerance.
  auto ends_with = [&](const Evaluation& e) {
    if (!e.complete) {
      r.ended_by = fmt::format("stopped: the run at {} = {:.6g} did not finish", range.key, e.x[0]);
      return true;
    }
    if (std::abs(off(e)) > target.tolerance) return false;
    r.x = e.x;
    r.ended_by = fmt::format(
        "converged: {} = {:.6g} +- {:.2g} at {} = {:.6g}, within {:.3g} of "
        "{:.6g}",
        target.key, e.value[0], e.standard_error[0], range.key, e.x[0], target.tolerance,
        target.value);
    if (e.standard_error[0] > 0.5 * target.tolerance)
      r.ended_by += " (its standard error is more than half the tolerance: sample longer)";
    return true;
  };
  Evaluation a = run(range.low);
  if (ends_with(a)) return r;
  Evaluation b = run(range.high);
  if (ends_with(b)) return r;
  double fa = off(a), fb = off(b);
  if (fa * fb > 0.0) {
    r.ended_by = fmt::format(
        "not bracketed: {} is {:.6g} at {} = {:.6g} and {:.6g} at {:.6g}; the target {:.6g} lies "
        "outside (widen --vary)",
        target.key, a.value[0], range.key, a.x[0], b.value[0], b.x[0], target.value);
    return r;
  }
  while (static_cast<int>(r.evaluations.size()) < most_runs) {
    const double noise = 2.0 * (a.standard_error[0] + b.standard_error[0]);
    const double x = (a.x[0] * fb - b.x[0] * fa) / (fb - fa);
    if (std::abs(fa - fb) <= noise) {
      r.x = std::vector<double>{x};
      r.ended_by = fmt::format(
          "within the noise: the bracket's ends ({} = {:.6g}, {:.6g}) differ by less than twice "
          "their standard errors; {} = {:.6g} interpolated",
          range.key, a.x[0], b.x[0], range.key, x);
      return r;
    }
    const Evaluation c = run(x);
    if (ends_with(c)) return r;
    const double fc = off(c);
    if (fc * fb < 0.0) {
      a = b;
      fa = fb;
    } else {
      fa *= 0.5;  // Illinois: the end kept twice counts half, so that it moves too
    }
    b = c;
    fb = fc;
  }
  r.ended_by = fmt::format("the most runs ({}) without one within {:.3g} of {:.6g}", most_runs,
                           target.tolerance, target.value);
  return r;
}

using Vec2 = std::array<double, 2>;
using Mat2 = std::array<Vec2, 2>;  // [target][option]

CalibrationResult calibrate_two(const std::vector<CalibrationRange>& ranges,
                                const std::vector<CalibrationTarget>& targets, int most_runs,
                                const Evaluate& evaluate) {
  CalibrationResult r;
  // In units: an option's place in its range (0..1), a target's misfit in its tolerances.
  auto option_values = [&](const Vec2& u) {
    return std::vector<double>{ranges[0].low + u[0] * (ranges[0].high - ranges[0].low),
                               ranges[1].low + u[1] * (ranges[1].high - ranges[1].low)};
  };
  auto misfit = [&](const Evaluation& e) {
    return Vec2{(e.value[0] - targets[0].value) / targets[0].tolerance,
                (e.value[1] - targets[1].value) / targets[1].tolerance};
  };
  auto size = [](const Vec2& v) { return std::max(std::abs(v[0]), std::abs(v[1])); };
  bool stopped = false;
  auto run = [&](const Vec2& u) {
    r.evaluations.push_back(evaluate(option_values(u), r.evaluations.size()));
    stopped = !r.evaluations.back().complete;
    return misfit(r.evaluations.back());
  };
  auto converged_at = [&](const Evaluation& e) {
    r.x = e.x;
    r.ended_by = fmt::format(
        "converged: {} = {:.6g} +- {:.2g} and {} = {:.6g} +- {:.2g} at {} = "
        "{:.6g}, {} = {:.6g}, both within their tolerances",
        targets[0].key, e.value[0], e.standard_error[0], targets[1].key, e.value[1],
        e.standard_error[1], ranges[0].key, e.x[0], ranges[1].key, e.x[1]);
    return r;
  };
  auto unfinished = [&] {
    r.ended_by = "stopped: a run did not finish";
    return r;
  };
  const double step = 0.25;
  Vec2 u{0.5, 0.5};
  Vec2 f = run(u);
  if (stopped) return unfinished();
  if (size(f) <= 1.0) return converged_at(r.evaluations.back());
  Mat2 jacobian{};
  for (int q = 0; q < 2; ++q) {
    Vec2 v = u;
    v[q] += step;
    const Vec2 fq = run(v);
    if (stopped) return unfinished();
    if (size(fq) <= 1.0) return converged_at(r.evaluations.back());
    for (int t = 0; t < 2; ++t) jacobian[t][q] = (fq[t] - f[t]) / step;
  }
  while (static_cast<int>(r.evaluations.size()) < most_runs) {
    const double det = jacobian[0][0] * jacobian[1][1] - jacobian[0][1] * jacobian[1][0];
    if (std::abs(det) < 1e-12 * (std::abs(jacobian[0][0] * jacobian[1][1]) +
                                 std::abs(jacobian[0][1] * jacobian[1][0]) + 1e-300)) {
      r.ended_by = "the targets do not move independently with the two options here";
      return r;
    }
    // Newton: J du = -f, kept inside the ranges.
    Vec2 du{-(jacobian[1][1] * f[0] - jacobian[0][1] * f[1]) / det,
            -(-jacobian[1][0] * f[0] + jacobian[0][0] * f[1]) / det};
    Vec2 next{std::clamp(u[0] + du[0], 0.0, 1.0), std::clamp(u[1] + du[1], 0.0, 1.0)};
    du = {next[0] - u[0], next[1] - u[1]};
    if (std::abs(du[0]) + std::abs(du[1]) < 1e-4) {
      r.ended_by = "stalled at the edge of the ranges: widen --vary";
      return r;
    }
    const Vec2 fn = run(next);
    if (stopped) return unfinished();
    if (size(fn) <= 1.0) return converged_at(r.evaluations.back());
    // Broyden: J += (df - J du) du^T / (du . du).
    const double du2 = du[0] * du[0] + du[1] * du[1];
    for (int t = 0; t < 2; ++t) {
      const double miss = fn[t] - f[t] - (jacobian[t][0] * du[0] + jacobian[t][1] * du[1]);
      for (int q = 0; q < 2; ++q) jacobian[t][q] += miss * du[q] / du2;
    }
    u = next;
    f = fn;
  }
  r.ended_by = fmt::format("the most runs ({}) without one within both tolerances", most_runs);
  return r;
}

}  // namespace

CalibrationResult calibrate(const std::vector<CalibrationRange>& ranges,
                            const std::vector<CalibrationTarget>& targets, int most_runs,
                            const Evaluate& evaluate) {
  if (ranges.size() == 1 && targets.size() == 1)
    return calibrate_one(ranges[0], targets[0], most_runs, evaluate);
  if (ranges.size() == 2 && targets.size() == 2)
    return calibrate_two(ranges, targets, most_runs, evaluate);
  throw InputError("calibrate: give one --vary and one --target, or two of each");
}

}  // namespace stirdem

// SPDX-License-Identifier: MIT
#include "stirdem/app/calibration.hpp"

#include <fmt/format.h>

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

CalibrationResult calibrate(const CalibrationRange& range, const CalibrationTarget& target,
                            int most_runs,
                            const std::function<Evaluation(double x, std::size_t k)>& evaluate) {
  CalibrationResult r;
  auto run = [&](double x) {
    r.evaluations.push_back(evaluate(x, r.evaluations.size()));
    return r.evaluations.back();
  };
  auto off = [&](const Evaluation& e) { return e.value - target.value; };
  // Ends the search with `e`, if it is incomplete or lands within the tolerance.
  auto ends_with = [&](const Evaluation& e) {
    if (!e.complete) {
      r.ended_by = fmt::format("stopped: the run at {} = {:.6g} did not finish", range.key, e.x);
      return true;
    }
    if (std::abs(off(e)) > target.tolerance) return false;
    r.x = e.x;
    r.ended_by = fmt::format(
        "converged: {} = {:.6g} +- {:.2g} at {} = {:.6g}, within {:.3g} of "
        "{:.6g}",
        target.key, e.value, e.standard_error, range.key, e.x, target.tolerance, target.value);
    if (e.standard_error > 0.5 * target.tolerance)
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
        target.key, a.value, range.key, a.x, b.value, b.x, target.value);
    return r;
  }
  while (static_cast<int>(r.evaluations.size()) < most_runs) {
    const double noise = 2.0 * (a.standard_error + b.standard_error);
    const double x = (a.x * fb - b.x * fa) / (fb - fa);
    if (std::abs(fa - fb) <= noise) {
      r.x = x;
      r.ended_by = fmt::format(
          "within the noise: the bracket's ends ({} = {:.6g}, {:.6g}) differ by less than twice "
          "their standard errors; {} = {:.6g} interpolated",
          range.key, a.x, b.x, range.key, x);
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

}  // namespace stirdem
